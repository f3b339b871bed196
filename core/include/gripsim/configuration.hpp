// Barrett configurations of a grasp (thesis 2.3, docs/design.md §Configurations): for each thumb
// choice, the thumb line's direction is searched in one dimension for the best force line (C1).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "gripsim/barrett.hpp"
#include "gripsim/grasp.hpp"
#include "gripsim/error.hpp"

namespace gripsim {

struct ConfigurationParams {
  BarrettGeometry hand;
  double max_spread_rad = kPi / 2;   // thesis 4.1: the spread may not exceed 90 deg
  int search_samples = 37;           // coarse samples of the thumb direction over +-90 deg
  int search_refinements = 16;       // golden-section steps around the best coarse sample
  double coincide_mm = 1e-3;         // contact and mirrored contact closer than this coincide
  // The first parameter out of its range; empty() when all are valid.
  ParamProblem validate() const;
};

struct Configuration {
  int id = 0;                         // thesis naming: order by C1 (then generation order)
  int grasp_id = 0;
  bool two_finger = false;
  int thumb = 0;                      // which of the grasp's contacts (0..2) the thumb takes
  // Everything below is by finger: [F1, F2, F3 = thumb].
  std::array<int, 3> regions{};
  std::array<Vec2, 3> contacts_mm{};
  std::array<Vec2, 3> normals{};      // inward normals (ideal forces N_i)
  std::array<Vec2, 3> forces{};       // real force directions F_i, unit
  std::array<double, 3> extension_mm{};  // e_i: palm centre to contact, in the plane
  std::array<double, 3> deviation_rad{}; // delta_i: angle between F_i and N_i
  PalmPose palm;                      // palm centre and yaw
  double spread_rad = 0;              // theta
  Vec2 real_focus_mm{0, 0};           // C_C; two-finger: the triangle centre C_T
};

struct ConfigurationCounts {
  long attempted = 0;                 // (grasp, thumb) pairs
  long spread_too_wide = 0;           // best direction still needs a spread over the limit
  long contact_behind = 0;            // a finger would have to pull (force against the normal)
  long out_of_reach = 0;              // a contact beyond the finger's reach
  long same_side = 0;                 // the two non-thumb contacts are on one side of every thumb line
  long parallel = 0;                  // finger lines parallel to the thumb line, not 25 mm beside it
  long produced = 0;
};

// The configuration of one grasp with the thumb on contact `thumb` and the thumb pushing
// along thumb_push (unit, world); returns why it is infeasible, or None and fills *out.
// Two-finger grasps ignore thumb_push (their axis is fixed by the regions).
enum class Infeasible { None, SpreadTooWide, ContactBehind, OutOfReach, SameSide, Parallel };
Infeasible solveConfiguration(const Grasp& g, int thumb, const Vec2& thumb_push,
                              const ConfigurationParams& params, Configuration* out);

// All configurations of all grasps (up to three per three-finger grasp, one per two-finger
// grasp), with ids not yet assigned (the ranking assigns the thesis's C1 order).
std::vector<Configuration> generateConfigurations(const std::vector<Grasp>& grasps,
                                                  const ConfigurationParams& params,
                                                  double mu, ConfigurationCounts* counts = nullptr);

}  // namespace gripsim
