// The report's tables per condition, measure, configuration and shape: success against the
// conditions (thesis 5.4), the measures against the criteria (7.3.1), the ROC and PR curves, the
// configurations, the per-shape AUCs, the gallery's grips and the trials' statuses.
#include "report_internal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>

#include "gripsim/analysis.hpp"
#include "gripsim/format.hpp"

namespace gripsim::report::detail {

namespace {

// Bins of a condition's values: one per distinct value when there are few, else quintiles.
std::vector<std::pair<double, double>> conditionBins(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  std::vector<double> distinct = v;
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  std::vector<std::pair<double, double>> bins;
  if (distinct.size() <= 8) {
    for (double d : distinct) bins.emplace_back(d, d);
    return bins;
  }
  double lo = v.front();
  for (int q = 1; q <= 5; ++q) {
    const double hi = v[std::min(v.size() - 1, (v.size() * static_cast<std::size_t>(q)) / 5)];
    if (q == 5 || hi > lo) bins.emplace_back(lo, q == 5 ? v.back() : hi);
    if (hi > lo) lo = hi;
  }
  return bins;
}

// Per used trial, the quartile of its configuration's quality rank within its shape (0: the
// shape's best quarter by the sum): quartiles pooled over shapes would sort shapes, not grips.
std::vector<int> withinShapeQuartiles(const Prepared& prep) {
  const Grouping& g = prep.g;
  const auto cq = configValues(prep.predictor("quality"), g);
  std::vector<int> config_quartile(g.config_id.size(), 0);
  for (const auto& configs : g.shape_configs) {
    std::vector<int> order = configs;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return cq[static_cast<std::size_t>(a)] < cq[static_cast<std::size_t>(b)];
    });
    for (std::size_t r = 0; r < order.size(); ++r)
      config_quartile[static_cast<std::size_t>(order[r])] = static_cast<int>(4 * r / order.size());
  }
  std::vector<int> out;
  for (int c : g.config_of) out.push_back(config_quartile[static_cast<std::size_t>(c)]);
  return out;
}

}  // namespace

// Success rate against friction, weight and positioning error, per within-shape quality quartile (thesis 5.4).
ReportTable conditionsTable(const Prepared& prep, const ReportOptions& opt) {
  const std::vector<int> quartile = withinShapeQuartiles(prep);
  ReportTable t{"conditions", "Conditions",
                "Clean rate against friction coefficient, weight index and palm positioning error, per quartile of "
                "the configurations' quality rank within their shape (quartile 1: each shape's best quarter of "
                "tried grips by the sum). The thesis (5.4) expects better quality to hold up under worse "
                "conditions. Intervals: 95% percentile bootstrap over shapes (" +
                    std::to_string(opt.bootstrap) + " replicates, seed " + std::to_string(opt.seed) + ").",
                {"condition", "value_lo", "value_hi", "quality_quartile", "n_shapes", "n_trials", "n_success",
                 "success_rate", "rate_lo", "rate_hi"},
                {}};
  using Conditions = physics::TrialConditions;
  const std::pair<const char*, double Conditions::*> conds[] = {
      {"mu", &Conditions::mu}, {"weight", &Conditions::weight}, {"pos_error_mm", &Conditions::pos_error_mm}};
  for (const auto& [cname, member] : conds) {
    std::vector<double> vals;
    for (const auto* tr : prep.used) vals.push_back(tr->trial.conditions.*member);
    const auto bins = conditionBins(vals);
    for (std::size_t b = 0; b < bins.size(); ++b)
      for (int q = 0; q < 4; ++q) {
        std::vector<std::pair<long, long>> per_shape(static_cast<std::size_t>(prep.shapes()));  // clean, trials
        for (std::size_t i = 0; i < prep.n(); ++i) {
          const double v = prep.used[i]->trial.conditions.*member;
          const bool in = v >= bins[b].first && (v <= bins[b].second) && (b == 0 || v > bins[b - 1].second);
          if (in && quartile[i] == q) {
            auto& [ok, cnt] = per_shape[static_cast<std::size_t>(prep.g.shape_of[i])];
            ++cnt;
            ok += prep.y[i];
          }
        }
        const auto rateOf = [&](const std::vector<int>& shapes) {
          long ok = 0, cnt = 0;
          for (int s : shapes) {
            ok += per_shape[static_cast<std::size_t>(s)].first;
            cnt += per_shape[static_cast<std::size_t>(s)].second;
          }
          return cnt ? static_cast<double>(ok) / static_cast<double>(cnt) : kNaN;
        };
        std::vector<int> all(per_shape.size());
        std::iota(all.begin(), all.end(), 0);
        long ok = 0, cnt = 0;
        int shapes = 0;
        for (const auto& [o, c] : per_shape) {
          ok += o;
          cnt += c;
          shapes += c > 0;
        }
        if (cnt == 0) continue;
        const auto ci = stats::percentileInterval(stats::bootstrapGroups(prep.shapes(), opt.bootstrap, opt.seed, rateOf));
        t.rows.push_back({cname, bins[b].first, bins[b].second, q + 1, shapes, cnt, ok, rateOf(all), ci.lo, ci.hi});
      }
  }
  return t;
}

