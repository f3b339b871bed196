// The MuJoCo adapter's scene description (docs/design.md §Engines): the trial's table, object
// and Barrett hand as one MJCF model, written in memory from the shared descriptions (HandModel
// from the URDF, ObjectModel from the contour's convex pieces), with MuJoCo's contact model.
// Private to the adapter: mujoco_engine.cpp compiles it and steps it.
#pragma once

#include <string>

#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"

namespace gripsim::physics {

// The scene as MJCF: the hand of `hand` (*s.hand), the object of s.object with its body frame
// at body_from_contour's inverse (the object's centre of mass along its principal axes, in the
// contour frame). Every name is ours (link<i>, j<i>, piece<k>, mount_x ... mount_yaw,
// carriage<k>, object, table), never one from the URDF, so that no description can make the
// text invalid.
std::string sceneMjcf(const EngineSetup& s, const HandModel& hand, const Transform& body_from_contour);

}  // namespace gripsim::physics
