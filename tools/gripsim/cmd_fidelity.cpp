// gripsim fidelity (docs/design.md §Fidelity): the physics oracle's convergence study and
// friction-law ramp, written under --out (results/fidelity/ by default): convergence.csv (one row
// per candidate setting), convergence_trials.csv (every trial at the setting and at its
// reference), disturbance_convergence.csv, friction_ramp.csv, sensitivity.csv and
// sensitivity_trials.csv (the noise floor), and README.md with the tables and the chosen setting.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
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
#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::cli {
namespace {

struct Opts {
  std::string out = "results/fidelity";
  int trials = 252;                          // every stratum of the sample
  std::vector<std::string> settings = {"2:20", "2:50", "2:100", "1:20", "1:50"};  // time step ms : iterations
  int jobs = std::max(1u, std::thread::hardware_concurrency());
  double perturbation = 1e-4;  // runSensitivity's relative change of the positioning error
  // "wrench" (the wrench LP against slow ramps) only when asked for: --studies wrench.
  std::vector<std::string> studies = {"convergence", "sensitivity", "disturbance", "probability", "ramp"};
  int samples = 8;                 // perturbed trials per grip in the probability study
  int grips = 0;                   // 0: every grip of the probability sample
  std::vector<std::string> shapes; // shape files beside the built-in shapes in the probability study
  double size_mm = 110;            // their scale when they are images
  std::vector<std::string> physics_items;  // --physics KEY=VALUE: the default setting studied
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

// The convergence study: each candidate setting against its reference.
void convergenceStudy(const Opts& o, const std::vector<campaign::FidelityCase>& cases, std::ostringstream& md) {
  std::vector<physics::PhysicsSettings> candidates;
  for (const auto& t : o.settings) candidates.push_back(parseSetting(t, o.base));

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

  std::ostringstream csv;
  io::writeCsvRow(csv, {"time_step_ms", "solver_iterations", "trials", "label_agreement", "kappa",
                        "outcome_agreement", "tilt_diff_deg", "slide_diff_mm", "shift_diff_mm", "core_s_per_trial",
                        "converged"});
  md << "## Convergence study\n\n"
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
}

// The noise floor of the labels: the default setting against itself, the palm moved 0.2 um.
void sensitivityStudy(const Opts& o, const std::vector<campaign::FidelityCase>& cases, std::ostringstream& md) {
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
}

// The disturbance phase against its reference.
void disturbanceStudy(const Opts& o, const std::vector<campaign::FidelityCase>& cases, std::ostringstream& md) {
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
}

// The friction law through the hand.
void frictionRampStudy(const Opts& o, std::ostringstream& md) {
  const auto ramp = campaign::frictionRamp({0.3, 0.8, 1.5, 2.0}, o.base);
  std::ostringstream rcsv;
  io::writeCsvRow(rcsv, {"direction", "mu", "held", "load_n", "slip_load_n", "normal_force_n", "coulomb_n", "ratio"});
  md << "\n## Friction law through the hand\n\n"
     << "The brick's best grip (weight 0.2) at the default settings (" << formatShortest(o.base.time_step_s * 1e3)
     << " ms, " << o.base.solver_iterations << " iterations): after the hold a downward force at the centre of "
     << "mass is ramped at 20 N/s until the brick has slid 2 mm against the fingers' distal links: down, up, and "
     << "both ways along its gripped sides (the palm's x axis). Coulomb predicts that it slides when the friction "
     << "the contacts carry, the weight and the load together, reaches mu times the fingers' total normal force "
     << "(10 ms mean just before).\n\n"
     << "| direction | mu | load N | friction at slip N | total normal N | mu N | ratio |\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : ramp) {
    const double ratio = r.r.slip_load_n / r.r.coulomb_n;
    io::writeCsvRow(rcsv, {physics::slipDirectionName(r.direction), formatShortest(r.mu), r.r.held ? "1" : "0",
                           n(r.r.load_n), n(r.r.slip_load_n), n(r.r.normal_force_n), n(r.r.coulomb_n), n(ratio)});
    md << "| " << physics::slipDirectionName(r.direction) << " | " << formatShortest(r.mu) << " | " << n(r.r.load_n, 2)
       << " | " << n(r.r.slip_load_n, 2) << " | " << n(r.r.normal_force_n, 2)
       << " | " << n(r.r.coulomb_n, 2) << " | " << n(ratio) << " |\n";
  }
  io::writeFileAtomic(o.out + "/friction_ramp.csv", rcsv.str());
}

// The grip's wrench LP against motion (docs/design.md §Wrench space): per built-in shape's best
// grip, mu and LP direction, a fresh trial to the end of the hold, then a force at the centre of
// mass ramped at 20 N/s along that in-plane direction until the object has slid 2 mm against the
// distal links (physics::runWrenchRamp); the load then against the LP's limit along it.
const std::vector<std::string> kWrenchBuiltins = {"brick", "duck", "lshape", "triangle", "calliper"};
const std::vector<double> kWrenchMus = {0.3, 0.8, 1.5};
const std::vector<int> kWrenchDirections = {0, 4, 8, 12};  // of 16: the palm's +x, +y, -x, -y

// One ramp of the wrench study.
struct WrenchCase {
  std::string shape;
  bool file = false;  // a --shape file (else a built-in shape)
  double mu = 0;
  int direction = 0;
  physics::SlipRampResult r;
};
using WrenchGrips = std::map<std::string, std::pair<Contour, Configuration>>;

// The study's ramps and each shape's best grip: every built-in shape of kWrenchBuiltins at every
// mu of kWrenchMus, and each shape file's best grip at one mu, in turn 0.3, 0.8, 1.5 over the
// files (those with a feasible grip), in the same four directions.
std::vector<WrenchCase> wrenchCases(const Opts& o, WrenchGrips* grips) {
  std::vector<WrenchCase> cases;
  for (const auto& shape : kWrenchBuiltins) {
    Contour c = io::builtinShape(shape);
    Configuration cfg = rankContour(c).best().config;
    grips->emplace(shape, std::make_pair(std::move(c), std::move(cfg)));
    for (double mu : kWrenchMus)
      for (int d : kWrenchDirections) cases.push_back({shape, false, mu, d, {}});
  }
  io::ImageScale scale;
  scale.size_mm = o.size_mm;
  int turn = 0;
  for (const auto& file : o.shapes) {
    io::LoadNotes notes;
    Contour c = io::loadShape(file, scale, &notes);
    const Ranking rk = rankContour(c);
    if (rk.config_order.empty()) continue;
    const std::string name = std::filesystem::path(file).stem().string();
    grips->emplace(name, std::make_pair(std::move(c), rk.best().config));
    const double mu = kWrenchMus[static_cast<std::size_t>(turn++ % 3)];
    for (int d : kWrenchDirections) cases.push_back({name, true, mu, d, {}});
  }
  return cases;
}

// Every ramp, on o.jobs threads.
void runWrenchCases(const Opts& o, const WrenchGrips& grips, std::vector<WrenchCase>& cases) {
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(o.jobs, int(cases.size())); ++t)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < cases.size();) {
        WrenchCase& k = cases[i];
        physics::TrialConditions c;
        c.mu = k.mu;
        const auto& g = grips.at(k.shape);
        k.r = physics::runWrenchRamp(g.first, g.second, c, o.base, k.direction);
      }
    });
  for (auto& t : pool) t.join();
}

