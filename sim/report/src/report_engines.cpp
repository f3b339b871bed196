// The report's Two engines section: every engine's trials counted, then, for each pair of the
// store's engines, the same trials run by both, paired by key; their outcomes, label agreement,
// measures (Bland-Altman), wrench spaces, every predictor's AUC under each engine's labels and
// the largest disagreements. Engines are never pooled.
#include "report_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>

#include "gripsim/campaign/fidelity.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"

namespace gripsim::report::detail {

// The store's trials of one engine, as report data of their own.
ReportData engineData(const ReportData& data, physics::EngineKind e) {
  ReportData d{data.db_path, data.campaign, {}};
  for (const auto& t : data.trials)
    if (t.trial.key.engine == e) d.trials.push_back(t);
  return d;
}

namespace {

bool usedTrial(const TrialRecord& r) {
  const std::string status = campaign::storedStatus(r);
  return status == "success" || status == "failure";
}

// A trial's graded outcome, or "error" when it threw; and why it is not clean.
std::string outcomeText(const TrialRecord& r) {
  return r.error.empty() ? std::string(physics::outcomeName(r.result.outcome)) : campaign::storedStatus(r);
}

std::string reasonText(const TrialRecord& r) {
  if (!r.error.empty()) return r.error;
  return r.result.status == physics::TrialStatus::Unstable ? r.result.unstable_reason : r.result.failure_reason;
}

// The labels of a trial: clean (the stored success) and held-or-clean; a trial that was
// unstable or failed to run has neither.
int cleanLabel(const TrialRecord& r) { return usedTrial(r) && r.result.success ? 1 : 0; }

int heldLabel(const TrialRecord& r) { return usedTrial(r) && physics::heldOrClean(r.result.outcome) ? 1 : 0; }

// The measures compared between the engines.
struct EngineMeasure {
  const char* name;
  double (*of)(const TrialRecord&);
};

const std::array<EngineMeasure, 5> kEngineMeasures{{
    {"rotation_out_of_plane_deg", [](const TrialRecord& r) { return r.result.rotation_out_of_plane_deg; }},
    {"in_hand_shift_mm", [](const TrialRecord& r) { return r.result.in_hand_shift_mm; }},
    {"largest_slide_mm", [](const TrialRecord& r) { return campaign::largestSlideMm(r.result); }},
    {"peak_pad_force_n", [](const TrialRecord& r) { return r.result.peak_pad_force_n; }},
    {"resisted_force_n", [](const TrialRecord& r) { return r.result.resisted_force_n; }},
}};

// One trial (shape, configuration, condition, repeat) that both engines of a pair ran; [0] the first's.
struct EnginePair {
  std::array<const TrialRecord*, 2> trial{};
  std::array<int, 2> used{-1, -1};  // into each engine's Prepared::used; -1: unstable or an error
  int shape = 0;                    // into EnginePairs::shape_names
  bool bothUsed() const { return used[0] >= 0 && used[1] >= 0; }
};

struct EnginePairs {
  std::array<std::string, 2> names;
  std::vector<std::string> shape_names;       // of the pairs, sorted
  std::vector<EnginePair> pairs;              // in trial-key order
  std::vector<std::vector<int>> shape_used;   // per shape: the pairs whose trials were both used
  // The used pairs of the drawn shapes (a shape drawn twice counts twice).
  std::vector<int> usedOf(const std::vector<int>& shapes) const {
    std::vector<int> out;
    for (int s : shapes) out.insert(out.end(), shape_used[static_cast<std::size_t>(s)].begin(),
                                    shape_used[static_cast<std::size_t>(s)].end());
    return out;
  }
  std::vector<int> allShapes() const {
    std::vector<int> s(shape_names.size());
    std::iota(s.begin(), s.end(), 0);
    return s;
  }
};

// Pairs two engines' trials by key. prep[k]: engine k's prepared trials, nullptr when it has
// no used trial.
EnginePairs pairEngines(const std::array<const EngineTrials*, 2>& engines, const std::array<const Prepared*, 2>& prep) {
  EnginePairs ep;
  ep.names = {engines[0]->name, engines[1]->name};
  const std::array<const ReportData*, 2> data{&engines[0]->data, &engines[1]->data};
  std::array<std::map<const TrialRecord*, int>, 2> used_index;
  for (int k = 0; k < 2; ++k)
    if (prep[static_cast<std::size_t>(k)])
      for (std::size_t i = 0; i < prep[static_cast<std::size_t>(k)]->used.size(); ++i)
        used_index[static_cast<std::size_t>(k)][prep[static_cast<std::size_t>(k)]->used[i]] = static_cast<int>(i);
  std::map<std::string, const TrialRecord*> second;
  for (const auto& t : data[1]->trials) second[t.trial.key.text()] = &t;
  std::map<std::string, int> shape_index;
  for (const auto& t : data[0]->trials) {
    const auto it = second.find(t.trial.key.text());
    if (it == second.end()) continue;
    EnginePair p;
    p.trial = {&t, it->second};
    for (std::size_t k = 0; k < 2; ++k) {
      const auto u = used_index[k].find(p.trial[k]);
      if (u != used_index[k].end()) p.used[k] = u->second;
    }
    shape_index.emplace(t.trial.key.shape, 0);
    ep.pairs.push_back(p);
  }
  std::sort(ep.pairs.begin(), ep.pairs.end(),
            [](const EnginePair& a, const EnginePair& b) { return a.trial[0]->trial.key < b.trial[0]->trial.key; });
  for (auto& [name, index] : shape_index) {
    index = static_cast<int>(ep.shape_names.size());
    ep.shape_names.push_back(name);
  }
  ep.shape_used.resize(ep.shape_names.size());
  for (std::size_t i = 0; i < ep.pairs.size(); ++i) {
    EnginePair& p = ep.pairs[i];
    p.shape = shape_index.at(p.trial[0]->trial.key.shape);
    if (p.bothUsed()) ep.shape_used[static_cast<std::size_t>(p.shape)].push_back(static_cast<int>(i));
  }
  return ep;
}

// Every stored trial by engine.
ReportTable enginesTable(const std::vector<EngineTrials>& engines, const std::string& primary) {
  ReportTable t{"engines", "Two engines",
                "The same trials (shape, configuration, conditions and seed) run by both engines. Every stored trial "
                "by engine and graded outcome; the rates are over the trials that succeeded or failed. Every table "
                "before this section is over the " + primary + " trials only: the engines are never pooled "
                "(gripsim report --engine ENGINE reports another engine's). Pairs below: a trial both engines ran.",
                {"engine", "n_trials", "n_clean", "n_held", "n_dropped", "n_unstable", "n_error", "clean_rate",
                 "held_or_clean_rate"},
                {}};
  for (const EngineTrials& e : engines) {
    std::map<std::string, long> n;
    long used = 0, clean = 0, held = 0;
    for (const auto& r : e.data.trials) {
      n[outcomeText(r)] += 1;
      used += usedTrial(r);
      clean += cleanLabel(r);
      held += heldLabel(r);
    }
    const double u = static_cast<double>(used);
    t.rows.push_back({e.name, static_cast<long>(e.data.trials.size()), n["clean"],
                      n["held"], n["dropped"], n["unstable"], n["error"], used ? clean / u : kNaN,
                      used ? held / u : kNaN});
  }
  return t;
}

const std::array<const char*, 5> kOutcomeNames{"clean", "held", "dropped", "unstable", "error"};

// The headline figures under each engine, each over that engine's own used trials, with the
// difference; its interval pairs the bootstrap draws when both engines graded the same shapes.
ReportTable engineHeadlineTable(const std::array<const Prepared*, 2>& prep, const std::array<std::string, 2>& names,
                                const ReportOptions& opt, EngineComparison* headline) {
  const std::string& a = names[0];
  const std::string& b = names[1];
  ReportTable t{"engines_headline", "Two engines: the headline figures under each",
                "Each figure of the page's headline computed over " + a + "'s and over " + b +
                    "'s own used trials (the same campaign), and the difference " + b + " - " + a +
                    " with a 95% percentile bootstrap interval over shapes (the same shapes drawn for both; none "
                    "when the engines graded different shapes). AUCs oriented as the criteria table; top1_clean: "
                    "the mean over shapes of the clean rate of each shape's rank-1 tried grip by the sum.",
                {"figure", a, b, "delta", "delta_lo", "delta_hi"},
                {}};
  if (!prep[0] || !prep[1]) {
    t.note = "One engine has no trial that succeeded or failed: no figures to compare.";
    return t;
  }
  const bool paired = prep[0]->g.shape_names == prep[1]->g.shape_names;
  const auto row = [&](const std::string& figure, double va, double vb, const std::vector<double>& ra,
                       const std::vector<double>& rb) {
    std::vector<double> d;
    for (std::size_t r = 0; paired && r < ra.size() && r < rb.size(); ++r) d.push_back(rb[r] - ra[r]);
    const auto ci = stats::percentileInterval(d);
    t.rows.push_back({figure, va, vb, vb - va, ci.lo, ci.hi});
    return ci;
  };
  for (const char* name : {"quality", "grasp_quality", "epsilon"}) {
    const PredictorStats sa = predictorStats(prep[0]->predictor(name), *prep[0], opt);
    const PredictorStats sb = predictorStats(prep[1]->predictor(name), *prep[1], opt);
    const auto ci = row(std::string(name) + " auc_within", sa.auc_within, sb.auc_within, sa.within_replicates,
                        sb.within_replicates);
    row(std::string(name) + " auc_pooled", sa.auc, sb.auc, sa.auc_replicates, sb.auc_replicates);
    if (std::string(name) == "quality") {
      headline->quality_within = {sa.auc_within, sb.auc_within};
      headline->within_delta = sb.auc_within - sa.auc_within;
      headline->within_delta_lo = ci.lo;
      headline->within_delta_hi = ci.hi;
    }
  }
  // The sum's rank-1 pick per shape under each engine's labels.
  std::array<std::vector<double>, 2> top1;
  for (std::size_t e = 0; e < 2; ++e) {
    const Predictor& q = prep[e]->predictor("quality");
    const auto cv = configValues(q, prep[e]->g);
    for (int s = 0; s < prep[e]->shapes(); ++s)
      top1[e].push_back(selectOnShape(q, cv, prep[e]->g, s, 1).value_or(ShapeSelection{s, 0, 0, kNaN, kNaN}).top1_rate);
  }
  const auto meanOf = [](const std::vector<double>& v, const std::vector<int>& drawn) {
    std::vector<double> x;
    for (int i : drawn)
      if (std::isfinite(v[static_cast<std::size_t>(i)])) x.push_back(v[static_cast<std::size_t>(i)]);
    return mean(x);
  };
  const auto all = [](std::size_t n) {
    std::vector<int> v(n);
    std::iota(v.begin(), v.end(), 0);
    return v;
  };
  std::array<std::vector<double>, 2> reps;
  for (std::size_t e = 0; e < 2; ++e)
    reps[e] = stats::bootstrapGroups(static_cast<int>(top1[e].size()), opt.bootstrap, opt.seed,
                                     [&](const std::vector<int>& drawn) { return meanOf(top1[e], drawn); });
  row("top1_clean by quality", meanOf(top1[0], all(top1[0].size())), meanOf(top1[1], all(top1[1].size())), reps[0],
      reps[1]);
  std::array<double, 2> clean{};
  for (std::size_t e = 0; e < 2; ++e)
    clean[e] = static_cast<double>(prep[e]->successes) / static_cast<double>(prep[e]->n());
  t.rows.push_back({"clean_rate", clean[0], clean[1], clean[1] - clean[0], kNaN, kNaN});
  return t;
}

// The outcomes of every pair, one engine's against the other's.
ReportTable engineOutcomesTable(const EnginePairs& ep) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_outcomes", "Two engines: outcomes of each pair",
                "Every trial both engines ran: its graded outcome under " + a + " (rows) and under " + b +
                    " (columns); the diagonal agrees.",
                {"outcome_" + a}, {}};
  for (const char* o : kOutcomeNames) t.columns.push_back(b + "_" + o);
  t.columns.push_back("n_pairs");
  std::vector<long> column_sums(kOutcomeNames.size(), 0);
  for (const char* row : kOutcomeNames) {
    std::vector<ReportCell> cells{row};
    long total = 0;
    for (std::size_t c = 0; c < kOutcomeNames.size(); ++c) {
      const long n = std::count_if(ep.pairs.begin(), ep.pairs.end(), [&](const EnginePair& p) {
        return outcomeText(*p.trial[0]) == row && outcomeText(*p.trial[1]) == kOutcomeNames[c];
      });
      cells.emplace_back(n);
      total += n;
      column_sums[c] += n;
    }
    cells.emplace_back(total);
    t.rows.push_back(std::move(cells));
  }
  std::vector<ReportCell> all{"all"};
  for (long n : column_sums) all.emplace_back(n);
  all.emplace_back(static_cast<long>(ep.pairs.size()));
  t.rows.push_back(std::move(all));
  return t;
}