// The thesis's experimental measures (7.3.1) against each criterion.
ReportTable measuresTable(const Prepared& prep) {
  ReportTable t{"measures", "Measures against criteria",
                "Spearman correlation of each criterion's raw value (not oriented) with each measure of thesis "
                "7.3.1, over all used trials and over the trials that held; trials without the measure are left "
                "out. Slide and force: mean over the three fingers.",
                {"criterion", "measure", "trials", "n_trials", "spearman"},
                {}};
  t.page_rows = 0;
  auto mean3 = [](const std::array<double, 3>& a) { return (a[0] + a[1] + a[2]) / 3.0; };
  const std::vector<std::pair<std::string, std::function<double(const TrialRecord&)>>> measures{
      {"com_displacement_grasp_mm", [](const TrialRecord& t) { return t.result.com_displacement_grasp_mm; }},
      {"com_displacement_transport_mm", [](const TrialRecord& t) { return t.result.com_displacement_transport_mm; }},
      {"rotation_out_of_plane_deg", [](const TrialRecord& t) { return t.result.rotation_out_of_plane_deg; }},
      {"finger_slide_mean_mm", [&](const TrialRecord& t) { return mean3(t.result.finger_slide_mm); }},
      {"contact_force_mean_n", [&](const TrialRecord& t) { return mean3(t.result.contact_force_n); }}};
  for (std::size_t k = 0; k + 1 < prep.criteria_rows; ++k) {  // every criterion row but "learned"
    const Predictor& p = prep.preds[k];
    for (const auto& [mname, measure] : measures)
      for (const bool held_only : {false, true}) {
        std::vector<double> a, b;
        for (std::size_t i = 0; i < prep.n(); ++i) {
          if (held_only && !prep.y[i]) continue;
          const double m = measure(*prep.used[i]);
          if (std::isfinite(m) && std::isfinite(p.value[i])) {
            a.push_back(p.value[i]);
            b.push_back(m);
          }
        }
        t.rows.push_back({p.name, mname, held_only ? "held" : "all", static_cast<long>(a.size()),
                          spearmanCorrelation(a, b)});
      }
  }
  return t;
}

// ROC curves, per-configuration rates, shapes and statuses: for the plots and readers.
ReportTable rocTable(const Prepared& prep) {
  ReportTable t{"roc", "ROC curves", "One point per distinct threshold, best values first.",
                {"predictor", "fpr", "tpr"}, {}};
  t.page_rows = 0;
  for (const char* name : kBaselines) {
    const Predictor& p = prep.predictor(name);
    std::vector<double> s;
    std::vector<int> l;
    for (std::size_t i = 0; i < prep.n(); ++i)
      if (std::isfinite(p.value[i])) {
        s.push_back(p.score(i));
        l.push_back(prep.y[i]);
      }
    for (const auto& pt : stats::rocCurve(s, l)) t.rows.push_back({name, pt.fpr, pt.tpr});
  }
  return t;
}

