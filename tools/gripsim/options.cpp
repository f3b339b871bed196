#include "options.hpp"

#include <algorithm>
#include <iostream>
#include <optional>

#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/learned_weights.hpp"

namespace gripsim::cli {

void addShapeOptions(CLI::App& cmd, ShapeOptions& o, const std::string& prefix) {
  o.flag_prefix = prefix;
  const std::string pre = "--" + prefix;
  cmd.add_option("SHAPE", o.shape,
                 "built-in shape name (gripsim shapes), contour file, silhouette image or mesh")
      ->required();
  cmd.add_option("--mm-per-px", o.scale.mm_per_px, "image scale, mm per pixel");
  cmd.add_option("--size-mm", o.scale.size_mm, "image scale: the object's longest side, mm");
  cmd.add_option("--mesh-unit", o.mesh_unit, "mesh length unit: mm (default), cm, m or in")
      ->check(CLI::IsMember({"mm", "cm", "m", "in"}));
  cmd.add_option("--up", o.up, "mesh up axis, the top view looks down it: x, y or z")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
  auto& c = o.params.criteria;
  cmd.add_option(pre + "mu", c.mu, "friction coefficient threshold of the criteria")->capture_default_str();
  cmd.add_option(pre + "pos-error-mm", c.pos_error_mm, "positioning error threshold lambda, mm")
      ->capture_default_str();
  cmd.add_option(pre + "weight", c.weight, "object weight index W (0.5 light, 1 medium, 2 heavy)")
      ->capture_default_str();
  cmd.add_option(pre + "eta-mm", c.eta_mm, "optimal maximum finger extension, mm")->capture_default_str();
  cmd.add_option(pre + "generation-mu", o.params.grasps.generation_mu,
                 "friction of the grasp-generation cones")->capture_default_str();
  cmd.add_option(pre + "min-region-mm", o.params.regions.min_region_mm, "shortest grasping region, mm")
      ->capture_default_str();
}

void addWeightsOption(CLI::App& cmd, ShapeOptions& o) {
  cmd.add_option("--weights", o.weights,
                 "rank by the learned weights of this weights.json (from gripsim report) instead of the sum");
}

void addSolverOptions(CLI::App& cmd, physics::PhysicsSettings& p) {
  // Checked here against the settings' own ranges, so that the error names the flag.
  cmd.add_option_function<double>(
         "--time-step-ms",
         [&p](double ms) {
           physics::ValueRange range_ms = *physics::findPhysicsField("time_step_s")->range;
           range_ms.lo *= 1e3;
           range_ms.hi *= 1e3;
           if (!range_ms.contains(ms))
             throw InputError("--time-step-ms", "must be in " + range_ms.text() + " ms, got " + formatShortest(ms));
           p.time_step_s = ms * 1e-3;
         },
         "physics time step, ms")
      ->default_str(formatShortest(p.time_step_s * 1e3));
  cmd.add_option_function<int>(
         "--solver-iterations",
         [&p](int n) {
           const physics::ValueRange range = *physics::findPhysicsField("solver_iterations")->range;
           if (!range.contains(n))
             throw InputError("--solver-iterations", "must be in " + range.text() + ", got " + std::to_string(n));
           p.solver_iterations = n;
         },
         "constraint solver iterations per step")
      ->default_str(std::to_string(p.solver_iterations));
}

void addEngineOption(CLI::App& cmd, physics::PhysicsSettings& p) {
  cmd.add_option_function<std::string>(
         "--engine",
         [&p](const std::string& name) {
           const auto e = physics::parseEngine(name);
           if (!e)
             throw InputError("--engine", "unknown engine '" + name + "' (expected " + physics::engineChoices() + ")");
           p.engine = *e;
         },
         physics::engineHelp())
      ->default_str(physics::engineName(p.engine));
}

void addPhysicsOption(CLI::App& cmd, std::vector<std::string>& items) {
  std::string keys;
  for (const auto& f : physics::physicsFields()) keys += std::string(keys.empty() ? "" : ", ") + f.name;
  cmd.add_option("--physics", items,
                 "KEY=VALUE, repeatable: any physics setting by its campaign file key, after the other flags (" +
                     keys + ")")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void applyPhysicsOptions(const std::vector<std::string>& items, physics::PhysicsSettings& p) {
  for (const auto& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("--physics", "expected KEY=VALUE, got '" + item + "'");
    const std::string key = item.substr(0, eq);
    const auto* f = physics::findPhysicsField(key);
    if (!f) throw InputError("--physics", "unknown key '" + key + "' (the keys of a campaign file's physics:)");
    if (const std::string problem = physics::setFieldFromText(p, *f, item.substr(eq + 1)); !problem.empty())
      throw InputError("--physics", key + ": " + problem);
  }
}

void addConditionOptions(CLI::App& cmd, physics::TrialConditions& conditions) {
  for (const auto& f : physics::conditionFields())
    cmd.add_option_function<double>(
           flagOf("", f.name), [&conditions, &f](double v) { f.set(conditions, v); }, f.help)
        ->default_str(formatShortest(std::get<double>(f.get(conditions))));
}

void addObjectSizeOptions(CLI::App& cmd, physics::ObjectSize& size) {
  cmd.add_option("--object-height-mm", size.height_mm,
                 "height of the object's prism, mm (default: a mesh's own height along --up, else 50)");
  cmd.add_option("--mass-kg", size.mass_kg,
                 "the object's mass at weight index 1, kg (default: --density-kg-m3 x the prism's volume, else 0.3)");
  cmd.add_option("--density-kg-m3", size.density_kg_m3,
                 "the object's density: mass at weight index 1 = density x the prism's volume");
}

void applyObjectSizeOptions(const Contour& contour, const physics::ObjectSize& size, physics::PhysicsSettings& physics) {
  try {
    physics::applyObjectSize(contour, size, physics);
  } catch (const InputError& e) {
    const std::string field = e.source() == "height_mm" ? "object_height_mm" : e.source();
    throw InputError(flagOf("", field), e.problem());
  }
  if (const std::string problem = physics.validate(); !problem.empty()) throw InputError(contour.name, problem);
}

Contour loadShapeContour(const ShapeOptions& o) {
  io::LoadNotes notes;
  const io::MeshUnits mesh{o.mesh_unit.empty() ? 0.0 : io::meshUnitMm(o.mesh_unit), o.up.at(0)};
  Contour c = io::loadShape(o.shape, o.scale, mesh, &notes);
  for (const auto& line : notes.lines) std::cerr << "gripsim: note: " << o.shape << ": " << line << "\n";
  return c;
}

std::string flagOf(const std::string& prefix, const std::string& field) {
  std::string flag = "--" + prefix + field;
  std::replace(flag.begin() + 2, flag.end(), '_', '-');
  return flag;
}

Ranking loadAndRank(const ShapeOptions& o) {
  // A value out of range is named by the flag it came from; the rest have no flag.
  if (const ParamProblem p = o.params.validate(); !p.empty()) {
    for (const char* field : {"mu", "pos_error_mm", "weight", "eta_mm", "generation_mu", "min_region_mm"})
      if (p.field == field) {
        throw InputError(flagOf(o.flag_prefix, field), p.problem);
      }
    throw InputError("parameters", p.text());
  }
  // The weights file first: a bad one is reported before the shape's work.
  const std::optional<LearnedWeights> weights =
      o.weights.empty() ? std::nullopt : std::optional<LearnedWeights>(io::readWeightsFile(o.weights));
  Ranking r = rankContour(loadShapeContour(o), o.params);
  if (weights) rankByLearnedWeights(r, *weights);
  return r;
}

}  // namespace gripsim::cli
