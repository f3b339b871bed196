// The object's description (object_model.hpp): exact mass properties and convex pieces.
#include "gripsim/physics/object_model.hpp"

namespace gripsim::physics {

ObjectModel makeObjectModel(const Contour& contour, double height_mm, double mass_kg) {
  ObjectModel m;
  m.height_mm = height_mm;
  m.mass = prismMassProperties(contour.vertices, height_mm, mass_kg);
  m.pieces_mm = collisionPieces(contour.vertices, m.outline_tolerance_mm);
  return m;
}

}  // namespace gripsim::physics
