// Configuration identity across re-rankings, and the parameter changes of thesis 5.4
// (Table 5.2).
#include <limits>
#include <map>

#include "gripsim/analysis.hpp"

namespace gripsim {

ConfigKey configKey(const Ranking& r, int config_id) {
  const Configuration& c = r.configs[config_id].config;
  const Grasp& g = r.grasps[c.grasp_id].grasp;
  return {c.two_finger, g.regions[0], g.regions[1], g.regions[2], c.regions[kThumb]};
}

std::vector<ParameterVariant> thesisParameterVariants(const SelectionParams& base) {
  std::vector<ParameterVariant> v(5, ParameterVariant{"", base});
  v[0].label = "original";
  v[1].label = "mu = 0.3";
  v[1].params.criteria.mu = 0.3;
  v[2].label = "pos. err. = 3.0";
  v[2].params.criteria.pos_error_mm = 3.0;
  v[3].label = "object weight = 0.5";
  v[3].params.criteria.weight = 0.5;
  v[4].label = "object weight = 2.0";
  v[4].params.criteria.weight = 2.0;
  return v;
}

ParameterChangeTable parameterChanges(const Ranking& original,
                                      const std::vector<ParameterVariant>& variants, int top) {
  ParameterChangeTable t;
  const int rows = std::min<int>(top, int(original.config_order.size()));
  t.config_ids.assign(original.config_order.begin(), original.config_order.begin() + rows);
  std::vector<Grasp> grasps;
  grasps.reserve(original.grasps.size());
  for (const auto& g : original.grasps) grasps.push_back(g.grasp);

  for (const auto& variant : variants) {
    t.labels.push_back(variant.label);
    const Ranking re = rankGrasps(original.contour, original.regions, grasps, variant.params);
    // Best rank first, so that a duplicated key keeps its better configuration.
    std::map<ConfigKey, int> by_key;
    for (int id : re.config_order) by_key.emplace(configKey(re, id), id);
    std::vector<int> ranks;
    std::vector<double> qualities;
    for (int id : t.config_ids) {
      const auto it = by_key.find(configKey(original, id));
      ranks.push_back(it == by_key.end() ? 0 : re.configs[it->second].rank);
      qualities.push_back(it == by_key.end() ? std::numeric_limits<double>::quiet_NaN()
                                             : re.configs[it->second].quality);
    }
    t.rank.push_back(std::move(ranks));
    t.quality.push_back(std::move(qualities));
  }
  return t;
}

}  // namespace gripsim
