// The report's verdict: plain sentences computed from its tables, the page's top.
#include "report_internal.hpp"

#include <cctype>
#include <cmath>

namespace gripsim::report::detail {

namespace {

// Three decimals with the sign of a difference; one that rounds to zero gets none.
std::string signedFmt(double x) {
  if (std::isfinite(x) && std::abs(x) < 5e-4) return fmt(0.0);
  return std::isfinite(x) && x > 0 ? "+" + fmt(x) : fmt(x);
}

std::string withInterval(double v, double lo, double hi, bool sign = false) {
  return (sign ? signedFmt(v) : fmt(v)) + " [" + (sign ? signedFmt(lo) : fmt(lo)) + ", " +
         (sign ? signedFmt(hi) : fmt(hi)) + "]";
}

// A predictor's name in a sentence.
std::string spoken(const std::string& name) {
  if (name == "quality") return "the merged quality (sum of ten criteria)";
  if (name == "grasp_quality") return "the grasp quality (sum of the six grasp criteria)";
  if (name == "epsilon") return "the Ferrari-Canny epsilon";
  if (name == "learned") return "the learned weights";
  if (name == "c1_c3") return "C1 + C3 (the system before the thesis)";
  std::string code = name;
  for (char& c : code) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return code + " alone";
}

// The paired bootstrap interval of a's within-shape AUC minus b's (the same shapes drawn).
stats::Interval withinDifference(const PredictorStats& a, const PredictorStats& b) {
  std::vector<double> d;
  for (std::size_t r = 0; r < a.within_replicates.size() && r < b.within_replicates.size(); ++r)
    d.push_back(a.within_replicates[r] - b.within_replicates[r]);
  return stats::percentileInterval(d);
}

// "ahead of" / "behind" / "not distinguishable from", by the interval of a difference.
std::string judged(const stats::Interval& ci, const char* ahead, const char* behind) {
  return ci.lo > kRoundingTie ? ahead : ci.hi < -kRoundingTie ? behind : "not distinguishable from";
}

}  // namespace

std::vector<std::string> verdictSentences(const Report& rep, const SelectionTest& test, const Selection& by_sum) {
  std::vector<std::string> v;
  const PredictorStats& q = *rep.predictor("quality");
  if (!std::isfinite(q.auc_within)) {
    v.push_back("No within-shape verdict: " + (q.why_undefined.empty() ? "no pair of trials" : q.why_undefined) + ".");
  } else {
    v.push_back("Within shapes (" + std::to_string(q.n_shapes_both) + " of " + std::to_string(rep.shapes) +
                " shapes have both clean and not-clean trials), " + spoken("quality") + " ranks a shape's holding "
                "grip above its failing one with AUC " + withInterval(q.auc_within, q.auc_within_lo, q.auc_within_hi) +
                " (0.5: chance) and Spearman " +
                withInterval(q.spearman_within, q.spearman_within_lo, q.spearman_within_hi) +
                " with the configurations' clean rates; pooled over shapes, which mixes how hard a shape is with "
                "how its grips rank, its AUC is " + withInterval(q.auc, q.auc_lo, q.auc_hi) + ".");
    const PredictorStats* best = &q;
    for (const auto& p : rep.predictors)
      if (std::isfinite(p.auc_within) && p.auc_within > best->auc_within) best = &p;
    if (best == &q) {
      const PredictorStats* second = nullptr;
      for (const auto& p : rep.predictors)
        if (&p != &q && std::isfinite(p.auc_within) && (!second || p.auc_within > second->auc_within)) second = &p;
      if (second) {
        const auto ci = withinDifference(q, *second);
        v.push_back("It is the best predictor within shapes, " +
                    withInterval(q.auc_within - second->auc_within, ci.lo, ci.hi, true) + " ahead of the next, " +
                    spoken(second->name) + " (" + fmt(second->auc_within) + "; paired bootstrap over shapes): " +
                    (ci.lo > kRoundingTie ? "clearly ahead." : "not distinguishable from it."));
      }
    } else {
      const auto ci = withinDifference(*best, q);
      v.push_back("The best predictor within shapes is " + spoken(best->name) + ", AUC " +
                  withInterval(best->auc_within, best->auc_within_lo, best->auc_within_hi) + ", " +
                  withInterval(best->auc_within - q.auc_within, ci.lo, ci.hi, true) +
                  " against the merged quality (paired bootstrap over shapes): " +
                  judged(ci, "ahead of", "behind") + " it.");
    }
    for (const char* other : {"grasp_quality", "epsilon"}) {
      const PredictorStats& o = *rep.predictor(other);
      if (!std::isfinite(o.auc_within)) continue;
      const auto ci = withinDifference(q, o);
      const bool grasp = std::string(other) == "grasp_quality";
      v.push_back(std::string(grasp ? "The ten-criteria sum against the six grasp criteria alone: "
                                    : "The ten-criteria sum against the Ferrari-Canny epsilon: ") +
                  "within-shape AUC " + fmt(q.auc_within) + " against " + fmt(o.auc_within) + ", difference " +
                  withInterval(q.auc_within - o.auc_within, ci.lo, ci.hi, true) + ": the sum is " +
                  judged(ci, "better than", "worse than") + (grasp ? " the grasp criteria" : " epsilon") +
                  (grasp && ci.hi < 0 ? " (adding the six configuration criteria makes the prediction worse)" : "") +
                  ".");
    }
  }
  if (!by_sum.shapes.empty())
    v.push_back("Choosing each shape's rank-1 tried grip by the sum is clean in " +
                fmt(by_sum.meanOverShapes(&ShapeSelection::top1_rate)) + " of trials (mean over " +
                std::to_string(by_sum.shapes.size()) + " shapes), against " +
                fmt(by_sum.meanOverShapes(&ShapeSelection::random_rate)) + " for a random tried grip and " +
                fmt(by_sum.meanOverShapes(&ShapeSelection::oracle_top1)) +
                " for the most successful tried grip (the ceiling; intervals in the selection table).");
  if (!rep.learned_fitted) {
    v.push_back("No learned weights: " + rep.learned_note + ".");
  } else if (test.n_shapes > 0) {
    v.push_back("Learned weights against the sum on held-out shapes (leave-one-shape-out selection over " +
                std::to_string(test.n_shapes) + " shapes): top-1 clean rate " + fmt(test.learned[0]) + " against " +
                fmt(test.sum[0]) + ", difference " + withInterval(test.delta[0], test.lo[0], test.hi[0], true) +
                "; top-" + std::to_string(test.k) + " " + fmt(test.learned[1]) + " against " + fmt(test.sum[1]) +
                ", " + withInterval(test.delta[1], test.lo[1], test.hi[1], true) + ". " +
                (test.recommend() ? "Both intervals lie above zero: the learned weights (weights.json) are recommended "
                                    "over the plain sum."
                                  : "Not both intervals lie above zero: the learned weights are NOT recommended over "
                                    "the plain sum (weights.json is written, for trying them)."));
  }
  for (const EngineComparison& c : rep.engine_pairs)
    v.push_back("The two engines, " + c.engines[0] + " and " + c.engines[1] + ", give different clean labels to " +
                fmt(100 * (1 - c.clean_agreement), 1) + " % of the " + std::to_string(c.pairs) + " paired trials (kappa " +
                withInterval(c.clean_kappa, c.clean_kappa_lo, c.clean_kappa_hi) +
                "); the merged quality's within-shape AUC is " + fmt(c.quality_within[0]) + " under " +
                c.engines[0] + " and " + fmt(c.quality_within[1]) + " under " + c.engines[1] + " (difference " +
                withInterval(c.within_delta, c.within_delta_lo, c.within_delta_hi, true) + "; every headline "
                "figure under each engine is in the engines_headline" + c.tables + " table). Every other figure here is " +
                rep.engine + "'s.");
  if (rep.engine_pairs.empty())
    v.push_back("One engine, " + rep.engine + ", ran every trial of this store: no second engine to compare with.");
  if (!rep.intervals_meaningful)
    v.push_back("With " + std::to_string(rep.shapes) + (rep.shapes == 1 ? " shape" : " shapes") + " (fewer than " +
                std::to_string(kMinBootstrapShapes) +
                ") the bootstrap intervals over shapes are not meaningful: read the figures as a description of "
                "these shapes, not as estimates.");
  return v;
}

}  // namespace gripsim::report::detail
