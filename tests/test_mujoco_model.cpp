// The MuJoCo adapter's model cache (mujoco_model.hpp): a trial's model copied from its
// object's and given the trial's mu and mass is byte for byte the model its own MJCF compiles to.
#include "mujoco_model.hpp"

#include <gtest/gtest.h>
#include <mujoco/mjxmacro.h>

#include <cstring>
#include <string>
#include <vector>

#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"
#include "mujoco_mjcf.hpp"

using namespace gripsim;
using namespace gripsim::physics;

namespace {

const HandModel& hand() {
  static const HandModel m = loadHandModel(defaultHandUrdf());
  return m;
}

Contour lShape() {
  Contour c;
  c.vertices = {{0, 0}, {60, 0}, {60, 20}, {20, 20}, {20, 80}, {0, 80}};
  return c;
}

// The object's frame as the engine sets it (centre of mass, principal axes).
Transform bodyFromContour(const ObjectModel& o) {
  const auto& mp = o.mass;
  return Transform(Quat::axisAngle(Vec3(0, 0, 1), Real(mp.principal_angle_rad)),
                   Vec3(Real(mp.centre_mm.x() * kMmToM), Real(mp.centre_mm.y() * kMmToM),
                        Real(mp.centre_mm.z() * kMmToM)))
      .inverse();
}

// Everything a simulation reads: the sizes, the options, the statistics, every array (named
// when it differs).
void expectSameModel(const mjModel* a, const mjModel* b, const std::string& what) {
  ASSERT_EQ(a->nbuffer, b->nbuffer) << what;
  EXPECT_EQ(std::memcmp(&a->opt, &b->opt, sizeof a->opt), 0) << what;
  EXPECT_EQ(std::memcmp(&a->stat, &b->stat, sizeof a->stat), 0) << what;
  EXPECT_EQ(std::memcmp(a->buffer, b->buffer, static_cast<std::size_t>(a->nbuffer)), 0) << what;
  std::string differ;
  const mjModel* m = a;
  MJMODEL_POINTERS_PREAMBLE(m)
#define X(type, name, nr, nc) \
  if (std::memcmp(a->name, b->name, sizeof(type) * static_cast<std::size_t>(m->nr * (nc))) != 0) differ += " " #name;
  MJMODEL_POINTERS
#undef X
  EXPECT_EQ(differ, "") << what;
}

}  // namespace

// Trials of one object in turn (the first compiles its model, the rest copy it), each against
// its own text compiled: other mu, other masses, no torsion, and a frictionless one (condim 1).
TEST(MujocoModel, ATrialsModelFromItsObjectsIsTheCompiledOne) {
  struct Case {
    double mu, torsion_m, mass_kg;
  };
  const std::vector<Case> cases = {{0.5, 0.003, 0.3}, {0.3, 0.0018, 0.15}, {1.2, 0.0072, 0.9},
                                   {0.8, 0, 0.6},     {0, 0, 0.3},         {0.5, 0.003, 0.3}};
  for (const Case& c : cases) {
    const ObjectModel object = makeObjectModel(lShape(), 50, c.mass_kg);
    EngineSetup s;
    s.hand = &hand();
    s.object = &object;
    s.mu = c.mu;
    s.pad_torsion_m = c.torsion_m;
    const Transform frame = bodyFromContour(object);
    const MujocoModel cached = sceneModel(s, hand(), frame);
    const MujocoModel compiled = compileMjcf(sceneMjcf(s, hand(), frame), hand());
    const std::string what = "mu " + std::to_string(c.mu) + ", mass " + std::to_string(c.mass_kg);
    expectSameModel(cached.get(), compiled.get(), what);
  }
}

// Without the trial's values set (the object's model as cached), the models differ: the test
// above can see a value left behind.
TEST(MujocoModel, TheObjectsOwnModelIsNotTheTrials) {
  const ObjectModel object = makeObjectModel(lShape(), 50, 0.45);
  EngineSetup s;
  s.hand = &hand();
  s.object = &object;
  s.mu = 0.7;
  s.pad_torsion_m = 0.004;
  const Transform frame = bodyFromContour(object);
  const MujocoModel compiled = compileMjcf(sceneMjcf(s, hand(), frame), hand());
  EngineSetup other = s;
  other.mu = 0.9;
  const MujocoModel cached = sceneModel(other, hand(), frame);
  ASSERT_EQ(cached->nbuffer, compiled->nbuffer);
  EXPECT_NE(std::memcmp(cached->buffer, compiled->buffer, static_cast<std::size_t>(cached->nbuffer)), 0);
}
