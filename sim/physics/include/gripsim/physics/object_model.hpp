// The object of a trial: the contour extruded to a prism standing on the table (DESIGN 5),
// described once per contour for every engine.
#pragma once

#include <vector>

#include "gripsim/contour.hpp"
#include "gripsim/polygon.hpp"

namespace gripsim::physics {

// Immutable description of the object built once per contour (style note 3). The mass
// properties are those of the exact contour; the collision pieces follow it within
// outline_tolerance_mm.
struct ObjectModel {
  double height_mm = 0;
  PrismMassProperties mass;                 // at the mass it was built with
  std::vector<std::vector<Vec2>> pieces_mm; // convex pieces (collisionPieces), contour frame
  double outline_tolerance_mm = 0.25;       // collision outline vs contour; a quarter of the margin
  double margin_m = 0.001;                  // collision margin of every piece (Bullet; the outline keeps it outside)
};
ObjectModel makeObjectModel(const Contour& contour, double height_mm, double mass_kg);

}  // namespace gripsim::physics
