// `gripsim analyse` and `gripsim draw` end to end: files written, JSON parses, the same seed
// gives byte-identical stability tables, bad input is one line and exit code 2.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "temp_dir.hpp"
#include "file_util.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& args, const fs::path& out, const fs::path& err) {
  const std::string cmd = std::string(GRIPSIM_EXE) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path scratch(const std::string& name) {
  const fs::path d = gripsim::testing::processTempDir() / ("analysis_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(AnalyseCli, WritesTablesAndJson) {
  const fs::path d = scratch("tables");
  ASSERT_EQ(run("analyse shazia --out " + (d / "a").string() + " --format json", d / "out", d / "err"), 0)
      << slurp(d / "err");
  const auto j = nlohmann::json::parse(slurp(d / "out"));
  EXPECT_EQ(j["shape"], "shazia");
  EXPECT_EQ(j["correlation"]["names"].size(), 13u);
  EXPECT_EQ(j["stability"]["trials"], 20);
  for (const char* f : {"correlation_pearson.csv", "correlation_spearman.csv", "summary.csv", "parameters.csv",
                        "stability.csv", "clusters_configurations.csv", "clusters_grasps.csv", "epsilon.csv",
                        "analysis.txt", "analysis.json"})
    EXPECT_TRUE(fs::is_regular_file(d / "a" / f)) << f;
  EXPECT_EQ(slurp(d / "a" / "stability.csv").rfind("config_id,original_rank,original_quality,average_rank", 0), 0u);
  // The text report carries the thesis's table headings.
  const std::string text = slurp(d / "a" / "analysis.txt");
  EXPECT_NE(text.find("Worst % "), std::string::npos);
  EXPECT_NE(text.find("grasp rk vs first config. rk"), std::string::npos);
}

TEST(AnalyseCli, SameSeedSameStabilityTable) {
  const fs::path d = scratch("seed");
  ASSERT_EQ(run("analyse bridge --seed 5 --out " + (d / "a").string(), d / "o1", d / "e1"), 0);
  ASSERT_EQ(run("analyse bridge --seed 5 --out " + (d / "b").string(), d / "o2", d / "e2"), 0);
  ASSERT_EQ(run("analyse bridge --seed 6 --out " + (d / "c").string(), d / "o3", d / "e3"), 0);
  EXPECT_EQ(slurp(d / "a" / "stability.csv"), slurp(d / "b" / "stability.csv"));
  EXPECT_NE(slurp(d / "a" / "stability.csv"), slurp(d / "c" / "stability.csv"));
}

TEST(AnalyseCli, BadInputIsOneLineAndExitTwo) {
  const fs::path d = scratch("bad");
  EXPECT_EQ(run("analyse no-such-shape.txt", d / "out", d / "err"), 2);
  const std::string err = slurp(d / "err");
  EXPECT_EQ(err.rfind("gripsim: error: no-such-shape.txt: ", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
  EXPECT_EQ(run("analyse", d / "out", d / "err"), 2);
  EXPECT_EQ(run("analyse shazia --trials 0", d / "out", d / "err"), 2);
  EXPECT_EQ(run("draw shazia --top 0 --out " + d.string(), d / "out", d / "err"), 2);
}

TEST(DrawCli, WritesOnePngPerGripAndTheSheets) {
  const fs::path d = scratch("draw");
  ASSERT_EQ(run("draw duck --top 3 --size-px 400 --out " + (d / "fig").string(), d / "out", d / "err"), 0)
      << slurp(d / "err");
  for (const char* f : {"config_rank01.png", "config_rank02.png", "config_rank03.png", "grasp_rank01.png",
                        "regions.png", "contact_sheet.png", "region_space.png"}) {
    const fs::path p = d / "fig" / f;
    ASSERT_TRUE(fs::is_regular_file(p)) << f;
    // PNG signature.
    std::ifstream in(p, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << f;
  }
  EXPECT_FALSE(fs::exists(d / "fig" / "config_rank04.png"));
}

// --config: only the listed configurations (the report's gallery draws its grips by id).
TEST(DrawCli, ConfigDrawsTheListedIdsOnlyAndRefusesAnUnknownOne) {
  const fs::path d = scratch("draw_config");
  ASSERT_EQ(run("draw duck --config 3 --config 7 --size-px 200 --out " + (d / "fig").string(), d / "out", d / "err"), 0)
      << slurp(d / "err");
  EXPECT_TRUE(fs::is_regular_file(d / "fig" / "config3.png"));
  EXPECT_TRUE(fs::is_regular_file(d / "fig" / "config7.png"));
  EXPECT_FALSE(fs::exists(d / "fig" / "config_rank01.png"));
  EXPECT_FALSE(fs::exists(d / "fig" / "contact_sheet.png"));
  EXPECT_EQ(run("draw duck --config 99999 --out " + (d / "bad").string(), d / "out", d / "err"), 2);
  const std::string err = slurp(d / "err");
  EXPECT_EQ(err.rfind("gripsim: error: --config: no configuration 99999 (ids 0..", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
}