// Per LP (0 the recorded one, 1 its pushes exact, 2 the drives' holds either way, 3 the closing
// torques either way) and per subset: the pairs' predictions, slip loads and ratios.
struct WrenchPairs {
  std::vector<double> predicted, measured, ratios;
};
using WrenchSubsets = std::map<std::string, std::array<WrenchPairs, 4>>;

// wrench_validation.csv, one row per ramp; returns the held ramps' pairs by subset.
WrenchSubsets writeWrenchCsv(const Opts& o, const std::vector<WrenchCase>& cases) {
  std::ostringstream csv;
  io::writeCsvRow(csv, {"shape", "shape_set", "mu", "direction_deg", "held", "slip_load_n", "predicted_n", "ratio",
                        "predicted_exact_n", "ratio_exact", "predicted_hold_n", "ratio_hold", "predicted_motor_n",
                        "ratio_motor", "normal_force_n", "wrench_force_n", "grip_force_n", "wrench_note"});
  WrenchSubsets subsets;
  for (const auto& k : cases) {
    const std::array<double, 4> lp = {k.r.predicted_n, k.r.predicted_exact_n, k.r.predicted_hold_n,
                                      k.r.predicted_motor_n};
    io::writeCsvRow(csv, {k.shape, k.file ? "file" : "builtin", formatShortest(k.mu),
                          formatShortest(22.5 * k.direction), k.r.held ? "1" : "0", n(k.r.load_n), n(lp[0]),
                          n(k.r.load_n / lp[0]), n(lp[1]), n(k.r.load_n / lp[1]), n(lp[2]), n(k.r.load_n / lp[2]),
                          n(lp[3]), n(k.r.load_n / lp[3]),
                          n(k.r.normal_force_n), n(k.r.trial.wrench_force_n), n(k.r.trial.grip_force_n),
                          k.r.trial.wrench_note});
    for (std::size_t m = 0; m < 4; ++m) {
      if (!(k.r.held && std::isfinite(lp[m]) && lp[m] > 0 && std::isfinite(k.r.load_n))) continue;
      for (const std::string& set :
           {std::string("all"), std::string(k.file ? "shape files" : "built-in shapes"), "mu " + formatShortest(k.mu)}) {
        WrenchPairs& p = subsets[set][m];
        p.predicted.push_back(lp[m]);
        p.measured.push_back(k.r.load_n);
        p.ratios.push_back(k.r.load_n / lp[m]);
      }
    }
  }
  io::writeFileAtomic(o.out + "/wrench_validation.csv", csv.str());
  return subsets;
}

