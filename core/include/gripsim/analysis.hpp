// The analyses of thesis chapters 4.4 and 5 on one ranking: criteria correlation (4.4.1),
// grasp rank versus configuration rank (5.2, Table 5.1 top), parameter changes (5.4, Table
// 5.2), stability under focus displacement (5.5, Tables 5.3-5.5) and region-space
// clustering (5.6, Table 5.1 bottom). Pure computation; the command line formats the tables.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include "gripsim/ranking.hpp"

namespace gripsim {

// ---- Correlation (4.4.1) ----------------------------------------------------------------

// Pearson's coefficient; NaN when either series is constant or the lengths differ or are < 2.
double pearsonCorrelation(const std::vector<double>& x, const std::vector<double>& y);
// Ranks 1..n, ties given their average rank (the convention Spearman's coefficient needs).
std::vector<double> fractionalRanks(const std::vector<double>& x);
// Spearman's coefficient: Pearson on fractional ranks.
double spearmanCorrelation(const std::vector<double>& x, const std::vector<double>& y);

// The twelve criteria and the overall configuration quality ("Cf", last row and column) over
// all configurations of a ranking: 13 x 13 symmetric matrices, in the order c1 ... g2, Cf.
struct CorrelationTable {
  std::vector<std::string> names;   // "c1" ... "g2", "Cf"
  Eigen::MatrixXd pearson;          // on values
  Eigen::MatrixXd spearman;         // on ranks
  int samples = 0;                  // configurations used
};
CorrelationTable criteriaCorrelation(const Ranking& r);

// ---- Grasp rank versus configuration rank (5.2) -----------------------------------------

// Only grasps with at least one configuration take part, as in the thesis (a grasp without
// configurations is never executed and has no configuration rank to compare with).
struct GraspConfigSummary {
  int grasps = 0;                     // grasps with at least one configuration
  int grasps_without_configs = 0;     // generated grasps that produced none
  int configs = 0;
  double configs_per_grasp = 0;       // configs / grasps
  double rank_vs_best_config = 0;     // Pearson: grasp rank vs rank of its best configuration
  double rank_vs_average_config = 0;  // Pearson: grasp rank vs mean rank of its configurations
  double rank_vs_config_count = 0;    // Pearson: grasp rank vs number of its configurations
};
GraspConfigSummary graspConfigSummary(const Ranking& r);

// ---- Matching configurations across rankings -------------------------------------------

// A configuration's identity across re-rankings (parameter changes, displaced foci): its
// grasp's regions (increasing; two-finger {r, r, thumb region}), the thumb's region and
// whether it is a two-finger grip. Configuration and grasp ids are not stable, this is.
using ConfigKey = std::tuple<bool, int, int, int, int>;
ConfigKey configKey(const Ranking& r, int config_id);

// ---- Parameter changes (5.4) -----------------------------------------------------------

struct ParameterVariant {
  std::string label;        // "original", "mu = 0.3", ...
  SelectionParams params;
};
// The columns of Table 5.2: original, friction 0.3, positioning error 3 mm, weight 0.5, 2.
std::vector<ParameterVariant> thesisParameterVariants(const SelectionParams& base);

struct ParameterChangeTable {
  std::vector<std::string> labels;           // one per variant, the first the original
  std::vector<int> config_ids;               // the original's top configurations, best first
  // [variant][row]: the configuration's rank (0 when it no longer exists) and quality (NaN).
  std::vector<std::vector<int>> rank;
  std::vector<std::vector<double>> quality;
};
// Re-ranks the original's grasps under each variant's criteria parameters (grasps do not
// depend on the criteria parameters; configurations may, through mu).
ParameterChangeTable parameterChanges(const Ranking& original,
                                      const std::vector<ParameterVariant>& variants, int top = 10);

// ---- Stability (5.5) -------------------------------------------------------------------

struct StabilityParams {
  int trials = 20;                  // thesis 5.5.1
  std::uint64_t seed = 1;           // std::mt19937_64 seed
  double max_displacement_mm = -1;  // focus displacement radius; < 0: half the positioning error
  std::string validate() const;
};

// One row of Tables 5.3-5.5 per original configuration, in original rank order. Changes are
// original minus new quality (negative = worse, as in the thesis); percentages of the
// original quality. Statistics are over the trials in which the configuration exists.
struct StabilityRow {
  int config_id = 0;
  int original_rank = 0;
  double original_quality = 0;
  int average_rank = 0;             // rank of the mean quality among the original configurations
  double average_quality = 0;       // mean over the trials it exists in (NaN if none)
  double worst_change = 0;          // most negative original - new
  double worst_percent_change = 0;  // of the original quality
  int worst_rank = 0;               // largest rank over the trials
  double average_abs_percent_change = 0;  // mean of |new - original| / original * 100
  int trials_present = 0;           // trials in which the configuration still exists
};

struct StabilityResult {
  std::vector<StabilityRow> rows;   // every original configuration, original rank order
  int trials = 0;
  double max_displacement_mm = 0;
  int disappeared = 0;              // original configurations missing from at least one trial
  int appeared = 0;                 // distinct new configurations seen in at least one trial
  std::vector<int> configs_per_trial;
};
// Each trial displaces every grasp's focus independently, uniformly in the disk of the
// displacement radius, regenerates contacts (displaceGrasp) and configurations (rankGrasps).
StabilityResult stabilityAnalysis(const Ranking& original, const StabilityParams& p);

// ---- Clustering (5.6) ------------------------------------------------------------------

// Neighbours: the region-index difference has norm <= sqrt(2), each component taken around
// the closed contour (d -> min(|d|, n - |d|)). With permute, the smallest norm over the
// orderings of b counts (for grasps, whose triplets are sorted and so carry no finger roles).
bool regionNeighbours(const std::array<int, 3>& a, const std::array<int, 3>& b, int num_regions,
                      bool permute = false);

struct ClusterResult {
  std::vector<int> ids;             // grasp or configuration id of each item (clusterGrasps/-Configurations)
  std::vector<int> cluster;         // chain-cluster index of each item, 0-based
  int num_clusters = 0;             // connected components of the neighbour graph
  std::vector<bool> local_minimum;  // no neighbour has a better (quality, rank)
  int num_minima = 0;               // the thesis's "number of clusters" in Table 5.1
  double minima_percent = 0;        // num_minima / items * 100
};
// quality: lower is better; ties broken by the item order (earlier wins).
ClusterResult clusterTriplets(const std::vector<std::array<int, 3>>& triplets,
                              const std::vector<double>& quality, int num_regions, bool permute);

// Grasps: sorted region triplets, any order matches; only grasps with at least one
// configuration take part (as in Table 5.1, whose percentages are of those grasps).
// Configurations: the by-finger triplet (F1, F2, thumb), no permutation: the thumb's region
// is part of a configuration's place. Items are in rank order.
ClusterResult clusterGrasps(const Ranking& r);
ClusterResult clusterConfigurations(const Ranking& r);

}  // namespace gripsim
