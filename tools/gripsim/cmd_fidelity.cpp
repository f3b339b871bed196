// gripsim fidelity (issue 13): the physics oracle's convergence study and friction-law ramp,
// written under --out (results/fidelity/ by default): convergence.csv (one row per candidate
// setting), convergence_trials.csv (every trial at the setting and at its reference),
// disturbance_convergence.csv, friction_ramp.csv, sensitivity.csv and sensitivity_trials.csv (the noise floor), and README.md with the tables and the chosen setting.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ctime>
#include <filesystem>
#include <memory>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "options.hpp"
#include "gripsim/analysis.hpp"
#include "gripsim/campaign/fidelity.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/files.hpp"

namespace gripsim::cli {
namespace {

struct Opts {
  std::string out = "results/fidelity";
  int trials = 252;                          // every stratum of the sample
  std::vector<std::string> settings = {"2:20", "2:50", "2:100", "1:20", "1:50"};  // time step ms : iterations
  int jobs = std::max(1u, std::thread::hardware_concurrency());
  double perturbation = 1e-4;  // runSensitivity's relative change of the positioning error
  physics::PhysicsSettings base;
};

physics::PhysicsSettings parseSetting(const std::string& text, const physics::PhysicsSettings& base) {
  const auto colon = text.find(':');
  physics::PhysicsSettings s = base;
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    std::size_t used = 0;
    s.time_step_s = std::stod(text.substr(0, colon), &used) * 1e-3;
    if (used != colon) throw std::invalid_argument("time step");
    s.solver_iterations = std::stoi(text.substr(colon + 1), &used);
    if (used != text.size() - colon - 1) throw std::invalid_argument("iterations");
  } catch (const std::exception&) {
    throw InputError("--settings", "expected TIME_STEP_MS:ITERATIONS, got '" + text + "'");
  }
  if (const std::string p = s.validate(); !p.empty()) throw InputError("--settings", text + ": " + p);
  if (const std::string p = campaign::referenceOf(s).validate(); !p.empty())
    throw InputError("--settings", text + ": its reference: " + p);
  return s;
}

std::string n(double x, int d = 3) { return formatFixed(x, d); }

// One row per trial of a comparison: the trial at the setting, and its reference ("_ref").
void writePairsHeader(std::ostringstream& csv) {
  io::writeCsvRow(csv, {"time_step_ms", "solver_iterations", "shape", "config_id", "rank", "mu", "weight", "seed",
                        "outcome", "outcome_ref", "success", "success_ref", "tilt_deg", "tilt_ref_deg", "slide_mm",
                        "slide_ref_mm", "shift_mm", "shift_ref_mm", "core_s"});
}

void writePairs(std::ostringstream& csv, const physics::PhysicsSettings& s, const std::vector<campaign::FidelityPair>& pairs) {
  for (const auto& p : pairs)
    io::writeCsvRow(csv, {formatShortest(s.time_step_s * 1e3), std::to_string(s.solver_iterations), p.c.shape,
                          std::to_string(p.c.config_id), std::to_string(p.c.rank), formatShortest(p.c.conditions.mu),
                          formatShortest(p.c.conditions.weight), std::to_string(p.c.conditions.seed),
                          physics::outcomeName(p.at.outcome), physics::outcomeName(p.ref.outcome),
                          p.at.success ? "1" : "0", p.ref.success ? "1" : "0", n(p.at.rotation_out_of_plane_deg),
                          n(p.ref.rotation_out_of_plane_deg), n(campaign::largestSlideMm(p.at)),
                          n(campaign::largestSlideMm(p.ref)), n(p.at.in_hand_shift_mm), n(p.ref.in_hand_shift_mm),
                          n(p.core_s, 4)});
}

void run(const Opts& o) {
  std::vector<physics::PhysicsSettings> candidates;
  for (const auto& t : o.settings) candidates.push_back(parseSetting(t, o.base));
  const auto cases = campaign::fidelitySample(o.trials);
  std::filesystem::create_directories(o.out);

  std::vector<campaign::ConvergenceRow> rows;
  std::ostringstream trials_csv;
  writePairsHeader(trials_csv);
  for (const auto& s : candidates) {
    std::fprintf(stderr, "fidelity: %zu trials at %.3g ms, %d iterations, and at the reference\n", cases.size(),
                 s.time_step_s * 1e3, s.solver_iterations);
    const auto pairs = campaign::runConvergence(cases, s, o.jobs);
    rows.push_back(campaign::summarise(pairs, s));
    writePairs(trials_csv, s, pairs);
  }
  io::writeFileAtomic(o.out + "/convergence_trials.csv", trials_csv.str());

  // The cheapest converged setting.
  const campaign::ConvergenceRow* chosen = nullptr;
  for (const auto& r : rows)
    if (r.converged && (!chosen || r.core_s_per_trial < chosen->core_s_per_trial)) chosen = &r;

  std::ostringstream csv, md;
  io::writeCsvRow(csv, {"time_step_ms", "solver_iterations", "trials", "label_agreement", "kappa",
                        "outcome_agreement", "tilt_diff_deg", "slide_diff_mm", "shift_diff_mm", "core_s_per_trial",
                        "converged"});
  const std::string engine = physics::engineName(o.base.engine);
  md << "# Physics oracle fidelity: " << engine << "\n\n"
     << "Regenerate: `build/gripsim fidelity --engine " << engine << " --out " << o.out
     << "` (issue 13; about 10 minutes on 2 cores for Bullet).\n\n"
     << "## Convergence study\n\n"
     << cases.size() << " trials: every built-in shape, its two best configurations and its worst, at mu 0.3, 0.8 "
     << "and 1.5 and weight 1 and 3, palm positioning error 2 mm (one seed each), disturbance phase off. Each "
     << "setting is compared with its reference: half the time step and four times the solver iterations. "
     << "Label: success (clean). Differences of tilt, largest finger slide and in-hand shift are means over "
     << "the trials held at both. Converged: label agreement >= 97 %, Cohen's kappa >= 0.9, the three means "
     << "within 2 deg / 2 mm.\n\n"
     << "| time step ms | iterations | trials | label agreement | kappa | outcome agreement | tilt diff deg | "
        "slide diff mm | shift diff mm | core s per trial | converged |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    io::writeCsvRow(csv, {formatShortest(r.time_step_ms), std::to_string(r.solver_iterations), std::to_string(r.trials),
                          n(r.agreement), n(r.kappa), n(r.outcome_agreement), n(r.tilt_deg), n(r.slide_mm),
                          n(r.shift_mm), n(r.core_s_per_trial, 4), r.converged ? "yes" : "no"});
    md << "| " << formatShortest(r.time_step_ms) << " | " << r.solver_iterations << " | " << r.trials << " | "
       << n(r.agreement) << " | " << n(r.kappa) << " | " << n(r.outcome_agreement) << " | " << n(r.tilt_deg, 2)
       << " | " << n(r.slide_mm, 2) << " | " << n(r.shift_mm, 2) << " | " << n(r.core_s_per_trial, 4) << " | "
       << (r.converged ? "yes" : "no") << " |\n";
  }
  md << "\n"
     << (chosen ? "Cheapest converged setting: " + formatShortest(chosen->time_step_ms) + " ms, " +
                      std::to_string(chosen->solver_iterations) + " iterations."
                : std::string("No candidate setting converged."))
     << "\n";
  io::writeFileAtomic(o.out + "/convergence.csv", csv.str());

  // The noise floor: the default setting against itself, the palm offset moved by a fraction of a micrometre.
  std::fprintf(stderr, "fidelity: %zu trials at the default setting, palm error scaled by 1 + %g\n", cases.size(),
               o.perturbation);
  const auto floor_pairs = campaign::runSensitivity(cases, o.base, o.jobs, o.perturbation);
  const auto floor = campaign::summarise(floor_pairs, o.base);
  std::ostringstream floor_csv;  // "_ref": the perturbed run
  writePairsHeader(floor_csv);
  writePairs(floor_csv, o.base, floor_pairs);
  io::writeFileAtomic(o.out + "/sensitivity_trials.csv", floor_csv.str());
  md << "\n## Sensitivity: the noise floor of the labels\n\n"
     << "The same " << cases.size() << " trials at the default setting (" << formatShortest(o.base.time_step_s * 1e3)
     << " ms, " << o.base.solver_iterations << " iterations), run again with each palm positioning error scaled by 1 + "
     << formatShortest(o.perturbation) << ": the drawn palm offset moves by about "
     << formatShortest(o.perturbation * 2e3) << " um. A label that flips under this is decided by the trial's "
     << "sensitivity to its initial state (a grip on the edge of holding, the order in which fingers touch), "
     << "not by the solver; no setting can agree with its reference better than the labels agree here.\n\n"
     << "| trials | label agreement | kappa | outcome agreement | tilt diff deg | slide diff mm | shift diff mm |\n"
     << "|---|---|---|---|---|---|---|\n"
     << "| " << floor.trials << " | " << n(floor.agreement) << " | " << n(floor.kappa) << " | "
     << n(floor.outcome_agreement) << " | " << n(floor.tilt_deg, 2) << " | " << n(floor.slide_mm, 2) << " | "
     << n(floor.shift_mm, 2) << " |\n";
  std::ostringstream fcsv;
  io::writeCsvRow(fcsv, {"perturbation", "trials", "label_agreement", "kappa", "outcome_agreement", "tilt_diff_deg",
                         "slide_diff_mm", "shift_diff_mm"});
  io::writeCsvRow(fcsv, {formatShortest(o.perturbation), std::to_string(floor.trials), n(floor.agreement),
                         n(floor.kappa), n(floor.outcome_agreement), n(floor.tilt_deg), n(floor.slide_mm),
                         n(floor.shift_mm)});
  io::writeFileAtomic(o.out + "/sensitivity.csv", fcsv.str());

  // The disturbance phase at the default setting against its reference: each shape's best grip at weight 1.
  std::vector<campaign::FidelityCase> best;
  for (const auto& c : cases)
    if (c.rank == 1 && c.conditions.weight == 1.0) best.push_back(c);
  std::fprintf(stderr, "fidelity: %zu trials with the disturbance phase at the default setting and its reference\n",
               best.size());
  const auto disturbed = campaign::runDisturbanceConvergence(best, o.base, o.jobs);
  std::vector<double> force_at, force_ref, torque_at, torque_ref;
  std::ostringstream dcsv;
  io::writeCsvRow(dcsv, {"shape", "config_id", "mu", "outcome", "outcome_ref", "resisted_force_n",
                         "resisted_force_ref_n", "resisted_torque_nmm", "resisted_torque_ref_nmm"});
  for (const auto& p : disturbed) {
    io::writeCsvRow(dcsv, {p.c.shape, std::to_string(p.c.config_id), formatShortest(p.c.conditions.mu),
                           physics::outcomeName(p.at.outcome), physics::outcomeName(p.ref.outcome),
                           n(p.at.resisted_force_n), n(p.ref.resisted_force_n), n(p.at.resisted_torque_nmm),
                           n(p.ref.resisted_torque_nmm)});
    if (std::isfinite(p.at.resisted_force_n) && std::isfinite(p.ref.resisted_force_n)) {
      force_at.push_back(p.at.resisted_force_n);
      force_ref.push_back(p.ref.resisted_force_n);
      torque_at.push_back(p.at.resisted_torque_nmm);
      torque_ref.push_back(p.ref.resisted_torque_nmm);
    }
  }
  io::writeFileAtomic(o.out + "/disturbance_convergence.csv", dcsv.str());
  auto medianOf = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  auto absDiffs = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> d;
    for (std::size_t i = 0; i < a.size(); ++i) d.push_back(std::abs(a[i] - b[i]));
    return d;
  };
  md << "\n## The disturbance phase against its reference\n\n"
     << best.size() << " trials (each shape's best grip at weight 1, mu 0.3, 0.8 and 1.5) with the in-plane "
     << "disturbance phase, at the default setting and at its reference (half the step, four times the "
     << "iterations); " << force_at.size() << " held at both. Medians, the median absolute difference, and "
     << "Spearman's rho between the two (trial by trial, disturbance_convergence.csv).\n\n"
     << "| measure | median at the setting | median at the reference | median abs difference | Spearman rho |\n"
     << "|---|---|---|---|---|\n";
  const auto drow = [&](const char* name, const std::vector<double>& a, const std::vector<double>& b) {
    md << "| " << name << " | " << n(medianOf(a), 1) << " | " << n(medianOf(b), 1) << " | "
       << n(medianOf(absDiffs(a, b)), 1) << " | " << (a.size() > 2 ? n(spearmanCorrelation(a, b), 2) : "-") << " |\n";
  };
  drow("resisted force N", force_at, force_ref);
  drow("resisted torque N mm", torque_at, torque_ref);

  const auto ramp = campaign::frictionRamp({0.3, 0.8, 1.5, 2.0}, o.base);
  std::ostringstream rcsv;
  io::writeCsvRow(rcsv, {"mu", "held", "slip_load_n", "normal_force_n", "coulomb_n", "ratio"});
  md << "\n## Friction law through the hand\n\n"
     << "The brick's best grip (weight 0.2) at the default settings (" << formatShortest(o.base.time_step_s * 1e3)
     << " ms, " << o.base.solver_iterations << " iterations): after the hold a downward force at the centre of "
     << "mass is ramped at 20 N/s until the brick has slid 2 mm against the fingers' distal links. Coulomb predicts a slip load (weight "
     << "plus force) of mu times the fingers' total normal force (10 ms mean just before).\n\n"
     << "| mu | slip load N | total normal N | mu N | ratio |\n|---|---|---|---|---|\n";
  for (const auto& r : ramp) {
    const double ratio = r.r.slip_load_n / r.r.coulomb_n;
    io::writeCsvRow(rcsv, {formatShortest(r.mu), r.r.held ? "1" : "0", n(r.r.slip_load_n), n(r.r.normal_force_n),
                           n(r.r.coulomb_n), n(ratio)});
    md << "| " << formatShortest(r.mu) << " | " << n(r.r.slip_load_n, 2) << " | " << n(r.r.normal_force_n, 2)
       << " | " << n(r.r.coulomb_n, 2) << " | " << n(ratio) << " |\n";
  }
  io::writeFileAtomic(o.out + "/friction_ramp.csv", rcsv.str());
  io::writeFileAtomic(o.out + "/README.md", md.str());
  std::printf("%s", md.str().c_str());
}

}  // namespace

void addFidelityCommand(CLI::App& app) {
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand("fidelity", "the physics oracle's convergence study and friction-law ramp");
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_option("--trials", o->trials, "trials in the sample (252: every stratum)")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--settings", o->settings, "candidate settings, TIME_STEP_MS:ITERATIONS each")
      ->delimiter(',')->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "threads")->check(CLI::Range(1, 256))->capture_default_str();
  addEngineOption(*cmd, o->base);
  cmd->add_option("--perturbation", o->perturbation,
                  "relative change of the positioning error in the sensitivity run (noise floor)")
      ->check(CLI::Range(1e-9, 1.0))->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace gripsim::cli