// Agreement of the engines' labels over pairs.
struct LabelAgreement {
  long n = 0, both = 0, first_only = 0, second_only = 0, neither = 0;
  double agreement = kNaN, kappa = kNaN;
};

LabelAgreement labelAgreement(const EnginePairs& ep, const std::vector<int>& pairs, int (*label)(const TrialRecord&)) {
  LabelAgreement g;
  std::vector<int> a, b;
  for (int i : pairs) {
    const EnginePair& p = ep.pairs[static_cast<std::size_t>(i)];
    a.push_back(label(*p.trial[0]));
    b.push_back(label(*p.trial[1]));
    g.both += a.back() && b.back();
    g.first_only += a.back() && !b.back();
    g.second_only += !a.back() && b.back();
    g.neither += !a.back() && !b.back();
  }
  g.n = static_cast<long>(a.size());
  if (g.n > 0) g.agreement = static_cast<double>(g.both + g.neither) / static_cast<double>(g.n);
  g.kappa = stats::cohenKappa(a, b);
  return g;
}

// Label agreement and Cohen's kappa on the clean and the held-or-clean label.
ReportTable engineAgreementTable(const EnginePairs& ep, const ReportOptions& opt, EngineComparison* headline) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_agreement", "Two engines: label agreement",
                "Over the pairs whose trials both succeeded or failed (an unstable trial or one that threw has no "
                "label): how often the engines give a trial the same label, and Cohen's kappa (agreement beyond "
                "what each engine's own rate of the label gives by chance; 1: always alike, 0: chance). Clean is "
                "the stored success of the other tables. Intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").",
                {"label", "n_pairs", "n_both", "n_" + a + "_only", "n_" + b + "_only", "n_neither", "agreement",
                 "agreement_lo", "agreement_hi", "kappa", "kappa_lo", "kappa_hi"},
                {}};
  const std::pair<const char*, int (*)(const TrialRecord&)> labels[] = {{"clean", cleanLabel},
                                                                        {"held_or_clean", heldLabel}};
  for (const auto& [name, label] : labels) {
    const LabelAgreement g = labelAgreement(ep, ep.usedOf(ep.allShapes()), label);
    std::vector<double> agreements;
    const auto kappas = stats::bootstrapGroups(
        static_cast<int>(ep.shape_names.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          const LabelAgreement d = labelAgreement(ep, ep.usedOf(drawn), label);
          agreements.push_back(d.agreement);
          return d.kappa;
        });
    const auto ci_a = stats::percentileInterval(agreements), ci_k = stats::percentileInterval(kappas);
    t.rows.push_back({name, g.n, g.both, g.first_only, g.second_only, g.neither, g.agreement, ci_a.lo, ci_a.hi,
                      g.kappa, ci_k.lo, ci_k.hi});
    const bool clean = std::string(name) == "clean";
    (clean ? headline->clean_agreement : headline->held_agreement) = g.agreement;
    (clean ? headline->clean_kappa : headline->held_kappa) = g.kappa;
    (clean ? headline->clean_kappa_lo : headline->held_kappa_lo) = ci_k.lo;
    (clean ? headline->clean_kappa_hi : headline->held_kappa_hi) = ci_k.hi;
    headline->pairs = g.n;
  }
  return t;
}

