// Stability of the configuration rank under random force-focus displacement (thesis 5.5,
// Tables 5.3-5.5).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include "gripsim/analysis.hpp"
#include "gripsim/units.hpp"

namespace gripsim {

std::string StabilityParams::validate() const {
  std::ostringstream s;
  if (trials < 1 || trials > 100000) s << "stability trials must be in [1, 100000], not " << trials;
  else if (!std::isfinite(max_displacement_mm)) s << "stability displacement must be finite";
  return s.str();
}

namespace {

// Uniform in [0, 1) from the top 53 bits: the same on every standard library, unlike
// std::uniform_real_distribution.
double unit(std::mt19937_64& rng) { return double(rng() >> 11) * 0x1.0p-53; }

}  // namespace

StabilityResult stabilityAnalysis(const Ranking& original, const StabilityParams& p) {
  StabilityResult out;
  out.trials = p.trials;
  out.max_displacement_mm =
      p.max_displacement_mm < 0 ? original.params.criteria.pos_error_mm / 2 : p.max_displacement_mm;

  const int n = int(original.config_order.size());
  std::map<ConfigKey, int> row_of;  // original key -> row (original rank order)
  out.rows.resize(n);
  for (int i = 0; i < n; ++i) {
    const int id = original.config_order[i];
    StabilityRow& row = out.rows[i];
    row.config_id = id;
    row.original_rank = original.configs[id].rank;
    row.original_quality = original.configs[id].quality;
    row.worst_change = std::numeric_limits<double>::infinity();
    row.worst_percent_change = std::numeric_limits<double>::infinity();
    row_of.emplace(configKey(original, id), i);
  }
  std::vector<double> quality_sum(n, 0.0), abs_percent_sum(n, 0.0);
  std::vector<bool> missing(n, false);
  std::set<ConfigKey> appeared;

  std::mt19937_64 rng(p.seed);
  for (int trial = 0; trial < p.trials; ++trial) {
    std::vector<Grasp> displaced;
    displaced.reserve(original.grasps.size());
    for (const auto& rg : original.grasps) {
      // Uniform in the disk: radius from the square root of a uniform draw. Both draws are
      // made for every grasp so that a grasp's displacement does not depend on the others.
      const double radius = out.max_displacement_mm * std::sqrt(unit(rng));
      const double angle = 2.0 * kPi * unit(rng);
      auto g = displaceGrasp(rg.grasp, original.regions, radius * unitFromAngle(angle),
                             original.params.grasps);
      if (!g) continue;
      g->id = int(displaced.size());
      displaced.push_back(*g);
    }
    const Ranking t = rankGrasps(original.contour, original.regions, std::move(displaced),
                                 original.params);
    out.configs_per_trial.push_back(int(t.config_order.size()));

    std::vector<bool> seen(n, false);
    for (int id : t.config_order) {  // best first: a duplicated key keeps its better rank
      const ConfigKey key = configKey(t, id);
      const auto it = row_of.find(key);
      if (it == row_of.end()) {
        appeared.insert(key);
        continue;
      }
      const int i = it->second;
      if (seen[i]) continue;
      seen[i] = true;
      StabilityRow& row = out.rows[i];
      const double q = t.configs[id].quality;
      const double change = row.original_quality - q;
      const double percent = row.original_quality != 0 ? 100.0 * change / row.original_quality : kNaN;
      ++row.trials_present;
      quality_sum[i] += q;
      abs_percent_sum[i] += std::abs(percent);
      row.worst_change = std::min(row.worst_change, change);
      row.worst_percent_change = std::min(row.worst_percent_change, percent);
      row.worst_rank = std::max(row.worst_rank, t.configs[id].rank);
    }
    for (int i = 0; i < n; ++i)
      if (!seen[i]) missing[i] = true;
  }

  for (int i = 0; i < n; ++i) {
    StabilityRow& row = out.rows[i];
    if (row.trials_present == 0) {
      row.average_quality = row.worst_change = row.worst_percent_change = kNaN;
      row.average_abs_percent_change = kNaN;
    } else {
      row.average_quality = quality_sum[i] / row.trials_present;
      row.average_abs_percent_change = abs_percent_sum[i] / row.trials_present;
    }
  }
  // The thesis's new rank: by mean quality; configurations that never survived go last.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double qa = out.rows[a].average_quality, qb = out.rows[b].average_quality;
    if (std::isnan(qa) || std::isnan(qb)) return !std::isnan(qa) && std::isnan(qb);
    return qa < qb;
  });
  for (int k = 0; k < n; ++k) out.rows[order[k]].average_rank = k + 1;

  out.disappeared = int(std::count(missing.begin(), missing.end(), true));
  out.appeared = int(appeared.size());
  return out;
}

}  // namespace gripsim
