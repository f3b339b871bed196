// The selection pipeline and both ranks (thesis 4.3, 5.2).
#include "gripsim/ranking.hpp"

#include <algorithm>
#include <numeric>

#include "gripsim/error.hpp"

namespace gripsim {

ParamProblem SelectionParams::validate() const {
  for (const ParamProblem& e : {criteria.validate(), grasps.validate(), regions.validate(), configurations.validate()})
    if (!e.empty()) return e;
  return {};
}

namespace {

// Indices sorted by key, ties by index: a deterministic order whatever the values.
template <typename Key>
std::vector<int> orderBy(size_t n, Key key) {
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) { return key(a) < key(b); });
  return idx;
}

}  // namespace

Ranking rankGrasps(const Contour& contour, const std::vector<Region>& regions,
                   std::vector<Grasp> grasps, const SelectionParams& params) {
  if (const ParamProblem p = params.validate(); !p.empty()) throw InputError("parameters", p.text());
  Ranking r;
  r.contour = contour;
  r.params = params;
  r.regions = regions;
  const ObjectFeatures obj = objectFeatures(contour);

  r.grasps.resize(grasps.size());
  for (size_t i = 0; i < grasps.size(); ++i) {
    grasps[i].id = static_cast<int>(i);
    RankedGrasp& g = r.grasps[i];
    g.grasp = grasps[i];
    g.criteria = graspCriteria(g.grasp, regions, obj, params.criteria);
    g.quality = graspQuality(g.criteria);
  }

  std::vector<Configuration> configs =
      generateConfigurations(grasps, params.configurations, params.criteria.mu, &r.config_counts);
  std::vector<CriteriaValues> values(configs.size());
  for (size_t i = 0; i < configs.size(); ++i)
    values[i] = configurationCriteria(configs[i], grasps[configs[i].grasp_id], regions, obj, params.criteria);
  // Thesis 4.2.6: configurations are named by their rank in the force line criterion C1.
  const std::vector<int> by_c1 = orderBy(configs.size(), [&](int i) { return values[i][C1]; });
  r.configs.resize(configs.size());
  for (size_t id = 0; id < by_c1.size(); ++id) {
    RankedConfiguration& c = r.configs[id];
    c.config = configs[by_c1[id]];
    c.config.id = static_cast<int>(id);
    c.criteria = values[by_c1[id]];
    c.quality = configurationQuality(c.criteria);
  }

  r.config_order = orderBy(r.configs.size(), [&](int i) { return r.configs[i].quality; });
  for (size_t k = 0; k < r.config_order.size(); ++k) r.configs[r.config_order[k]].rank = static_cast<int>(k) + 1;
  r.grasp_order = orderBy(r.grasps.size(), [&](int i) { return r.grasps[i].quality; });
  for (size_t k = 0; k < r.grasp_order.size(); ++k) r.grasps[r.grasp_order[k]].rank = static_cast<int>(k) + 1;
  for (int id : r.config_order) r.grasps[r.configs[id].config.grasp_id].config_ids.push_back(id);
  return r;
}

Ranking rankContour(const Contour& contour, const SelectionParams& params) {
  if (const ParamProblem p = params.validate(); !p.empty()) throw InputError("parameters", p.text());
  std::vector<Region> regions = extractRegions(contour, params.regions);
  GraspCounts counts;
  std::vector<Grasp> grasps = generateGrasps(contour, regions, params.grasps, &counts);
  Ranking r = rankGrasps(contour, regions, std::move(grasps), params);
  r.grasp_counts = counts;
  return r;
}

}  // namespace gripsim