// A measure of the used pairs where both values are finite (both_held: and both trials held
// or clean), first engine's and second's.
std::array<std::vector<double>, 2> measurePairs(const EnginePairs& ep, const EngineMeasure& m, bool both_held) {
  std::array<std::vector<double>, 2> v;
  for (const auto& p : ep.pairs) {
    if (!p.bothUsed() || (both_held && !(heldLabel(*p.trial[0]) && heldLabel(*p.trial[1])))) continue;
    const double x = m.of(*p.trial[0]), y = m.of(*p.trial[1]);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    v[0].push_back(x);
    v[1].push_back(y);
  }
  return v;
}

// Bland-Altman bias and limits of agreement of the measures.
ReportTable engineBlandAltmanTable(const EnginePairs& ep) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_bland_altman", "Two engines: agreement of the measures",
                "Bland-Altman: for each measure, the differences " + b + " - " + a +
                    " over the pairs where both values are finite, their mean (bias), standard deviation and 95% "
                    "limits of agreement (bias -+ 1.96 sd), over the pairs both engines held (clean or held: the "
                    "measures of a grip) and over every pair whose trials both succeeded or failed (a dropped "
                    "object's tilt and shift describe its fall). Tilt: rotation out of the grasp plane at the end; "
                    "shift: in-hand shift of the object's centre, closing to end; slide: the largest finger slide "
                    "along the object; pad force: the largest finger normal force from the lift on; resisted force: "
                    "the disturbance phase's in-plane force (held grips only).",
                {"measure", "pairs", "n_pairs", "mean_" + a, "mean_" + b, "bias", "sd", "loa_lo", "loa_hi"},
                {}};
  for (const auto& m : kEngineMeasures)
    for (const bool both_held : {true, false}) {
      const auto v = measurePairs(ep, m, both_held);
      const stats::BlandAltman ba = stats::blandAltman(v[0], v[1]);
      t.rows.push_back({m.name, both_held ? "both held or clean" : "all used", ba.n, mean(v[0]), mean(v[1]), ba.bias,
                        ba.sd, ba.lo, ba.hi});
    }
  return t;
}

