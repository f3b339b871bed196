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

// Maps a ranking computed on the canonical outline back to the input's frame: points and
// directions through the inverse motion; a mirror image reverses the region order (a before b
// counter-clockwise), re-sorts each three-finger grasp's contacts by region index and swaps
// F1 and F2 (F1 stays on the palm's -x side).
void mapToInput(Ranking* r, const Contour& input, const CanonicalFrame& f) {
  const auto point = [&](const Vec2& p) { return f.fromCanonical(p); };
  const auto dir = [&](const Vec2& d) { return f.dirFromCanonical(d); };
  const int nr = static_cast<int>(r->regions.size());
  const auto index = [&](int k) { return f.mirror ? nr - 1 - k : k; };
  std::vector<Region> regions(r->regions.size());
  for (const Region& g : r->regions) {
    Region& out = regions[index(g.index)];
    out = g;
    out.index = index(g.index);
    out.a_mm = point(f.mirror ? g.b_mm : g.a_mm);
    out.b_mm = point(f.mirror ? g.a_mm : g.b_mm);
    out.inward_normal = dir(g.inward_normal);
  }
  r->regions = std::move(regions);
  r->contour = input;

  // position[grasp][k]: where the grasp's canonical contact k went.
  std::vector<std::array<int, 3>> position(r->grasps.size(), {0, 1, 2});
  for (RankedGrasp& rg : r->grasps) {
    Grasp& g = rg.grasp;
    std::array<int, 3> order = {0, 1, 2};
    if (!g.two_finger && f.mirror)
      std::sort(order.begin(), order.end(), [&](int a, int b) { return index(g.regions[a]) < index(g.regions[b]); });
    const Grasp c = g;
    for (int k = 0; k < 3; ++k) {
      g.regions[k] = index(c.regions[order[k]]);
      g.contacts_mm[k] = point(c.contacts_mm[order[k]]);
      g.normals[k] = dir(c.normals[order[k]]);
      position[static_cast<size_t>(g.id)][order[k]] = k;
    }
    g.focus_mm = point(c.focus_mm);
  }
  for (RankedConfiguration& rc : r->configs) {
    Configuration& c = rc.config;
    if (!c.two_finger) c.thumb = position[static_cast<size_t>(c.grasp_id)][c.thumb];
    for (int k = 0; k < 3; ++k) {
      c.regions[k] = index(c.regions[k]);
      c.contacts_mm[k] = point(c.contacts_mm[k]);
      c.normals[k] = dir(c.normals[k]);
      c.forces[k] = dir(c.forces[k]);
    }
    if (f.mirror) {
      std::swap(c.regions[kF1], c.regions[kF2]);
      std::swap(c.contacts_mm[kF1], c.contacts_mm[kF2]);
      std::swap(c.normals[kF1], c.normals[kF2]);
      std::swap(c.forces[kF1], c.forces[kF2]);
      std::swap(c.extension_mm[kF1], c.extension_mm[kF2]);
      std::swap(c.deviation_rad[kF1], c.deviation_rad[kF2]);
    }
    // The palm's +y (towards the thumb) maps as a direction; +x completes a right-handed frame.
    const Vec2 y = dir(unitFromAngle(c.palm.yaw_rad + kPi / 2));
    c.palm.centre_mm = point(c.palm.centre_mm);
    c.palm.yaw_rad = std::atan2(-y.x(), y.y());
    c.real_focus_mm = point(c.real_focus_mm);
  }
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
  // Pose invariance (docs/design.md §Pose invariance): the selection runs in the outline's
  // canonical frame, so that its pose and vertex order change nothing but the frame the results
  // are reported in.
  const CanonicalFrame frame = canonicalFrame(contour);
  const Contour canonical = canonicalContour(contour, frame);
  std::vector<Region> regions = extractRegions(canonical, params.regions);
  GraspCounts counts;
  std::vector<Grasp> grasps = generateGrasps(canonical, regions, params.grasps, &counts);
  Ranking r = rankGrasps(canonical, regions, std::move(grasps), params);
  r.grasp_counts = counts;
  mapToInput(&r, contour, frame);
  return r;
}

}  // namespace gripsim