namespace {

// Each trial's score as its percentile among its shape's trials with a value: pooled over shapes,
// these rank a shape's grips against each other only (the within-shape curves).
std::vector<double> withinShapePercentiles(const Predictor& p, const Grouping& g) {
  std::vector<double> out(p.value.size(), kNaN);
  for (const auto& trials : g.shape_trials) {
    std::vector<int> idx;
    std::vector<double> score;
    for (int i : trials)
      if (std::isfinite(p.value[static_cast<std::size_t>(i)])) {
        idx.push_back(i);
        score.push_back(p.score(static_cast<std::size_t>(i)));
      }
    const auto r = fractionalRanks(score);
    for (std::size_t k = 0; k < idx.size(); ++k)
      out[static_cast<std::size_t>(idx[k])] = r[k] / static_cast<double>(idx.size());
  }
  return out;
}

}  // namespace

// Precision-recall curves of the baselines, pooled and within shapes (percentile scores).
ReportTable prTable(const Prepared& prep) {
  ReportTable t{"pr", "Precision-recall curves",
                "One point per distinct threshold, best values first; 'pooled': the predictor's own values over "
                "every shape; 'within shapes': each trial scored by its predictor's percentile among its shape's "
                "trials. average_precision: the area under that curve (the base rate is the clean share).",
                {"predictor", "curve", "average_precision", "recall", "precision"},
                {}};
  t.page_rows = 0;
  for (const char* name : kBaselines) {
    const Predictor& p = prep.predictor(name);
    const std::vector<double> within = withinShapePercentiles(p, prep.g);
    for (const bool pooled : {true, false}) {
      std::vector<double> s;
      std::vector<int> l;
      for (std::size_t i = 0; i < prep.n(); ++i)
        if (std::isfinite(p.value[i])) {
          s.push_back(pooled ? p.score(i) : within[i]);
          l.push_back(prep.y[i]);
        }
      const double ap = stats::averagePrecision(s, l);
      for (const auto& pt : stats::prCurve(s, l))
        t.rows.push_back({name, pooled ? "pooled" : "within shapes", ap, pt.recall, pt.precision});
    }
  }
  return t;
}

ReportTable configurationsTable(const Prepared& prep) {
  const Grouping& g = prep.g;
  ReportTable t{"configurations", "Configurations",
                "Every tried configuration: its success rate over its used trials and its predictor values "
                "(learned: the leave-one-shape-out probability).",
                {"shape", "config_id", "rank", "two_finger", "n_trials", "n_success", "success_rate", "quality",
                 "grasp_quality", "epsilon", "learned"},
                {}};
  t.page_rows = 0;
  const auto cq = configValues(prep.predictor("quality"), g), cg = configValues(prep.predictor("grasp_quality"), g),
             ce = configValues(prep.predictor("epsilon"), g), cl = configValues(prep.predictor("learned"), g);
  for (std::size_t c = 0; c < g.config_id.size(); ++c) {
    const auto& trials = g.config_trials[c];
    long ok = 0;
    for (int i : trials) ok += prep.y[static_cast<std::size_t>(i)];
    t.rows.push_back({g.shape_names[static_cast<std::size_t>(g.config_shape[c])], g.config_id[c], g.config_rank[c],
                      prep.used[static_cast<std::size_t>(trials[0])]->trial.two_finger ? 1 : 0,
                      static_cast<long>(trials.size()), ok, g.config_rate[c], cq[c], cg[c], ce[c], cl[c]});
  }
  return t;
}

namespace {

// The predictors of the per-shape table and the forest plot.
constexpr std::array<const char*, 4> kShapePredictors{"quality", "grasp_quality", "epsilon", "learned"};

// A shape's within-shape AUC of a predictor with a 95% bootstrap interval over its configurations
// (the trials of one configuration share its predictor value and go together).
stats::Interval shapeAucInterval(const std::vector<double>& config_value, const Predictor& p, const Prepared& prep,
                                 int s, const ReportOptions& opt) {
  struct Config {
    double score;
    long pos, neg;
  };
  std::vector<Config> cs;
  for (int c : prep.g.shape_configs[static_cast<std::size_t>(s)]) {
    const double v = config_value[static_cast<std::size_t>(c)];
    if (!std::isfinite(v)) continue;
    long pos = 0;
    for (int i : prep.g.config_trials[static_cast<std::size_t>(c)]) pos += prep.y[static_cast<std::size_t>(i)];
    cs.push_back({p.higher_better ? v : -v, pos,
                  static_cast<long>(prep.g.config_trials[static_cast<std::size_t>(c)].size()) - pos});
  }
  return stats::percentileInterval(
      stats::bootstrapGroups(static_cast<int>(cs.size()), opt.bootstrap, opt.seed, [&](const std::vector<int>& drawn) {
        stats::PairCount n;
        for (int a : drawn)
          for (int b : drawn) {
            const Config &x = cs[static_cast<std::size_t>(a)], &y = cs[static_cast<std::size_t>(b)];
            const double pairs = static_cast<double>(x.pos) * static_cast<double>(y.neg);
            n.pairs += pairs;
            n.wins += pairs * (x.score > y.score ? 1 : x.score == y.score ? 0.5 : 0);
          }
        return n.auc();
      }));
}

}  // namespace

