// The Barrett BH8 hand description (URDF and link meshes) generated from the numbers of
// gripsim::BarrettGeometry, the single source of the hand's kinematic dimensions.
#pragma once

#include <string>
#include <vector>

#include "gripsim/barrett.hpp"

namespace gripsim::hand {

// What BarrettGeometry does not hold: link bodies, masses and joint efforts (mm, kg, N m).
struct HandBodyParameters {
  double palm_width_mm = 90;        // x and y extent of the palm box
  double palm_height_mm = 70;       // from the palm face (z = 0) up the back of the hand
  double base_thickness_mm = 20;    // finger bases hang this far below the palm face
  double base_width_mm = 25;
  double base_length_mm = 42;       // from the spread axis to the end of the base (knuckle at 50)
  double thumb_base_start_mm = 25;  // the thumb's base starts this far out from the palm centre
  double knuckle_depth_mm = 10;     // knuckle axes this far below the palm face
  double proximal_width_mm = 25;    // its ends are half rounds of pad_thickness about the joint axes
  double distal_overhang_mm = 8;    // the distal link reaches this far behind its joint axis
  double distal_width_mm = 22, distal_tip_width_mm = 18;
  double distal_back_mm = 8;        // distal link's back face above its axis
  double distal_tip_length_mm = 10; // the tip's end beyond the pad middle (keeps its table clearance)
  // The distal pad is an arc along the finger touching the pad surface at the pad middle, so a
  // tilted link meets a flat side on its curve, not at an edge. 30 mm, a fingertip pad's gentle
  // curve: a tilt t moves the contact R sin t along the pad and R (1 - cos t) in from the
  // flat-pad plane (5.2 and 0.5 mm at 10 deg), small beside the planner's fingertip point.
  double distal_pad_radius_mm = 30;
  // The tip end rounds off from the pad arc, tangent to it, at this radius (a 9 mm thick tip);
  // tilts beyond about 12 deg touch there.
  double distal_tip_radius_mm = 4.5;
  // Towards the joint the pad runs straight, tangent to the arc this far from the pad middle: a
  // convex link cannot keep the arc's slope over the 64 mm to its joint end (5 deg rises 5.5 mm).
  double distal_heel_deg = 5;
  double palm_mass_kg = 0.65, spread_base_mass_kg = 0.05, thumb_base_mass_kg = 0.03;
  double proximal_mass_kg = 0.08, distal_mass_kg = 0.05;
  double finger_effort_nm = 5, spread_effort_nm = 5;  // generous simulation bounds
  double finger_velocity_radps = 2, spread_velocity_radps = 1;
};

struct GeneratedFile {
  std::string relative_path;  // "barrett.urdf", "meshes/palm.obj", ...
  std::string contents;
};

// Every file of models/barrett except its README, byte for byte.
std::vector<GeneratedFile> describeBarrettHand(const BarrettGeometry& geometry,
                                               const HandBodyParameters& body = {});
// Writes them under dir (creating dir/meshes), each atomically; returns the paths written.
// Throws InputError when a file cannot be written.
std::vector<std::string> writeBarrettHand(const std::string& dir, const BarrettGeometry& geometry,
                                          const HandBodyParameters& body = {});

}  // namespace gripsim::hand
