#include "output.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gripsim/campaign/select.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/files.hpp"
#include "gripsim/learned_weights.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/ranking_tables.hpp"

namespace gripsim::cli {
namespace {

constexpr double kDeg = 180.0 / kPi;

// Fixed six decimals: enough for mm and criteria, stable across runs; NaN stays empty.
std::string num(double v) { return std::isnan(v) ? std::string() : formatFixed(v, 6); }

// One CSV row per id, the cells of the column table (ranking_tables.hpp) in order.
std::string tableCsv(const Ranking& r, const std::vector<RankingColumn>& columns, const std::vector<int>& ids) {
  std::ostringstream o;
  std::vector<std::string> row;
  for (const auto& c : columns) row.push_back(c.name);
  io::writeCsvRow(o, row);
  for (int id : ids) {
    row.clear();
    for (const auto& c : columns) {
      const CellValue v = c.get(r, id);
      if (const auto* n = std::get_if<long long>(&v)) row.push_back(std::to_string(*n));
      else if (const auto* x = std::get_if<double>(&v)) row.push_back(num(*x));
      else row.push_back(std::get<std::string>(v));
    }
    io::writeCsvRow(o, row);
  }
  return o.str();
}

}  // namespace

const char* const kNoFeasibleConfiguration =
    "no feasible configuration: the Barrett hand cannot grasp this outline with these parameters";

std::string configurationsCsv(const Ranking& r) {
  std::vector<RankingColumn> columns = configurationColumns();
  if (rankedByLearnedWeights(r)) columns.push_back(learnedScoreColumn());
  return tableCsv(r, columns, r.config_order);
}

std::string graspsCsv(const Ranking& r) { return tableCsv(r, graspColumns(), r.grasp_order); }

namespace {

// The rows of a column table as JSON objects, one per id, keys the CSV headers (NaN: null).
nlohmann::json tableJson(const Ranking& r, const std::vector<RankingColumn>& columns, const std::vector<int>& ids) {
  nlohmann::json rows = nlohmann::json::array();
  for (int id : ids) {
    nlohmann::json row = nlohmann::json::object();
    for (const auto& c : columns) {
      const CellValue v = c.get(r, id);
      if (const auto* n = std::get_if<long long>(&v)) row[c.name] = *n;
      else if (const auto* x = std::get_if<double>(&v)) row[c.name] = std::isfinite(*x) ? nlohmann::json(*x) : nlohmann::json();
      else row[c.name] = std::get<std::string>(v);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json summaryObject(const Ranking& r) {
  using nlohmann::json;
  const Contour& c = r.contour;
  const SelectionParams& p = r.params;
  json j;
  j["shape"] = c.name;
  j["vertices"] = c.vertices.size();
  j["area_mm2"] = c.area_mm2;
  j["perimeter_mm"] = c.perimeter_mm;
  j["centroid_mm"] = {c.centroid_mm.x(), c.centroid_mm.y()};
  j["major_axis_deg"] = c.major_axis_rad * kDeg;
  j["semi_axes_mm"] = {c.semi_major_mm, c.semi_minor_mm};
  const GraspCounts& gc = r.grasp_counts;
  const ConfigurationCounts& cc = r.config_counts;
  j["counts"] = {{"regions", r.regions.size()},
                 {"triplets_tried", gc.triplets_tried},
                 {"triplets_not_spanning", gc.not_spanning},
                 {"triplets_cones_disjoint", gc.cones_disjoint},
                 {"triplets_contact_off_region", gc.contact_off_region},
                 {"pairs_tried", gc.pairs_tried},
                 {"grasps", r.grasps.size()},
                 {"three_finger_grasps", gc.three_finger},
                 {"two_finger_grasps", gc.two_finger},
                 {"configurations", r.configs.size()},
                 {"configuration_attempts", cc.attempted},
                 {"dropped_spread_over_limit", cc.spread_too_wide},
                 {"dropped_contact_behind_finger", cc.contact_behind},
                 {"dropped_out_of_reach", cc.out_of_reach},
                 {"dropped_contacts_same_side", cc.same_side},
                 {"dropped_parallel_finger_lines", cc.parallel}};
  j["parameters"] = {{"mu", p.criteria.mu},
                     {"pos_error_mm", p.criteria.pos_error_mm},
                     {"weight", p.criteria.weight},
                     {"eta_mm", p.criteria.eta_mm},
                     {"s1_text_two_finger", p.criteria.s1_text_two_finger},
                     {"generation_mu", p.grasps.generation_mu},
                     {"finger_gap_mm", p.grasps.finger_gap_mm},
                     {"sample_spacing_mm", p.regions.sample_spacing_mm},
                     {"curvature_window_mm", p.regions.curvature_window_mm},
                     {"max_curvature_rate", p.regions.max_curvature_rate},
                     {"max_turning_deg", p.regions.max_turning_rad * kDeg},
                     {"max_abs_curvature", p.regions.max_abs_curvature},
                     {"min_region_mm", p.regions.min_region_mm},
                     {"fit_tolerance_mm", p.regions.fit_tolerance_mm},
                     {"max_spread_deg", p.configurations.max_spread_rad * kDeg},
                     {"search_samples", p.configurations.search_samples},
                     {"search_refinements", p.configurations.search_refinements}};
  j["ranked_by"] = rankedByLearnedWeights(r) ? "learned_score" : "quality";
  if (r.configs.empty()) {
    j["best"] = nullptr;
  } else {
    const RankedConfiguration& b = r.best();
    json crit;
    for (int k = 0; k < kNumCriteria; ++k) crit[criterionName(k)] = b.criteria[k];
    j["best"] = {{"config_id", b.config.id},
                 {"grasp_id", b.config.grasp_id},
                 {"two_finger", b.config.two_finger},
                 {"quality", b.quality},
                 {"learned_score", std::isfinite(b.learned_score) ? json(b.learned_score) : json()},
                 {"criteria", crit},
                 {"palm_mm", {b.config.palm.centre_mm.x(), b.config.palm.centre_mm.y()}},
                 {"palm_yaw_deg", b.config.palm.yaw_rad * kDeg},
                 {"spread_deg", b.config.spread_rad * kDeg},
                 {"extension_mm", b.config.extension_mm}};
  }
  return j;
}

}  // namespace

std::string summaryJson(const Ranking& r) { return summaryObject(r).dump(2) + "\n"; }

std::string rankJson(const Ranking& r, const physics::PhysicsSettings& physics) {
  nlohmann::json j = summaryObject(r);
  std::vector<RankingColumn> columns = configurationColumns();
  if (rankedByLearnedWeights(r)) columns.push_back(learnedScoreColumn());
  j["configurations"] = tableJson(r, columns, r.config_order);
  for (std::size_t k = 0; k < r.config_order.size(); ++k)
    j["configurations"][k]["pose"] = campaign::graspPoseJson(
        physics::graspPose(r.contour, r.configs[static_cast<std::size_t>(r.config_order[k])].config, physics));
  j["pose_frames"] = campaign::graspPoseFramesJson(physics);
  j["grasps"] = tableJson(r, graspColumns(), r.grasp_order);
  return j.dump(2) + "\n";
}

void printRankTables(std::ostream& out, const Ranking& r, int top, int table_rows) {
  char line[512];
  const auto& gc = r.grasp_counts;
  const auto& cc = r.config_counts;
  std::snprintf(line, sizeof line,
                "%s: %zu vertices, area %.0f mm2, %zu regions, %zu grasps (%ld two-finger) from %ld "
                "triplets, %zu configurations\n",
                r.contour.name.c_str(), r.contour.vertices.size(), r.contour.area_mm2, r.regions.size(),
                r.grasps.size(), gc.two_finger, gc.triplets_tried, r.configs.size());
  out << line;
  const long dropped = cc.attempted - cc.produced;
  if (dropped > 0) {
    std::snprintf(line, sizeof line,
                  "dropped %ld of %ld (grasp, thumb) placements: %ld spread over 90 deg, %ld contact "
                  "behind a finger, %ld out of reach, %ld contacts on one side, %ld parallel lines\n",
                  dropped, cc.attempted, cc.spread_too_wide, cc.contact_behind, cc.out_of_reach, cc.same_side,
                  cc.parallel);
    out << line;
  }
  if (r.configs.empty()) {
    out << kNoFeasibleConfiguration << "\n";
    return;
  }
  const bool learned = rankedByLearnedWeights(r);
  out << (learned ? "\nRank  Config   Value  Learned\n" : "\nRank  Config   Value\n");
  for (int k = 0; k < std::min<int>(top, static_cast<int>(r.config_order.size())); ++k) {
    const RankedConfiguration& c = r.configs[r.config_order[k]];
    if (learned) std::snprintf(line, sizeof line, "%4d  %6d  %6.3f  %7.3f\n", c.rank, c.config.id, c.quality, c.learned_score);
    else std::snprintf(line, sizeof line, "%4d  %6d  %6.3f\n", c.rank, c.config.id, c.quality);
    out << line;
  }
  out << "\n  Cf   Rk 2F Th";
  for (int c = 0; c < kNumCriteria; ++c) {
    std::snprintf(line, sizeof line, " %6s", criterionName(c));
    out << line;
  }
  out << "\n";
  for (int id = 0; id < std::min<int>(table_rows, static_cast<int>(r.configs.size())); ++id) {
    const RankedConfiguration& c = r.configs[id];
    std::snprintf(line, sizeof line, "%4d %4d %2s %2d", id, c.rank, c.config.two_finger ? "x" : "", c.config.thumb);
    out << line;
    for (double v : c.criteria) {
      std::snprintf(line, sizeof line, " %6.2f", v);
      out << line;
    }
    out << "\n";
  }
  out << "\n  Gr   Value   Cf1 ( Rk)  Cf2 ( Rk)  Cf3 ( Rk)\n";
  for (int k = 0; k < std::min<int>(top, static_cast<int>(r.grasp_order.size())); ++k) {
    const RankedGrasp& g = r.grasps[r.grasp_order[k]];
    std::snprintf(line, sizeof line, "%4d  %6.3f", g.rank, g.quality);
    out << line;
    for (int id : g.config_ids) {
      std::snprintf(line, sizeof line, "  %3d (%3d)", id, r.configs[id].rank);
      out << line;
    }
    out << "\n";
  }
}

}  // namespace gripsim::cli
