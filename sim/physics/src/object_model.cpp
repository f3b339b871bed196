// The object's description (object_model.hpp): exact mass properties and convex pieces.
#include "gripsim/physics/object_model.hpp"

#include <sstream>

#include "gripsim/format.hpp"

namespace gripsim::physics {

ObjectModel makeObjectModel(const Contour& contour, double height_mm, double mass_kg) {
  ObjectModel m;
  m.height_mm = height_mm;
  m.mass = prismMassProperties(contour.vertices, height_mm, mass_kg);
  m.pieces_mm = collisionPieces(contour.vertices, m.outline_tolerance_mm);
  return m;
}

ParamProblem ObjectSize::validate() const {
  const auto outside = [](const char* field, const char* range, double v) {
    return ParamProblem{field, std::string("must be in ") + range + ", got " + formatSignificant(v, 6)};
  };
  // 0 is "not given"; a negative or non-finite value never is.
  if (!(height_mm == 0 || (height_mm > 0 && height_mm <= 1000))) return outside("height_mm", "(0, 1000] mm", height_mm);
  if (!(mass_kg == 0 || (mass_kg > 0 && mass_kg <= 50))) return outside("mass_kg", "(0, 50] kg", mass_kg);
  if (!(density_kg_m3 == 0 || (density_kg_m3 > 0 && density_kg_m3 <= 30000)))
    return outside("density_kg_m3", "(0, 30000] kg/m3", density_kg_m3);
  if (mass_kg > 0 && density_kg_m3 > 0) return {"mass_kg", "give either a mass or a density, not both"};
  return {};
}

void applyObjectSize(const Contour& contour, const ObjectSize& size, PhysicsSettings& physics) {
  if (const ParamProblem p = size.validate(); !p.empty()) throw InputError(p.field, p.problem);
  if (size.height_mm > 0) physics.object_height_mm = size.height_mm;
  else if (contour.height_mm > 0) physics.object_height_mm = contour.height_mm;
  if (size.mass_kg > 0) {
    physics.base_mass_kg = size.mass_kg;
  } else if (size.density_kg_m3 > 0) {
    const double volume_m3 = contour.area_mm2 * physics.object_height_mm * 1e-9;
    const double mass_kg = size.density_kg_m3 * volume_m3;
    if (!(mass_kg > 0 && mass_kg <= 50)) {
      std::ostringstream e;
      e << "gives " << formatSignificant(mass_kg, 6) << " kg (" << formatSignificant(volume_m3 * 1e6, 6)
        << " litres at " << formatSignificant(size.density_kg_m3, 6) << " kg/m3): the mass must be in (0, 50] kg";
      throw InputError("density_kg_m3", e.str());
    }
    physics.base_mass_kg = mass_kg;
  }
}

}  // namespace gripsim::physics
