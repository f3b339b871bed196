// The rank command's outputs: the thesis-style tables on stdout and the files of
// docs/design.md §Contract (configurations.csv, grasps.csv, summary.json).
#pragma once

#include <ostream>
#include <string>

#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::cli {

// One rule for an outline the hand cannot grasp: it is an answer, not bad input. The commands
// that report on a shape's grips (rank, analyse, draw) print their counts and this line and exit
// 0; the commands that need a grip to act on (simulate, snapshot) exit 2 ("no feasible
// configuration to simulate").
extern const char* const kNoFeasibleConfiguration;

std::string configurationsCsv(const Ranking& r);
std::string graspsCsv(const Ranking& r);
std::string summaryJson(const Ranking& r);
// rank --json: summary.json's object with "configurations" and "grasps", the rows of
// configurations.csv and grasps.csv (best first) as objects keyed by the CSV headers; each
// configuration with its "pose" for the hand and prism of `physics` (select's), the frames once
// in "pose_frames".
std::string rankJson(const Ranking& r, const physics::PhysicsSettings& physics);

// Thesis 5.1 and 5.2: the top configurations, the per-configuration criterion table and the
// grasp table with the configurations each grasp produced.
void printRankTables(std::ostream& out, const Ranking& r, int top, int table_rows);

}  // namespace gripsim::cli