// Per shape: its trials, clean rate, whether it has both outcomes, and the main predictors'
// within-shape AUC with intervals (the per-shape evidence behind auc_within, and the forest plot).
ReportTable shapesTable(const Prepared& prep, const ReportData& data, const ReportOptions& opt) {
  const Grouping& g = prep.g;
  ReportTable t{"shapes", "Per shape",
                "One row per shape: its tried configurations and used trials (unstable and failed-to-run trials "
                "counted apart), its clean rate, whether its trials have both outcomes (a shape whose trials are "
                "all clean or none clean has no within-shape AUC and adds only to the pooled one), and each main "
                "predictor's AUC over the pairs of its own trials, with a 95% percentile bootstrap interval over "
                "the shape's configurations (" + std::to_string(opt.bootstrap) + " replicates; the trials of one "
                "configuration share its predictor value). Oriented as the criteria table: above 0.5 the "
                "predictor ranks the shape's holding grips first.",
                {"shape", "n_configs", "n_trials", "n_success", "success_rate", "outcomes", "n_unstable", "n_error"},
                {}};
  for (const char* name : kShapePredictors)
    for (const char* suffix : {"", "_lo", "_hi"}) t.columns.push_back(std::string("auc_") + name + suffix);
  std::map<std::string, std::pair<long, long>> left_out;
  for (const auto& tr : data.trials) {
    const std::string status = campaign::storedStatus(tr);
    if (status == "unstable") left_out[tr.trial.key.shape].first += 1;
    else if (status != "success" && status != "failure") left_out[tr.trial.key.shape].second += 1;
  }
  std::vector<WithinShapes> within;
  std::vector<std::vector<double>> config_values;
  for (const char* name : kShapePredictors) {
    config_values.push_back(configValues(prep.predictor(name), g));
    within.push_back(withinShapes(prep.predictor(name), config_values.back(), g, prep.y));
  }
  for (int s = 0; s < prep.shapes(); ++s) {
    long ok = 0;
    for (int i : g.shape_trials[static_cast<std::size_t>(s)]) ok += prep.y[static_cast<std::size_t>(i)];
    const long cnt = static_cast<long>(g.shape_trials[static_cast<std::size_t>(s)].size());
    const auto& lo = left_out[g.shape_names[static_cast<std::size_t>(s)]];
    std::vector<ReportCell> row{g.shape_names[static_cast<std::size_t>(s)],
                                static_cast<int>(g.shape_configs[static_cast<std::size_t>(s)].size()), cnt, ok,
                                static_cast<double>(ok) / static_cast<double>(cnt),
                                ok == 0 ? "none clean" : ok == cnt ? "all clean" : "both", lo.first, lo.second};
    for (std::size_t k = 0; k < kShapePredictors.size(); ++k) {
      const double auc = within[k].pairs[static_cast<std::size_t>(s)].auc();
      const auto ci = std::isfinite(auc) ? shapeAucInterval(config_values[k], prep.predictor(kShapePredictors[k]),
                                                            prep, s, opt)
                                         : stats::Interval{kNaN, kNaN};
      row.insert(row.end(), {auc, ci.lo, ci.hi});
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

// Per shape, its rank-1 tried grip by the sum beside its most successful tried grip (one row
// when they are the same), each with one of its trials to render: the first in key order whose
// label is the configuration's majority (clean when at least half its trials are).
ReportTable galleryTable(const Prepared& prep, std::vector<GalleryGrip>* gallery) {
  const Grouping& g = prep.g;
  ReportTable t{"gallery", "Gallery: the rank-1 grip against the most successful tried grip",
                "Per shape: its best tried configuration by the plain sum (rank 1 of those tried) and its most "
                "successful tried configuration, with their clean rates over their trials. drawing: the 2D grip "
                "figure (gripsim draw --config); snapshot: the end of the listed trial seen from the side, so "
                "that a dropped object shows below the lifted height (gripsim snapshot --camera side). "
                "tools/gallery.py DB DIR renders both into this folder and rewrites the pages with them.",
                {"shape", "pick", "config_id", "rank", "quality", "n_trials", "n_clean", "clean_rate",
                 "condition_index", "repeat_index"},
                {}};
  addConditionColumns(t.columns);
  t.columns.insert(t.columns.end(), {"outcome", "engine", "drawing", "snapshot"});
  t.page_rows = 0;  // the section below shows the pictures
  const auto cq = configValues(prep.predictor("quality"), g);
  for (int s = 0; s < prep.shapes(); ++s) {
    const auto& cs = g.shape_configs[static_cast<std::size_t>(s)];
    const auto better_rank = [&](int a, int b) {
      return g.config_rank[static_cast<std::size_t>(a)] < g.config_rank[static_cast<std::size_t>(b)];
    };
    const int first = *std::min_element(cs.begin(), cs.end(), [&](int a, int b) {
      const double qa = cq[static_cast<std::size_t>(a)], qb = cq[static_cast<std::size_t>(b)];
      return qa != qb ? qa < qb : better_rank(a, b);
    });
    const int best = *std::min_element(cs.begin(), cs.end(), [&](int a, int b) {
      const double ra = g.config_rate[static_cast<std::size_t>(a)], rb = g.config_rate[static_cast<std::size_t>(b)];
      return ra != rb ? ra > rb : better_rank(a, b);
    });
    for (const int c : first == best ? std::vector<int>{first} : std::vector<int>{first, best}) {
      const auto ci = static_cast<std::size_t>(c);
      const double rate = g.config_rate[ci];
      const int want = rate >= 0.5 ? 1 : 0;
      int shown = g.config_trials[ci].front();
      for (int i : g.config_trials[ci])
        if (prep.y[static_cast<std::size_t>(i)] == want) {
          shown = i;
          break;
        }
      const TrialRecord& tr = *prep.used[static_cast<std::size_t>(shown)];
      const auto& k = tr.trial.key;
      const auto& cond = tr.trial.conditions;
      const long n = static_cast<long>(g.config_trials[ci].size());
      const long clean = std::lround(rate * static_cast<double>(n));
      const std::string pick = first == best ? "rank 1 and most successful" : c == first ? "rank 1" : "most successful";
      const std::string stem = "gallery/" + fileStem(k.shape) + "_config" + std::to_string(k.config_id);
      const std::array<std::string, 2> files{stem + "_drawing.png", stem + "_end.png"};
      const std::string outcome = physics::outcomeName(tr.result.outcome);
      std::vector<ReportCell> row = {k.shape, pick, k.config_id, tr.trial.rank, tr.trial.quality, n, clean, rate,
                                     k.condition, k.repeat};
      addConditionCells(row, cond);
      row.insert(row.end(), {outcome, physics::engineName(k.engine), files[0], files[1]});
      t.rows.push_back(std::move(row));
      gallery->push_back({k.shape,
                          k.shape + ", " + pick + ": config " + std::to_string(k.config_id) + " (rank " +
                              std::to_string(tr.trial.rank) + ", quality " + fmt(tr.trial.quality, 2) + "), clean in " +
                              std::to_string(clean) + " of " + std::to_string(n) + " trials; shown: mu " +
                              formatShortest(cond.mu) + ", weight " + formatShortest(cond.weight) + ", " + outcome +
                              (tr.result.failure_reason.empty() ? "" : " (" + tr.result.failure_reason + ")"),
                          files});
    }
  }
  return t;
}

ReportTable statusTable(const Prepared& prep) {
  ReportTable t{"status", "Trial status", "Every stored trial by status; only success and failure are used.",
                {"status", "n_trials", "used"}, {}};
  for (const auto& [status, cnt] : prep.by_status)
    t.rows.push_back({status, cnt, status == "success" || status == "failure" ? "yes" : "no"});
  return t;
}

}  // namespace gripsim::report::detail