// The wrench space's measures of the same trials under both engines (not among kEngineMeasures,
// which also order the disagreements).
const std::array<EngineMeasure, 4> kEngineWrenchMeasures{{
    {"wrench_force_n", [](const TrialRecord& r) { return r.result.wrench_force_n; }},
    {"wrench_torque_nmm", [](const TrialRecord& r) { return r.result.wrench_torque_nmm; }},
    {"grip_force_n", [](const TrialRecord& r) { return r.result.grip_force_n; }},
    {"wrench_force_ratio", [](const TrialRecord& r) { return r.result.wrench_force_ratio; }},
}};

double medianRatio(const std::array<std::vector<double>, 2>& v) {
  std::vector<double> r;
  for (std::size_t i = 0; i < v[0].size(); ++i)
    if (v[0][i] > 0 && v[1][i] > 0) r.push_back(v[1][i] / v[0][i]);
  return median(r);
}

// The wrench space under both engines: median ratio and Bland-Altman over the pairs both held.
ReportTable engineWrenchTable(const EnginePairs& ep, const ReportOptions& opt) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_wrench", "Two engines: the grip's wrench space",
                "The wrench space's measures of the same trials, over the pairs both engines held (clean or held) "
                "where both have a figure: wrench_force_n (N), the weakest in-plane force the grip balances at the "
                "end of the hold, wrench_torque_nmm (N mm), grip_force_n (N, the sum of the normal forces) and "
                "wrench_force_ratio. median_ratio is the median of " + b + " / " + a + " (pairs with both "
                "positive), with a 95% percentile bootstrap interval over shapes (" + std::to_string(opt.bootstrap) +
                " replicates); within_20pct the share of pairs whose ratio lies in [0.8, 1.25]; bias, sd and the "
                "95% limits of agreement (bias -+ 1.96 sd) are Bland-Altman's on the differences " + b + " - " + a +
                ", and on the ratio (Bland-Altman on the logarithms, pairs with both positive: a few wedged grips "
                "of hundreds of newtons in one engine dominate the differences): ratio_loa_lo and ratio_loa_hi, the "
                "ratio's 95% limits of agreement, exp(mean -+ 1.96 sd of log(" + b + " / " + a + ")). only_" + a +
                " and only_" + b + ": held pairs where one engine alone has a figure (the other's LP had none: its "
                "note says why). The figures are those the campaign stored.",
                {"measure", "n_pairs", "only_" + a, "only_" + b, "mean_" + a, "mean_" + b, "median_ratio", "ratio_lo",
                 "ratio_hi", "within_20pct", "ratio_loa_lo", "ratio_loa_hi", "bias", "sd", "loa_lo", "loa_hi"},
                {}};
  for (const auto& m : kEngineWrenchMeasures) {
    const auto v = measurePairs(ep, m, true);
    long only_a = 0, only_b = 0;
    for (const auto& p : ep.pairs) {
      if (!p.bothUsed() || !(heldLabel(*p.trial[0]) && heldLabel(*p.trial[1]))) continue;
      const bool fa = std::isfinite(m.of(*p.trial[0])), fb = std::isfinite(m.of(*p.trial[1]));
      only_a += fa && !fb;
      only_b += fb && !fa;
    }
    long within = 0, ratios = 0;
    std::array<std::vector<double>, 2> logs;
    for (std::size_t i = 0; i < v[0].size(); ++i)
      if (v[0][i] > 0 && v[1][i] > 0) {
        const double r = v[1][i] / v[0][i];
        ++ratios;
        within += r >= 0.8 && r <= 1.25;
        logs[0].push_back(std::log(v[0][i]));
        logs[1].push_back(std::log(v[1][i]));
      }
    const stats::BlandAltman log_ba = stats::blandAltman(logs[0], logs[1]);
    const auto ci = stats::percentileInterval(stats::bootstrapGroups(
        static_cast<int>(ep.shape_names.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          std::array<std::vector<double>, 2> d;
          for (int i : ep.usedOf(drawn)) {
            const EnginePair& p = ep.pairs[static_cast<std::size_t>(i)];
            if (!(heldLabel(*p.trial[0]) && heldLabel(*p.trial[1]))) continue;
            const double x = m.of(*p.trial[0]), y = m.of(*p.trial[1]);
            if (!std::isfinite(x) || !std::isfinite(y)) continue;
            d[0].push_back(x);
            d[1].push_back(y);
          }
          return medianRatio(d);
        }));
    const stats::BlandAltman ba = stats::blandAltman(v[0], v[1]);
    t.rows.push_back({m.name, ba.n, only_a, only_b, mean(v[0]), mean(v[1]), medianRatio(v), ci.lo, ci.hi,
                      ratios > 0 ? double(within) / double(ratios) : kNaN, std::exp(log_ba.lo), std::exp(log_ba.hi),
                      ba.bias, ba.sd, ba.lo, ba.hi});
  }
  return t;
}

