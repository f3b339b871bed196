// The MuJoCo adapter's compiled scene (private to the adapter; test_mujoco_model checks it):
// MJCF text compiled from memory, and each trial's model from a per-object cache.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/rigid.hpp"

namespace gripsim::physics {

struct MujocoModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using MujocoModel = std::unique_ptr<mjModel, MujocoModelDeleter>;

// Compiles MJCF text (nothing is written to disk). A rejection is the hand description's
// InputError, on one line, with our element names (link<i>) given as the URDF's.
MujocoModel compileMjcf(const std::string& xml, const HandModel& hand);

// The model of sceneMjcf(s, hand, body_from_contour) (mujoco_mjcf.hpp), byte for byte what
// compiling that text gives. Compiling costs about 5 ms, 8 % of a trial, and a campaign's
// trials of one object differ only in mu and the object's mass: each object's model is
// compiled once (with those values standing in) and copied, the trial's values set in the copy
// and MuJoCo's derived constants recomputed (mj_setConst). The cache holds the last 64
// objects' models, shared by every thread.
MujocoModel sceneModel(const EngineSetup& s, const HandModel& hand, const Transform& body_from_contour);

}  // namespace gripsim::physics
