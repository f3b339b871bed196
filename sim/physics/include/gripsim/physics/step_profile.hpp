// Where an engine's steps spend their time, for the speed benchmark's profile
// (tools/bench/bench_trial_rate --profile). Off by default: enableStepProfiling() installs the
// engines' timers for the whole process (Bullet's profile-zone callbacks, MuJoCo's timer
// callback), and from then on every engine accumulates its steps' figures.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace gripsim::physics {

struct StepProfile {
  double step_s = 0;         // wall time inside the engine's step (its own code and the library's)
  double collision_s = 0;    // collision detection (broad and narrow phase)
  double constraints_s = 0;  // building the constraint rows from the contacts and joints
  double solver_s = 0;       // solving them (MuJoCo: its noslip pass included)
  long steps = 0;
  long contacts = 0;  // contact points, summed over the steps
  long rows = 0;      // constraint rows the solver was given, summed over the steps

  StepProfile& operator+=(const StepProfile& o);
  StepProfile operator-(const StepProfile& o) const;
};

// Process-wide and idempotent; profiling never changes a trial's result.
void enableStepProfiling();
bool stepProfilingEnabled();

}  // namespace gripsim::physics
