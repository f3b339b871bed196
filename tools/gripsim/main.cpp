// gripsim: planar grips of unknown objects for a three-finger Barrett hand, ranked with the
// thesis's twelve criteria and checked in physics. See README.md for the commands.
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "gripsim/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gripsim: planar Barrett-hand grips ranked by the thesis's criteria and checked in physics"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gripsim " GRIPSIM_VERSION);  // CMake's project(VERSION)
  gripsim::cli::addShapesCommand(app);
  gripsim::cli::addRankCommand(app);
  gripsim::cli::addSimulateCommand(app);
  gripsim::cli::addAnalyseCommand(app);
  gripsim::cli::addDrawCommand(app);
  gripsim::cli::addCampaignCommand(app);
  gripsim::cli::addExportCommand(app);
  gripsim::cli::addMergeCommand(app);
  gripsim::cli::addSnapshotCommand(app);
  gripsim::cli::addSelectCommand(app);
  gripsim::cli::addReportCommand(app);
  gripsim::cli::addFidelityCommand(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Usage errors are bad input too: one line, exit 2 (docs/design.md §Contract).
    std::cerr << "gripsim: error: command line: " << e.what() << " (see gripsim --help)\n";
    return 2;
  } catch (const gripsim::InputError& e) {
    std::cerr << "gripsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gripsim: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