// Per shape and engine: the oriented scores and both labels of its used pairs where the
// predictor (p0 under the first engine, p1 under the second) has a value under both.
struct AucSide {
  std::vector<double> score;
  std::vector<int> clean, held;
};
std::vector<std::array<AucSide, 2>> aucSides(const EnginePairs& ep, const Predictor& p0, const Predictor& p1) {
  const std::size_t n_shapes = ep.shape_names.size();
  std::vector<std::array<AucSide, 2>> by_shape(n_shapes);
  for (std::size_t s = 0; s < n_shapes; ++s)
    for (int i : ep.shape_used[s]) {
      const EnginePair& pair = ep.pairs[static_cast<std::size_t>(i)];
      const auto u0 = static_cast<std::size_t>(pair.used[0]), u1 = static_cast<std::size_t>(pair.used[1]);
      if (!std::isfinite(p0.value[u0]) || !std::isfinite(p1.value[u1])) continue;
      const std::array<double, 2> score{p0.score(u0), p1.score(u1)};
      for (std::size_t e = 0; e < 2; ++e) {
        by_shape[s][e].score.push_back(score[e]);
        by_shape[s][e].clean.push_back(cleanLabel(*pair.trial[e]));
        by_shape[s][e].held.push_back(heldLabel(*pair.trial[e]));
      }
    }
  return by_shape;
}

