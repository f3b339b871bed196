// What gripsim snapshot shares with the commands that render a trial too (gripsim select).
#pragma once

#include <cstdio>
#include <string>

#include "gripsim/physics/trial.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/render/snapshot.hpp"

namespace gripsim::cli {

// A file-name-safe stem of the shape: its name, or a file's name without directory or extension.
std::string shapeStem(const std::string& shape);

// Writes the snapshotter's rendered moments as out_dir/<prefix><moment>.png, printing each
// "wrote ..." line on `log` and each failure as a warning on stderr; counts them.
void writeRenderedMoments(render::TrialSnapshotter& snapshotter, const std::string& out_dir, const std::string& prefix,
                          int* written, int* failed, std::FILE* log = stdout);

// One trial of configuration config_id, every key moment rendered with the default snapshot
// options into out_dir (created), as `gripsim snapshot SHAPE --config ID --out DIR` does;
// the disturbance phase off. Returns the trial.
physics::TrialResult writeTrialSnapshots(const Ranking& ranking, int config_id, const physics::TrialConditions& conditions,
                                         physics::PhysicsSettings physics, const std::string& shape,
                                         const std::string& out_dir, std::FILE* log = stdout);

}  // namespace gripsim::cli