// wrench_validation.md: what was run, the medians and Spearman per subset, every ramp.
std::string wrenchMarkdown(const Opts& o, const std::vector<WrenchCase>& cases, const WrenchSubsets& subsets,
                           std::size_t n_grips) {
  std::vector<std::string> order = {"all", "built-in shapes"};
  if (!o.shapes.empty()) order.push_back("shape files");
  for (double mu : kWrenchMus) order.push_back("mu " + formatShortest(mu));
  auto medianOf = [](std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::ostringstream w;
  w << "# The grip's wrench LP against slow ramps: " << physics::engineName(o.base.engine) << "\n\n"
    << "Regenerate: `build/gripsim fidelity --studies wrench --engine " << physics::engineName(o.base.engine)
    << " --out " << o.out << "`" << (o.shapes.empty() ? "" : " with each MPEG-7 silhouette of tests/data/mpeg7 as a `--shape` (`--size-mm " + formatShortest(o.size_mm) + "`)")
    << ". The best grip of each of " << kWrenchBuiltins.size()
    << " built-in shapes (weight 1) at mu 0.3, 0.8 and 1.5";
  if (!o.shapes.empty())
    w << ", and of each of the " << (n_grips - kWrenchBuiltins.size()) << " shape files with a feasible grip (of "
      << o.shapes.size() << ") at one mu, 0.3, 0.8 and 1.5 in turn";
  w << ": a fresh trial to the end of the hold (no shake), "
    << "the LP of TrialResult::wrench_force_n over its contacts, then a force at the centre of mass ramped at "
    << "20 N/s along one of the LP's in-plane directions (the palm's +x, +y, -x, -y) until the object has slid "
    << "2 mm against the fingers' distal links (their mean). Slip load: the ramped force just before; ratio: slip "
    << "load over the LP's limit along that direction. A ramp that reached 400 N, or a grip that dropped before "
    << "it, has no ratio. Four LPs over the same contacts: the recorded one (TrialResult::wrench_force_n, the "
    << "drives as they act: each proximal motor pushes its closing torque T, within a factor 1.25 either way; "
    << "its ratchet holds up to 2 T only when the finger is on its catch at the end of the hold or the load moves "
    << "the object into that finger; the distal servo holds 2 T either way, a broken-away distal motor pushes T), "
    << "the same with each push exactly T (exact), the first version's (every joint within its drive's hold, "
    << "2 T, either way: any finger may push with what its ratchet holds; holds), and every joint within T "
    << "either way (closing torque). Spearman: of the LP's limit with the slip load over the pairs.\n\n"
    << "| | pairs | median ratio | Spearman | median ratio, exact | Spearman, exact | median ratio, holds | "
       "Spearman, holds | median ratio, closing torque | Spearman, closing torque |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& set : order) {
    auto it = subsets.find(set);
    if (it == subsets.end()) continue;
    const std::size_t pairs = it->second[0].ratios.size();
    w << "| " << set << " | " << pairs;
    // Another LP's median over fewer pairs (an LP with no figure for some) says over how many.
    for (const WrenchPairs& p : it->second)
      w << " | " << n(medianOf(p.ratios), 2)
        << (p.ratios.size() != pairs ? " (" + std::to_string(p.ratios.size()) + " pairs)" : "") << " | "
        << (p.ratios.size() > 2 ? n(spearmanCorrelation(p.predicted, p.measured), 3) : "-");
    w << " |\n";
  }
  w << "\n| shape | mu | direction deg | slip load N | LP N | ratio | LP, exact N | ratio | LP, holds N | ratio | "
       "LP, closing torque N | ratio | total normal N |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& k : cases) {
    w << "| " << k.shape << " | " << formatShortest(k.mu) << " | " << formatShortest(22.5 * k.direction) << " | "
      << (k.r.held ? n(k.r.load_n, 2) : "dropped");
    for (double lp : {k.r.predicted_n, k.r.predicted_exact_n, k.r.predicted_hold_n, k.r.predicted_motor_n})
      w << " | " << n(lp, 2) << " | " << n(k.r.load_n / lp, 2);
    w << " | " << n(k.r.normal_force_n, 2) << " |\n";
  }
  return w.str();
}