// Each engine's AUC under both labels over the pairs of the drawn shapes (a shape drawn twice
// counts twice).
struct EngineAucs {
  std::array<double, 2> clean{kNaN, kNaN}, held{kNaN, kNaN};
  std::array<long, 2> n_clean{}, n_held{};
  long n = 0;
};
EngineAucs engineAucs(const std::vector<std::array<AucSide, 2>>& by_shape, const std::vector<int>& shapes) {
  std::array<AucSide, 2> all;
  for (int s : shapes)
    for (std::size_t e = 0; e < 2; ++e) {
      const AucSide& from = by_shape[static_cast<std::size_t>(s)][e];
      all[e].score.insert(all[e].score.end(), from.score.begin(), from.score.end());
      all[e].clean.insert(all[e].clean.end(), from.clean.begin(), from.clean.end());
      all[e].held.insert(all[e].held.end(), from.held.begin(), from.held.end());
    }
  EngineAucs r;
  r.n = static_cast<long>(all[0].score.size());
  for (std::size_t e = 0; e < 2 && r.n > 0; ++e) {
    r.clean[e] = stats::rocAuc(all[e].score, all[e].clean);
    r.held[e] = stats::rocAuc(all[e].score, all[e].held);
    r.n_clean[e] = std::count(all[e].clean.begin(), all[e].clean.end(), 1);
    r.n_held[e] = std::count(all[e].held.begin(), all[e].held.end(), 1);
  }
  return r;
}

// Every predictor's AUC under each engine's labels and the difference, over the used pairs.
ReportTable engineAucTable(const EnginePairs& ep, const std::array<const Prepared*, 2>& prep, const ReportOptions& opt,
                           EngineComparison* headline) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_auc", "Two engines: every predictor under each engine",
                "ROC-AUC of every predictor (oriented as the criteria table) for each engine's labels of the same "
                "trials: the pairs whose trials both succeeded or failed and where the predictor has a value. The "
                "criteria, qualities and epsilon are the trial's own, the same under both engines; learned is each "
                "engine's own nested leave-one-shape-out probability, fitted to that engine's clean label. "
                "delta_auc = AUC(" + b + ") - AUC(" + a + "); intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) +
                    "), the same draws for both engines and their paired difference.",
                {"predictor", "better", "label", "n_pairs", "n_" + a + "_positive", "n_" + b + "_positive",
                 "auc_" + a, a + "_lo", a + "_hi", "auc_" + b, b + "_lo", b + "_hi", "delta_auc", "delta_lo",
                 "delta_hi"},
                {}};
  for (std::size_t e = 0; e < 2; ++e)
    if (!prep[e]) {
      t.note = "No " + ep.names[e] + " trial succeeded or failed: no AUC to compare.";
      return t;
    }
  const auto& preds0 = prep[0]->preds;
  const auto& preds1 = prep[1]->preds;
  GRIPSIM_DEMAND(preds0.size() == preds1.size());
  const std::size_t n_shapes = ep.shape_names.size();
  for (std::size_t k = 0; k < preds0.size(); ++k) {
    const Predictor& p0 = preds0[k];
    const Predictor& p1 = preds1[k];
    GRIPSIM_DEMAND(p0.name == p1.name && p0.higher_better == p1.higher_better);
    const std::vector<std::array<AucSide, 2>> by_shape = aucSides(ep, p0, p1);
    const auto aucsOf = [&](const std::vector<int>& shapes) { return engineAucs(by_shape, shapes); };
    const EngineAucs whole = aucsOf(ep.allShapes());
    std::array<std::vector<double>, 2> clean_rep, held_rep;
    std::vector<double> held_delta;
    const auto clean_delta = stats::bootstrapGroups(
        static_cast<int>(n_shapes), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
          const EngineAucs r = aucsOf(drawn);
          for (std::size_t e = 0; e < 2; ++e) {
            clean_rep[e].push_back(r.clean[e]);
            held_rep[e].push_back(r.held[e]);
          }
          held_delta.push_back(r.held[1] - r.held[0]);
          return r.clean[1] - r.clean[0];
        });
    const auto row = [&](const char* label, const std::array<double, 2>& auc, const std::array<long, 2>& positives,
                         const std::array<std::vector<double>, 2>& reps, const std::vector<double>& deltas) {
      const auto c0 = stats::percentileInterval(reps[0]), c1 = stats::percentileInterval(reps[1]);
      const auto cd = stats::percentileInterval(deltas);
      t.rows.push_back({p0.name, p0.higher_better ? "higher" : "lower", label, whole.n, positives[0], positives[1],
                        auc[0], c0.lo, c0.hi, auc[1], c1.lo, c1.hi, auc[1] - auc[0], cd.lo, cd.hi});
      return cd;
    };
    const stats::Interval cd = row("clean", whole.clean, whole.n_clean, clean_rep, clean_delta);
    row("held_or_clean", whole.held, whole.n_held, held_rep, held_delta);
    if (p0.name == "quality") {
      headline->quality_auc = whole.clean;
      headline->quality_delta = whole.clean[1] - whole.clean[0];
      headline->quality_delta_lo = cd.lo;
      headline->quality_delta_hi = cd.hi;
    }
  }
  return t;
}

