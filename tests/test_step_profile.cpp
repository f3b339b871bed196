// The step profile (step_profile.hpp): off by default; once on, each engine's stages add up
// within its step, contacts and rows are counted, and the trial's result does not change.
#include <gtest/gtest.h>

#include <cmath>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/step_profile.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/ranking.hpp"

using namespace gripsim;
using namespace gripsim::physics;

namespace {

TrialResult brickTrial(EngineKind engine) {
  static const Contour contour = io::builtinShape("brick");
  static const Configuration config = rankContour(contour).best().config;
  PhysicsSettings p;
  p.engine = engine;
  p.disturbance = false;
  return runTrial(contour, config, TrialConditions{}, p);
}

StepProfile total(const TrialResult& t) {
  StepProfile all;
  for (const auto& p : t.phase_profile) all += p;
  return all;
}

}  // namespace

// One test: enabling is process-wide, so the "off" half must run first.
TEST(StepProfile, OffByDefaultThenEachStageWithinTheStepAndTheResultUnchanged) {
  for (EngineKind engine : {EngineKind::Bullet, EngineKind::Mujoco}) {
    ASSERT_FALSE(stepProfilingEnabled());
    const TrialResult off = brickTrial(engine);
    EXPECT_EQ(total(off).steps, 0);
    EXPECT_EQ(total(off).step_s, 0);
  }
  const TrialResult bullet_off = brickTrial(EngineKind::Bullet), mujoco_off = brickTrial(EngineKind::Mujoco);
  enableStepProfiling();
  ASSERT_TRUE(stepProfilingEnabled());
  for (EngineKind engine : {EngineKind::Bullet, EngineKind::Mujoco}) {
    SCOPED_TRACE(engineName(engine));
    const TrialResult on = brickTrial(engine);
    const StepProfile p = total(on);
    EXPECT_EQ(p.steps, on.steps);
    EXPECT_GT(p.collision_s, 0);
    EXPECT_GT(p.constraints_s, 0);
    EXPECT_GT(p.solver_s, 0);
    EXPECT_LE(p.collision_s + p.constraints_s + p.solver_s, p.step_s * 1.0001);
    // The brick's grip: table and pad contacts every step after closing, each with its rows.
    EXPECT_GT(p.contacts, p.steps);
    EXPECT_GT(p.rows, 3 * p.contacts);
    // The closing phase touches the object: more contacts per step than the settle's table alone.
    const StepProfile& settle = on.phase_profile[1];
    const StepProfile& close = on.phase_profile[3];
    EXPECT_GT(double(close.contacts) / double(close.steps), double(settle.contacts) / double(settle.steps));
    // Profiling changes no measure.
    const TrialResult& off = engine == EngineKind::Bullet ? bullet_off : mujoco_off;
    for (const auto& f : resultFields()) {
      const CellValue a = f.get(off), b = f.get(on);
      const auto* x = std::get_if<double>(&a);
      if (x && std::isnan(*x)) EXPECT_TRUE(std::isnan(std::get<double>(b))) << f.name;
      else EXPECT_EQ(a, b) << f.name;
    }
  }
}