void wrenchStudy(const Opts& o, std::ostringstream& md) {
  WrenchGrips grips;
  std::vector<WrenchCase> cases = wrenchCases(o, &grips);
  std::fprintf(stderr, "fidelity: wrench ramps, %zu grips x 4 directions (%zu ramps)\n", grips.size(), cases.size());
  runWrenchCases(o, grips, cases);
  const WrenchSubsets subsets = writeWrenchCsv(o, cases);
  const std::string w = wrenchMarkdown(o, cases, subsets, grips.size());
  io::writeFileAtomic(o.out + "/wrench_validation.md", w);
  md << "\n" << w;
}

// One comparison of the probability study, as a table row and a CSV row.
void probabilityRow(const std::string& name, const campaign::ProbabilityRow& r, std::ostringstream& csv,
                    std::ostringstream& md) {
  io::writeCsvRow(csv, {name, std::to_string(r.grips), std::to_string(r.samples), std::to_string(r.trials),
                        n(r.agreement), n(r.kappa), n(r.p_mad), n(r.brier), n(r.p_at_mean), n(r.p_ref_mean),
                        std::to_string(r.uncertain)});
  md << "| " << name << " | " << r.grips << " | " << r.trials << " | " << n(r.agreement) << " | " << n(r.kappa)
     << " | " << n(r.p_mad) << " | " << n(r.brier) << " | " << n(r.p_at_mean) << " | " << n(r.p_ref_mean) << " | "
     << r.uncertain << " |\n";
}

void writeProbabilityGrips(std::ostringstream& csv, const std::string& name,
                           const std::vector<campaign::ProbabilityPair>& pairs) {
  for (const auto& p : pairs)
    io::writeCsvRow(csv, {name, p.c.shape, std::to_string(p.c.config_id), std::to_string(p.c.rank),
                          formatShortest(p.c.conditions.mu), formatShortest(p.c.conditions.weight),
                          std::to_string(p.at.trials.size()), n(p.at.clean.p), n(p.ref.clean.p),
                          n(p.at.held_or_clean.p), n(p.ref.held_or_clean.p), std::to_string(p.at.outcomes[3]),
                          std::to_string(p.ref.outcomes[3])});
}

// The verdicts as probabilities: each grip's clean rate over K perturbed trials at the default
// setting, against its reference on the same perturbations, against itself on other
// perturbations (the sampling floor of K trials), and (Bullet's study) against MuJoCo.
void probabilityStudy(const Opts& o, std::ostringstream& md) {
  io::ImageScale scale;
  scale.size_mm = o.size_mm;
  std::vector<campaign::FidelityCase> grips = campaign::probabilitySample(o.shapes, scale);
  if (o.grips > 0 && o.grips < static_cast<int>(grips.size())) {
    std::vector<campaign::FidelityCase> every;
    const double step = double(grips.size()) / o.grips;
    for (int i = 0; i < o.grips; ++i) every.push_back(grips[static_cast<std::size_t>(i * step)]);
    grips = every;
  }
  physics::PhysicsSettings at = o.base;
  at.disturbance = false;  // it never changes the outcome
  std::ostringstream csv, gcsv;
  io::writeCsvRow(csv, {"comparison", "grips", "samples", "trials", "label_agreement", "kappa", "p_mad", "brier",
                        "p_mean", "p_ref_mean", "uncertain_ref"});
  io::writeCsvRow(gcsv, {"comparison", "shape", "config_id", "rank", "mu", "weight", "samples", "p_clean",
                         "p_clean_ref", "p_held_or_clean", "p_held_or_clean_ref", "unstable", "unstable_ref"});
  const physics::SamplePerturbation pert;
  md << "\n## Verdicts as probabilities\n\n"
     << grips.size() << " grips: every built-in shape";
  if (!o.shapes.empty()) md << " and " << o.shapes.size() << " shape files (images at " << formatShortest(o.size_mm)
                            << " mm)";
  md << ", each shape's two best configurations and its worst, one condition each (mu 0.3, 0.8, 1.5 and weight 1, "
     << "3 in turn, palm error 2 mm). Each grip's verdict is its clean rate over " << o.samples << " trials, each "
     << "perturbed (palm " << formatShortest(pert.palm_mm) << " mm and yaw " << formatShortest(pert.yaw_deg)
     << " deg added in quadrature to the palm error, mu and mass x (1 +- " << formatShortest(pert.mu_rel) << ")). "
     << "Label agreement and kappa compare single trials on the same perturbed conditions; p MAD is the mean over "
     << "grips of the absolute difference of the two clean rates; Brier is the mean square difference of each "
     << "single label from the other side's rate. The sampling floor compares the default with itself on other "
     << "perturbations: two estimates from " << o.samples << " trials differ by this much by chance alone. "
     << "Uncertain: grips whose second rate lies strictly between 0.1 and 0.9.\n\n"
     << "| comparison | grips | trials | label agreement | kappa | p MAD | Brier | mean p | mean p (second) | "
        "uncertain |\n|---|---|---|---|---|---|---|---|---|---|\n";
  auto compare = [&](const std::string& name, const physics::PhysicsSettings& ref, std::uint64_t seed_offset) {
    std::fprintf(stderr, "fidelity: %zu grips x %d samples, %s\n", grips.size(), o.samples, name.c_str());
    auto cases = grips;
    const auto pairs = campaign::runProbability(cases, at, ref, o.samples, o.jobs, pert, seed_offset);
    probabilityRow(name, campaign::summariseProbability(pairs), csv, md);
    writeProbabilityGrips(gcsv, name, pairs);
  };
  compare("default vs reference", campaign::referenceOf(at), 0);
  compare("default vs itself (sampling floor)", at, 0x5a3d1e);
  if (o.base.engine == physics::EngineKind::Bullet) {
    physics::PhysicsSettings mujoco = at;
    mujoco.engine = physics::EngineKind::Mujoco;
    compare("bullet vs mujoco", mujoco, 0);
  }
  io::writeFileAtomic(o.out + "/probability.csv", csv.str());
  io::writeFileAtomic(o.out + "/probability_grips.csv", gcsv.str());
}

