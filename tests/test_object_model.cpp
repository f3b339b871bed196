// The object's own size and mass (object_model.cpp): which height and mass a shape's
// prism takes, against hand-computed volumes.
#include <gtest/gtest.h>

#include "gripsim/error.hpp"
#include "gripsim/physics/object_model.hpp"

using gripsim::Contour;
using gripsim::InputError;
using gripsim::makeContour;
using gripsim::physics::applyObjectSize;
using gripsim::physics::ObjectSize;
using gripsim::physics::PhysicsSettings;

namespace {

Contour square(double side_mm, double height_mm = 0) {
  Contour c = makeContour({{0, 0}, {side_mm, 0}, {side_mm, side_mm}, {0, side_mm}}, "square");
  c.height_mm = height_mm;
  return c;
}

std::string errorOf(const Contour& c, const ObjectSize& s) {
  PhysicsSettings p;
  try {
    applyObjectSize(c, s, p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ObjectModel, AnOutlineKeepsTheDefaultsAMeshItsOwnHeight) {
  PhysicsSettings p;
  applyObjectSize(square(60), {}, p);
  EXPECT_EQ(p.object_height_mm, 50);
  EXPECT_EQ(p.base_mass_kg, 0.3);
  PhysicsSettings campaign;  // a campaign's physics: object_height_mm is the default of outlines only
  campaign.object_height_mm = 70;
  applyObjectSize(square(60), {}, campaign);
  EXPECT_EQ(campaign.object_height_mm, 70);
  applyObjectSize(square(60, 191), {}, campaign);
  EXPECT_EQ(campaign.object_height_mm, 191);
  EXPECT_EQ(campaign.base_mass_kg, 0.3);
}

TEST(ObjectModel, AGivenHeightAndMassWin) {
  PhysicsSettings p;
  applyObjectSize(square(60, 191), {120, 0.066, 0}, p);
  EXPECT_EQ(p.object_height_mm, 120);
  EXPECT_EQ(p.base_mass_kg, 0.066);
}

TEST(ObjectModel, DensityTimesThePrismsVolume) {
  PhysicsSettings p;
  // 100 x 100 mm, 37 mm tall: 0.37 litres; at 900 kg/m3, 0.333 kg.
  applyObjectSize(square(100, 37), {0, 0, 900}, p);
  EXPECT_NEAR(p.base_mass_kg, 900 * 0.1 * 0.1 * 0.037, 1e-12);
  PhysicsSettings q;  // the given height's volume, not the mesh's
  applyObjectSize(square(100, 37), {10, 0, 900}, q);
  EXPECT_NEAR(q.base_mass_kg, 900 * 0.1 * 0.1 * 0.010, 1e-12);
}

TEST(ObjectModel, OutOfRangeIsNamed) {
  EXPECT_EQ(errorOf(square(60), {-1, 0, 0}), "height_mm: must be in (0, 1000] mm, got -1");
  EXPECT_EQ(errorOf(square(60), {0, 60, 0}), "mass_kg: must be in (0, 50] kg, got 60");
  EXPECT_EQ(errorOf(square(60), {0, 1, 1000}), "mass_kg: give either a mass or a density, not both");
  EXPECT_EQ(errorOf(square(900), {1000, 0, 20000}).rfind("density_kg_m3: gives 16200 kg", 0), 0u)
      << errorOf(square(900), {1000, 0, 20000});
  EXPECT_EQ(errorOf(square(60), {0, 0, std::nan("")}), "density_kg_m3: must be in (0, 30000] kg/m3, got nan");
}
