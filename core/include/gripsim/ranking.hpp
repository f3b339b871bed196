// The whole selection pipeline on one contour: regions, grasps, configurations, criteria,
// and both ranks (thesis 4.3 and the grasp table of 5.2).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "gripsim/configuration.hpp"
#include "gripsim/contour.hpp"
#include "gripsim/criteria.hpp"
#include "gripsim/grasp.hpp"
#include "gripsim/regions.hpp"

namespace gripsim {

struct SelectionParams {
  RegionParams regions;
  GraspParams grasps;
  ConfigurationParams configurations;
  CriteriaParams criteria;
  // The first parameter out of its range; empty() when all are valid.
  ParamProblem validate() const;
};

struct RankedGrasp {
  Grasp grasp;
  CriteriaValues criteria;          // S1-S4, G1, G2 (C entries NaN)
  double quality = 0;               // sum of the six
  int rank = 0;                     // 1 = best
  std::vector<int> config_ids;      // configurations it produced, by increasing config rank
};

struct RankedConfiguration {
  Configuration config;             // config.id is the thesis's C1-order name
  CriteriaValues criteria;          // all twelve
  double quality = 0;               // sum of the ten configuration criteria
  int rank = 0;                     // 1 = best (by quality, or by learned_score when learned weights rank)
  double learned_score = std::numeric_limits<double>::quiet_NaN();  // P(clean) of learned weights; NaN: none
};

struct Ranking {
  Contour contour;
  SelectionParams params;
  std::vector<Region> regions;
  std::vector<RankedGrasp> grasps;           // indexed by grasp id
  std::vector<RankedConfiguration> configs;  // indexed by configuration id
  std::vector<int> config_order;             // configuration ids, best first
  std::vector<int> grasp_order;              // grasp ids, best first
  GraspCounts grasp_counts;
  ConfigurationCounts config_counts;
  const RankedConfiguration& best() const { return configs[config_order.front()]; }
};

// Throws InputError("parameters", ...) when params are invalid.
Ranking rankContour(const Contour& contour, const SelectionParams& params = {});

// Scores and ranks an already generated set of grasps (used by the analyses, which
// regenerate grasps with displaced foci). Grasp ids are reassigned to their index in `grasps`;
// match grips across rankings by their regions (and thumb), not by id.
Ranking rankGrasps(const Contour& contour, const std::vector<Region>& regions,
                   std::vector<Grasp> grasps, const SelectionParams& params);

}  // namespace gripsim
