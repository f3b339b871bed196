// One registration function per gripsim command; each lives in its own cmd_*.cpp and
// throws gripsim::InputError for bad input (main turns it into exit code 2).
#pragma once

#include <CLI/CLI.hpp>

namespace gripsim::cli {

void addShapesCommand(CLI::App& app);
void addRankCommand(CLI::App& app);
void addSimulateCommand(CLI::App& app);
void addAnalyseCommand(CLI::App& app);
void addDrawCommand(CLI::App& app);
void addCampaignCommand(CLI::App& app);  // also export and merge (cmd_campaign.cpp)
void addExportCommand(CLI::App& app);
void addMergeCommand(CLI::App& app);
void addSnapshotCommand(CLI::App& app);
void addSelectCommand(CLI::App& app);    // cmd_select.cpp
void addReportCommand(CLI::App& app);
void addFidelityCommand(CLI::App& app);  // cmd_fidelity.cpp

}  // namespace gripsim::cli
