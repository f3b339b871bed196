// The object of a trial: the contour extruded to a prism standing on the table (docs/design.md
// §Object), described once per contour for every engine.
#pragma once

#include <string>
#include <vector>

#include "gripsim/contour.hpp"
#include "gripsim/error.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/polygon.hpp"

namespace gripsim::physics {

// Immutable description of the object built once per contour (docs/design.md §Models and trial
// state). The mass properties are those of the exact contour; the collision pieces follow it
// within outline_tolerance_mm.
struct ObjectModel {
  double height_mm = 0;
  PrismMassProperties mass;                 // at the mass it was built with
  std::vector<std::vector<Vec2>> pieces_mm; // convex pieces (collisionPieces), contour frame
  double outline_tolerance_mm = 0.25;       // collision outline vs contour; a quarter of the margin
  double margin_m = kCollisionMarginM;      // collision margin of every piece (Bullet; the outline keeps it outside)
};
ObjectModel makeObjectModel(const Contour& contour, double height_mm, double mass_kg);

// The object's own size and mass as given for one shape (--object-height-mm, --mass-kg,
// --density-kg-m3; a campaign file's height_mm, mass_kg, density_kg_m3; 0: not given).
struct ObjectSize {
  double height_mm = 0;      // prism height, mm
  double mass_kg = 0;        // mass at weight index 1, kg
  double density_kg_m3 = 0;  // mass at weight index 1 = density x the prism's volume
  // The first field out of range ("height_mm", "must be in (0, 1000] mm, got 2000"); empty when valid.
  ParamProblem validate() const;
};

// Sets the prism of one shape into `physics`: its height object_height_mm is the
// given height, else the shape's own (Contour::height_mm, a mesh's extent along its up axis),
// else physics.object_height_mm as it was (50 mm by default; a campaign's physics: default);
// its mass at weight index 1, base_mass_kg, is the given mass, else the density times the
// area times that height, else base_mass_kg as it was (0.3 kg). A trial's mass is then
// base_mass_kg x its weight index. Throws InputError("density_kg_m3", ...) when the mass it
// gives is outside base_mass_kg's range.
void applyObjectSize(const Contour& contour, const ObjectSize& size, PhysicsSettings& physics);

}  // namespace gripsim::physics