// The trials on which the engines disagree most, with the files of their end-state snapshots.
ReportTable engineDisagreementsTable(const EnginePairs& ep, const ReportOptions& opt,
                                     std::vector<EngineSnapshot>* snapshots) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_disagreements", "Two engines: the largest disagreements",
                "The " + std::to_string(opt.disagreements) +
                    " trials on which the engines disagree most, ordered by the number of labels they give "
                    "differently (clean and held-or-clean, 0 to 2; an unstable trial or one that threw has neither), "
                    "then by the largest standardised difference of a measure (largest_z = |difference - bias| / sd "
                    "with the bias and sd of the measure's differences over every used pair, the engines_bland_altman "
                    "'all used' rows; over the pairs whose trials both succeeded or failed; largest_z_measure names "
                    "it), then by trial key. reason: why the trial was not clean. The snapshot columns name each "
                    "engine's rendered end state in this folder: tools/engine_snapshots.py DB DIR renders them "
                    "(gripsim snapshot) and rewrites the pages with them.",
                {"shape", "config_id", "rank", "condition_index", "repeat_index"},
                {}};
  addConditionColumns(t.columns);
  t.columns.insert(t.columns.end(), {"outcome_" + a, "reason_" + a, "outcome_" + b, "reason_" + b, "labels_differing",
                                     "largest_z", "largest_z_measure", "snapshot_" + a, "snapshot_" + b});
  std::array<stats::BlandAltman, kEngineMeasures.size()> all;
  for (std::size_t m = 0; m < kEngineMeasures.size(); ++m) {
    const auto v = measurePairs(ep, kEngineMeasures[m], false);
    all[m] = stats::blandAltman(v[0], v[1]);
  }
  struct Scored {
    int pair = 0, labels = 0;
    double z = kNaN;
    const char* measure = "";
  };
  std::vector<Scored> scored;
  for (std::size_t i = 0; i < ep.pairs.size(); ++i) {
    const EnginePair& p = ep.pairs[i];
    Scored s;
    s.pair = static_cast<int>(i);
    s.labels =
        (cleanLabel(*p.trial[0]) != cleanLabel(*p.trial[1])) + (heldLabel(*p.trial[0]) != heldLabel(*p.trial[1]));
    for (std::size_t m = 0; m < kEngineMeasures.size() && p.bothUsed(); ++m) {
      const double d = kEngineMeasures[m].of(*p.trial[1]) - kEngineMeasures[m].of(*p.trial[0]);
      if (!std::isfinite(d) || !(all[m].sd > 0)) continue;
      const double z = std::abs(d - all[m].bias) / all[m].sd;
      if (!(z <= s.z)) s.z = z, s.measure = kEngineMeasures[m].name;  // s.z starts as NaN
    }
    scored.push_back(s);
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& x, const Scored& y) {
    if (x.labels != y.labels) return x.labels > y.labels;
    const double zx = std::isnan(x.z) ? -1 : x.z, zy = std::isnan(y.z) ? -1 : y.z;
    return zx > zy;  // pairs are in key order already
  });
  scored.resize(std::min(scored.size(), static_cast<std::size_t>(std::max(0, opt.disagreements))));
  for (const Scored& s : scored) {
    const EnginePair& p = ep.pairs[static_cast<std::size_t>(s.pair)];
    const campaign::PlannedTrial& pt = p.trial[0]->trial;
    const auto& c = pt.conditions;
    const std::string stem = "engine_snapshots/" + fileStem(pt.key.shape) + "_config" +
                             std::to_string(pt.key.config_id) + "_c" + std::to_string(pt.key.condition) + "_r" +
                             std::to_string(pt.key.repeat) + "_";
    const std::array<std::string, 2> files{stem + a + ".png", stem + b + ".png"};
    std::vector<ReportCell> row = {pt.key.shape, pt.key.config_id, pt.rank, pt.key.condition, pt.key.repeat};
    addConditionCells(row, c);
    row.insert(row.end(), {outcomeText(*p.trial[0]), reasonText(*p.trial[0]), outcomeText(*p.trial[1]),
                           reasonText(*p.trial[1]), s.labels, s.z, s.measure, files[0], files[1]});
    t.rows.push_back(std::move(row));
    const std::string caption = pt.key.shape + " config " + std::to_string(pt.key.config_id) + ", mu " +
                                formatShortest(c.mu) + ", weight " + formatShortest(c.weight) + ", palm error " +
                                formatShortest(c.pos_error_mm) + " mm / " + formatShortest(c.yaw_error_deg) +
                                " deg, seed " + std::to_string(c.seed) + ": " + a + " " + outcomeText(*p.trial[0]) +
                                ", " + b + " " + outcomeText(*p.trial[1]);
    snapshots->push_back({caption, files, t.name, {a, b}});
  }
  return t;
}

