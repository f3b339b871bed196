// Grasps (thesis 2.2 and 2.4): force-closure triplets of regions with the force focus at
// the centre of the friction cones' intersection, and virtual two-finger grasps.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "gripsim/contour.hpp"
#include "gripsim/regions.hpp"
#include "gripsim/error.hpp"

namespace gripsim {

struct GraspParams {
  // The friction of the generation cones (docs/design.md §Grasps), not the criterion's.
  double generation_mu = 0.2;
  double finger_gap_mm = 50.0;       // F1-F2 distance side by side (two spread axes 2 x 25 mm)
  // The first parameter out of its range; empty() when all are valid.
  ParamProblem validate() const;
};

struct Grasp {
  int id = 0;                        // generation order (region triplets, then pairs)
  bool two_finger = false;
  // Three-finger: three distinct regions, increasing index, contacts in the same order.
  // Two-finger: {first finger's region, second finger's region (the same), thumb region}.
  std::array<int, 3> regions{};
  std::array<Vec2, 3> contacts_mm{};
  std::array<Vec2, 3> normals{};     // inward unit normals: the ideal force directions N_i
  Vec2 focus_mm{0, 0};               // force focus C_G; two-finger: triangle centre C_T
};

struct GraspCounts {
  long triplets_tried = 0;
  long not_spanning = 0;             // inward normals do not positively span the plane
  long cones_disjoint = 0;           // friction cones do not intersect
  long contact_off_region = 0;       // a foot of the perpendicular falls off its segment
  long pairs_tried = 0;              // region pairs examined for two-finger grasps
  long three_finger = 0, two_finger = 0;
};

std::vector<Grasp> generateGrasps(const Contour& contour, const std::vector<Region>& regions,
                                  const GraspParams& params, GraspCounts* counts = nullptr);

// The three-finger grasp of a region triplet for a given force focus: contacts are the feet
// of the perpendiculars from the focus. Empty when a foot falls outside its segment.
std::optional<Grasp> graspFromFocus(const std::vector<Region>& regions, std::array<int, 3> triplet,
                                    const Vec2& focus_mm);

// A grasp with its focus moved by displacement_mm and its contacts regenerated (thesis 5.5):
// three-finger grasps through graspFromFocus, two-finger grasps by shifting the thumb line.
std::optional<Grasp> displaceGrasp(const Grasp& g, const std::vector<Region>& regions,
                                   const Vec2& displacement_mm, const GraspParams& params);

}  // namespace gripsim
