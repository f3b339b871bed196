// The engine-neutral half of the step profile (step_profile.hpp); each adapter installs its
// own timers when enableBulletProfiling / enableMujocoProfiling are called.
#include "gripsim/physics/step_profile.hpp"

#include <atomic>

namespace gripsim::physics {

void enableBulletProfiling();  // bullet/src/scene.cpp
void enableMujocoProfiling();  // mujoco/mujoco_engine.cpp

namespace {
std::atomic<bool> g_enabled{false};
}

StepProfile& StepProfile::operator+=(const StepProfile& o) {
  step_s += o.step_s;
  collision_s += o.collision_s;
  constraints_s += o.constraints_s;
  solver_s += o.solver_s;
  steps += o.steps;
  contacts += o.contacts;
  rows += o.rows;
  return *this;
}

StepProfile StepProfile::operator-(const StepProfile& o) const {
  StepProfile d = *this;
  d.step_s -= o.step_s;
  d.collision_s -= o.collision_s;
  d.constraints_s -= o.constraints_s;
  d.solver_s -= o.solver_s;
  d.steps -= o.steps;
  d.contacts -= o.contacts;
  d.rows -= o.rows;
  return d;
}

void enableStepProfiling() {
  if (g_enabled.exchange(true)) return;
  enableBulletProfiling();
  enableMujocoProfiling();
}

bool stepProfilingEnabled() { return g_enabled.load(std::memory_order_relaxed); }

}  // namespace gripsim::physics