void run(Opts& o) {
  applyPhysicsOptions(o.physics_items, o.base);
  if (const std::string problem = o.base.validate(); !problem.empty()) throw InputError("physics", problem);
  auto wants = [&](const std::string& study) {
    return std::find(o.studies.begin(), o.studies.end(), study) != o.studies.end();
  };
  std::filesystem::create_directories(o.out);
  const auto cases = campaign::fidelitySample(o.trials);
  std::ostringstream md;
  const std::string engine = physics::engineName(o.base.engine);
  md << "# Physics oracle fidelity: " << engine << "\n\n"
     << "Regenerate: `make fidelity` (both engines; `build/gripsim fidelity --engine " << engine << " --out "
     << o.out << "` with each MPEG-7 silhouette of tests/data/mpeg7 as a `--shape`).\n\n";
  if (wants("convergence")) convergenceStudy(o, cases, md);
  if (wants("sensitivity")) sensitivityStudy(o, cases, md);
  if (wants("disturbance")) disturbanceStudy(o, cases, md);
  if (wants("probability")) probabilityStudy(o, md);
  if (wants("ramp")) frictionRampStudy(o, md);
  if (wants("wrench")) wrenchStudy(o, md);
  // The wrench study alone writes its own page (wrench_validation.md), not the README of the others.
  if (!(o.studies.size() == 1 && o.studies[0] == "wrench")) io::writeFileAtomic(o.out + "/README.md", md.str());
  std::printf("%s", md.str().c_str());
}

}  // namespace

void addFidelityCommand(CLI::App& app) {
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "fidelity", "the physics oracle's convergence study, noise floor, disturbance check, verdicts as probabilities "
                  "and friction-law ramp");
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
  addPhysicsOption(*cmd, o->physics_items);
  cmd->add_option("--studies", o->studies, "the studies to run, in page order")
      ->delimiter(',')
      ->check(CLI::IsMember({"convergence", "sensitivity", "disturbance", "probability", "ramp", "wrench"}))
      ->capture_default_str();
  cmd->add_option("--samples", o->samples, "perturbed trials per grip in the probability study")
      ->check(CLI::Range(2, 1000))->capture_default_str();
  cmd->add_option("--grips", o->grips, "grips of the probability study (0: every grip of its sample)")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  cmd->add_option("--shape", o->shapes, "shape files (contours, images, meshes) beside the built-in shapes in the "
                  "probability and wrench studies; repeatable");
  cmd->add_option("--size-mm", o->size_mm, "longest side of the --shape images, mm")
      ->check(CLI::Range(1.0, 2000.0))->capture_default_str();
  cmd->callback([o] { run(*o); });
}

}  // namespace gripsim::cli
