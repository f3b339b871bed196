// The rank command's outputs: the thesis-style tables on stdout and the files of DESIGN 6
// (configurations.csv, grasps.csv, summary.json).
#pragma once

#include <ostream>
#include <string>

#include "gripsim/ranking.hpp"

namespace gripsim::cli {

std::string configurationsCsv(const Ranking& r);
std::string graspsCsv(const Ranking& r);
std::string summaryJson(const Ranking& r);
// rank --json: summary.json's object with "configurations" and "grasps", the rows of
// configurations.csv and grasps.csv (best first) as objects keyed by the CSV headers.
std::string rankJson(const Ranking& r);

// Thesis 5.1 and 5.2: the top configurations, the per-configuration criterion table and the
// grasp table with the configurations each grasp produced.
void printRankTables(std::ostream& out, const Ranking& r, int top, int table_rows);

}  // namespace gripsim::cli