// Every used pair with its measures under both engines: for the plots and readers.
ReportTable enginePairsTable(const EnginePairs& ep) {
  const std::string& a = ep.names[0];
  const std::string& b = ep.names[1];
  ReportTable t{"engines_pairs", "Two engines: every pair", "Every pair whose trials both succeeded or failed.",
                {"shape", "config_id", "condition_index", "repeat_index", "outcome_" + a, "outcome_" + b},
                {}};
  t.page_rows = 0;
  for (const auto& m : kEngineMeasures) {
    t.columns.push_back(std::string(m.name) + "_" + a);
    t.columns.push_back(std::string(m.name) + "_" + b);
  }
  for (const auto& m : kEngineWrenchMeasures) {
    t.columns.push_back(std::string(m.name) + "_" + a);
    t.columns.push_back(std::string(m.name) + "_" + b);
  }
  for (const auto& p : ep.pairs) {
    if (!p.bothUsed()) continue;
    const auto& k = p.trial[0]->trial.key;
    std::vector<ReportCell> row{k.shape, k.config_id, k.condition, k.repeat, outcomeText(*p.trial[0]),
                                outcomeText(*p.trial[1])};
    for (const auto& m : kEngineMeasures) {
      row.emplace_back(m.of(*p.trial[0]));
      row.emplace_back(m.of(*p.trial[1]));
    }
    for (const auto& m : kEngineWrenchMeasures) {
      row.emplace_back(m.of(*p.trial[0]));
      row.emplace_back(m.of(*p.trial[1]));
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

// The tables of one pair of engines appended to rep.tables (and its disagreements' snapshots
// to rep.engine_snapshots); their headline figures.
EngineComparison addPairTables(Report& rep, const std::array<const EngineTrials*, 2>& engines,
                               const std::array<const Prepared*, 2>& preps, const ReportOptions& opt) {
  const EnginePairs ep = pairEngines(engines, preps);
  EngineComparison cmp;
  cmp.engines = ep.names;
  rep.tables.push_back(engineHeadlineTable(preps, ep.names, opt, &cmp));
  rep.tables.push_back(engineOutcomesTable(ep));
  rep.tables.push_back(engineAgreementTable(ep, opt, &cmp));
  rep.tables.push_back(engineBlandAltmanTable(ep));
  rep.tables.push_back(engineWrenchTable(ep, opt));
  rep.tables.push_back(engineAucTable(ep, preps, opt, &cmp));
  rep.tables.push_back(engineDisagreementsTable(ep, opt, &rep.engine_snapshots));
  rep.tables.push_back(enginePairsTable(ep));
  return cmp;
}

// With more than one pair, each pair's tables are told apart by the pair's names: in the
// table's name, its title and the names its snapshots and headline point to.
void namePairTables(Report& rep, std::size_t first_table, std::size_t first_snapshot, EngineComparison& cmp) {
  const std::string prefix = "Two engines";
  cmp.tables = "_" + cmp.engines[0] + "_" + cmp.engines[1];
  for (std::size_t i = first_table; i < rep.tables.size(); ++i) {
    ReportTable& t = rep.tables[i];
    t.name += cmp.tables;
    if (t.title.compare(0, prefix.size(), prefix) == 0)
      t.title.insert(prefix.size(), ", " + cmp.engines[0] + " and " + cmp.engines[1]);
  }
  for (std::size_t i = first_snapshot; i < rep.engine_snapshots.size(); ++i) rep.engine_snapshots[i].table += cmp.tables;
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> enginePairIndices(std::size_t n) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
  return pairs;
}

void addEngineSection(Report& rep, const std::vector<EngineTrials>& engines, std::size_t primary, const Prepared& prep,
                      const ReportOptions& opt) {
  // Each other engine's predictors (its own learned fit), when it has used trials.
  std::vector<std::optional<Prepared>> own(engines.size());
  std::vector<const Prepared*> preps(engines.size(), nullptr);
  for (std::size_t k = 0; k < engines.size(); ++k) {
    if (k == primary) {
      preps[k] = &prep;
    } else if (std::any_of(engines[k].data.trials.begin(), engines[k].data.trials.end(), usedTrial)) {
      own[k] = prepare(engines[k].data, opt);
      preps[k] = &*own[k];
    }
  }
  rep.tables.push_back(enginesTable(engines, rep.engine));
  const auto pairs = enginePairIndices(engines.size());
  for (const auto& [i, j] : pairs) {
    const std::size_t first_table = rep.tables.size(), first_snapshot = rep.engine_snapshots.size();
    EngineComparison cmp = addPairTables(rep, {&engines[i], &engines[j]}, {preps[i], preps[j]}, opt);
    if (pairs.size() > 1) namePairTables(rep, first_table, first_snapshot, cmp);
    rep.engine_pairs.push_back(cmp);
  }
}

}  // namespace gripsim::report::detail
