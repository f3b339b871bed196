#include "gripsim/ranking_tables.hpp"

#include <cmath>

namespace gripsim {
namespace {

constexpr double kDeg = 180.0 / kPi;
const char* kFingers[3] = {"f1", "f2", "thumb"};

using Cfg = const RankedConfiguration&;
using Grp = const RankedGrasp&;

RankingColumn configInteger(std::string name, std::function<long long(const Ranking&, Cfg)> f) {
  return {std::move(name), ColumnType::Integer,
          [f](const Ranking& r, int id) { return CellValue(f(r, r.configs[id])); }};
}
RankingColumn configReal(std::string name, std::function<double(const Ranking&, Cfg)> f) {
  return {std::move(name), ColumnType::Real, [f](const Ranking& r, int id) { return CellValue(f(r, r.configs[id])); }};
}
RankingColumn graspInteger(std::string name, std::function<long long(Grp)> f) {
  return {std::move(name), ColumnType::Integer, [f](const Ranking& r, int id) { return CellValue(f(r.grasps[id])); }};
}
RankingColumn graspReal(std::string name, std::function<double(Grp)> f) {
  return {std::move(name), ColumnType::Real, [f](const Ranking& r, int id) { return CellValue(f(r.grasps[id])); }};
}

}  // namespace

const std::vector<RankingColumn>& configurationColumns() {
  static const std::vector<RankingColumn> cols = [] {
    std::vector<RankingColumn> c;
    c.push_back(configInteger("config_id", [](const Ranking&, Cfg rc) { return rc.config.id; }));
    c.push_back(configInteger("rank", [](const Ranking&, Cfg rc) { return rc.rank; }));
    c.push_back(configInteger("grasp_id", [](const Ranking&, Cfg rc) { return rc.config.grasp_id; }));
    c.push_back(configInteger("two_finger", [](const Ranking&, Cfg rc) { return rc.config.two_finger ? 1 : 0; }));
    c.push_back(configInteger("thumb", [](const Ranking&, Cfg rc) { return rc.config.thumb; }));
    c.push_back(configReal("quality", [](const Ranking&, Cfg rc) { return rc.quality; }));
    for (int k = 0; k < kNumCriteria; ++k)
      c.push_back(configReal(criterionName(k), [k](const Ranking&, Cfg rc) { return rc.criteria[k]; }));
    c.push_back(configInteger("grasp_rank", [](const Ranking& r, Cfg rc) { return r.grasps[rc.config.grasp_id].rank; }));
    c.push_back(configReal("grasp_quality", [](const Ranking& r, Cfg rc) { return r.grasps[rc.config.grasp_id].quality; }));
    for (int f = 0; f < 3; ++f)
      c.push_back(configInteger(std::string("region_") + kFingers[f],
                                [f](const Ranking&, Cfg rc) { return rc.config.regions[f]; }));
    for (int f = 0; f < 3; ++f) {
      c.push_back(configReal(std::string("contact_") + kFingers[f] + "_x_mm",
                             [f](const Ranking&, Cfg rc) { return rc.config.contacts_mm[f].x(); }));
      c.push_back(configReal(std::string("contact_") + kFingers[f] + "_y_mm",
                             [f](const Ranking&, Cfg rc) { return rc.config.contacts_mm[f].y(); }));
    }
    for (int f = 0; f < 3; ++f)
      c.push_back(configReal(std::string("force_") + kFingers[f] + "_deg", [f](const Ranking&, Cfg rc) {
        return std::atan2(rc.config.forces[f].y(), rc.config.forces[f].x()) * kDeg;
      }));
    for (int f = 0; f < 3; ++f)
      c.push_back(configReal(std::string("deviation_") + kFingers[f] + "_deg",
                             [f](const Ranking&, Cfg rc) { return rc.config.deviation_rad[f] * kDeg; }));
    for (int f = 0; f < 3; ++f)
      c.push_back(configReal(std::string("extension_") + kFingers[f] + "_mm",
                             [f](const Ranking&, Cfg rc) { return rc.config.extension_mm[f]; }));
    c.push_back(configReal("spread_deg", [](const Ranking&, Cfg rc) { return rc.config.spread_rad * kDeg; }));
    c.push_back(configReal("palm_x_mm", [](const Ranking&, Cfg rc) { return rc.config.palm.centre_mm.x(); }));
    c.push_back(configReal("palm_y_mm", [](const Ranking&, Cfg rc) { return rc.config.palm.centre_mm.y(); }));
    c.push_back(configReal("palm_yaw_deg", [](const Ranking&, Cfg rc) { return rc.config.palm.yaw_rad * kDeg; }));
    c.push_back(configReal("focus_x_mm",
                           [](const Ranking& r, Cfg rc) { return r.grasps[rc.config.grasp_id].grasp.focus_mm.x(); }));
    c.push_back(configReal("focus_y_mm",
                           [](const Ranking& r, Cfg rc) { return r.grasps[rc.config.grasp_id].grasp.focus_mm.y(); }));
    c.push_back(configReal("real_focus_x_mm", [](const Ranking&, Cfg rc) { return rc.config.real_focus_mm.x(); }));
    c.push_back(configReal("real_focus_y_mm", [](const Ranking&, Cfg rc) { return rc.config.real_focus_mm.y(); }));
    // Enough of each finger's region to recompute S3, S4 and G1 from the file alone: the
    // region's end points (a before b counter-clockwise), its curvature rho (concave > 0) and
    // the world angle of its inward normal (the ideal force N_i).
    for (int f = 0; f < 3; ++f) {
      const std::string fin = kFingers[f];
      const auto end = [f](bool b, bool y) {
        return [f, b, y](const Ranking& r, Cfg rc) {
          const Region& g = r.regions[rc.config.regions[f]];
          const Vec2& p = b ? g.b_mm : g.a_mm;
          return y ? p.y() : p.x();
        };
      };
      c.push_back(configReal("region_" + fin + "_a_x_mm", end(false, false)));
      c.push_back(configReal("region_" + fin + "_a_y_mm", end(false, true)));
      c.push_back(configReal("region_" + fin + "_b_x_mm", end(true, false)));
      c.push_back(configReal("region_" + fin + "_b_y_mm", end(true, true)));
    }
    for (int f = 0; f < 3; ++f)
      c.push_back(configReal(std::string("curvature_") + kFingers[f],
                             [f](const Ranking& r, Cfg rc) { return r.regions[rc.config.regions[f]].curvature; }));
    for (int f = 0; f < 3; ++f)
      c.push_back(configReal(std::string("normal_") + kFingers[f] + "_deg", [f](const Ranking&, Cfg rc) {
        return std::atan2(rc.config.normals[f].y(), rc.config.normals[f].x()) * kDeg;
      }));
    return c;
  }();
  return cols;
}

const std::vector<RankingColumn>& graspColumns() {
  static const std::vector<RankingColumn> cols = [] {
    std::vector<RankingColumn> c;
    c.push_back(graspInteger("grasp_id", [](Grp g) { return g.grasp.id; }));
    c.push_back(graspInteger("rank", [](Grp g) { return g.rank; }));
    c.push_back(graspInteger("two_finger", [](Grp g) { return g.grasp.two_finger ? 1 : 0; }));
    c.push_back(graspReal("quality", [](Grp g) { return g.quality; }));
    for (int k : {S1, S2, S3, S4, G1, G2})
      c.push_back(graspReal(criterionName(k), [k](Grp g) { return g.criteria[k]; }));
    for (int i = 0; i < 3; ++i)
      c.push_back(graspInteger("region_" + std::to_string(i + 1), [i](Grp g) { return g.grasp.regions[i]; }));
    for (int i = 0; i < 3; ++i) {
      c.push_back(graspReal("contact_" + std::to_string(i + 1) + "_x_mm", [i](Grp g) { return g.grasp.contacts_mm[i].x(); }));
      c.push_back(graspReal("contact_" + std::to_string(i + 1) + "_y_mm", [i](Grp g) { return g.grasp.contacts_mm[i].y(); }));
    }
    c.push_back(graspReal("focus_x_mm", [](Grp g) { return g.grasp.focus_mm.x(); }));
    c.push_back(graspReal("focus_y_mm", [](Grp g) { return g.grasp.focus_mm.y(); }));
    c.push_back({"config_ids", ColumnType::Text, [](const Ranking& r, int id) {
                   std::string s;
                   for (int k : r.grasps[id].config_ids) s += (s.empty() ? "" : " ") + std::to_string(k);
                   return CellValue(s);
                 }});
    c.push_back({"config_ranks", ColumnType::Text, [](const Ranking& r, int id) {
                   std::string s;
                   for (int k : r.grasps[id].config_ids) s += (s.empty() ? "" : " ") + std::to_string(r.configs[k].rank);
                   return CellValue(s);
                 }});
    return c;
  }();
  return cols;
}

const RankingColumn& learnedScoreColumn() {
  static const RankingColumn col = configReal("learned_score", [](const Ranking&, Cfg rc) { return rc.learned_score; });
  return col;
}

}  // namespace gripsim
