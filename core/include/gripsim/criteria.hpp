// The twelve quality criteria of thesis chapter 4, normalised (table 4.2 with the
// resolutions of docs/design.md §Thesis contradictions). Lower is better; 0 is the ideal for all
// but S2 and S4.
#pragma once

#include <array>
#include <string>

#include "gripsim/configuration.hpp"
#include "gripsim/contour.hpp"
#include "gripsim/grasp.hpp"
#include "gripsim/regions.hpp"
#include "gripsim/error.hpp"

namespace gripsim {

struct CriteriaParams {
  double mu = 0.4;                 // friction coefficient threshold (thesis 4.2.2)
  double pos_error_mm = 2.0;       // positioning error threshold lambda, mm
  double weight = 1.0;             // object weight index W (light 0.5, medium 1, heavy 2)
  double eta_mm = 101.5;           // optimal maximum finger extension, mm
  bool s1_text_two_finger = false; // S1'' as the thesis text writes it instead of table 4.2
  // The first parameter out of its range; empty() when all are valid.
  ParamProblem validate() const;
};

// Index of each criterion in a CriteriaValues array, in the order of every table and CSV.
enum Criterion { C1, C2, C3, C4, C5, C6, S1, S2, S3, S4, G1, G2, kNumCriteria };
const char* criterionName(int c);  // "c1" ... "g2"

using CriteriaValues = std::array<double, kNumCriteria>;

// Object features the criteria normalise with.
struct ObjectFeatures {
  double area_mm2;
  Vec2 centroid_mm;
  double mean_semi_axis_mm;  // (l_axis + s_axis) / 2
};
ObjectFeatures objectFeatures(const Contour& c);

// S1-S4, G1, G2 of a grasp (C entries are NaN).
CriteriaValues graspCriteria(const Grasp& g, const std::vector<Region>& regions,
                             const ObjectFeatures& obj, const CriteriaParams& p);
// All twelve of a configuration: C1-C6 and S1-S4 of its own, G1 and G2 of its grasp.
CriteriaValues configurationCriteria(const Configuration& cfg, const Grasp& g,
                                     const std::vector<Region>& regions, const ObjectFeatures& obj,
                                     const CriteriaParams& p);

// Criterion C1 alone, used by the configuration search.
double forceLineC1(const std::array<double, 3>& deviation_rad, double mu);

// Overall qualities: sum of the ten configuration criteria / six grasp criteria.
double configurationQuality(const CriteriaValues& v);
double graspQuality(const CriteriaValues& v);

}  // namespace gripsim
