// The columns of configurations.csv and grasps.csv (docs/design.md §Contract), each described
// once: the CSV writer of `gripsim rank` and the Python module's arrays are both generated from
// these tables.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "gripsim/cell_value.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim {

enum class ColumnType { Integer, Real, Text };  // a CellValue's long long, double, string

struct RankingColumn {
  std::string name;  // CSV header, unit last ("palm_x_mm", "spread_deg")
  ColumnType type = ColumnType::Real;
  std::function<CellValue(const Ranking&, int id)> get;  // id: a configuration or grasp id
};

// One row per configuration, best first (Ranking::config_order).
const std::vector<RankingColumn>& configurationColumns();
// One row per grasp, best first (Ranking::grasp_order); config_ids and config_ranks are
// space-separated lists, best configuration first.
const std::vector<RankingColumn>& graspColumns();
// learned_score, after the configuration columns of a ranking by learned weights only
// (rankByLearnedWeights): the learned P(clean), higher is better; rank then follows it.
const RankingColumn& learnedScoreColumn();

}  // namespace gripsim
