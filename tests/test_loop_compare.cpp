// tools/loop_compare.py (closing the loop) on two tiny exports worked out by hand.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "temp_dir.hpp"
#include "file_util.hpp"

namespace fs = std::filesystem;

namespace {

// Two shapes; per (shape, rank) a list of clean (1) / not (0) trials; "u" an unstable one.
void writeExport(const fs::path& p, const std::vector<std::tuple<std::string, int, std::string>>& rows) {
  std::ofstream f(p);
  f << "shape,config_id,rank,status,success\n";
  for (const auto& [shape, rank, outcomes] : rows)
    for (char o : outcomes)
      f << shape << "," << rank + 10 << "," << rank << "," << (o == 'u' ? "unstable" : o == '1' ? "success" : "failure")
        << "," << (o == '1' ? 1 : 0) << "\n";
}

}  // namespace

TEST(LoopCompare, TopOneAndTopThreeMeanOverShapesWithPairedIntervals) {
  const fs::path dir = gripsim::testing::processTempDir() / "loop_compare";
  fs::create_directories(dir);
  // Sum: a top1 1.0, top3 (1 + 0.5 + 0) / 3 = 0.5; b top1 0.5 (the unstable trial left out), top3 0.5.
  writeExport(dir / "sum.csv", {{"a", 1, "11"}, {"a", 2, "10"}, {"a", 3, "00"}, {"a", 4, "11"},
                                {"b", 1, "10u"}, {"b", 2, "10"}, {"b", 3, "10"}});
  // Learned: a top1 0.5, top3 0.5; b top1 1.0, top3 1.0.
  writeExport(dir / "learned.csv", {{"a", 1, "10"}, {"a", 2, "10"}, {"a", 3, "10"},
                                    {"b", 1, "11"}, {"b", 2, "11"}, {"b", 3, "11"}});
  std::ofstream(dir / "weights.json") << R"({"campaign": "probe", "validation": {"nested_loso_auc": 0.9, "sum_auc": 0.8}})";
  const std::string cmd = "/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/loop_compare.py " + (dir / "sum.csv").string() +
                          " " + (dir / "learned.csv").string() + " " + (dir / "weights.json").string() + " " +
                          (dir / "out").string() + " > " + (dir / "stdout").string();
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << cmd;
  const std::string md = slurp(dir / "out" / "summary.md");
  // Means over the two shapes: sum top1 0.75, top3 0.5; learned top1 0.75, top3 0.75.
  EXPECT_NE(md.find("| top1 | 0.750 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| top3 | 0.500 ["), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.750 [0.500, 1.000] | 0.250 ["), std::string::npos) << md;  // learned top3, difference
  EXPECT_NE(md.find("campaign 'probe'"), std::string::npos);
  EXPECT_EQ(slurp(dir / "out" / "selection.csv"),
            "shape,sum_top1,sum_top3,sum_trials,learned_top1,learned_top3,learned_trials\n"
            "a,1,0.5,8,0.5,0.5,6\nb,0.5,0.5,6,1,1,6\n");
  EXPECT_EQ(slurp(dir / "stdout"), md + "\n");
}

// A two-engine export would pool the engines' outcomes: refused, naming them.
TEST(LoopCompare, RefusesAnExportOfSeveralEngines) {
  const fs::path dir = gripsim::testing::processTempDir() / "loop_compare_engines";
  fs::create_directories(dir);
  std::ofstream(dir / "two.csv") << "shape,config_id,rank,status,success,engine\n"
                                    "a,11,1,success,1,bullet\na,11,1,failure,0,mujoco\n";
  std::ofstream(dir / "weights.json") << R"({"campaign": "probe", "validation": {}})";
  const std::string cmd = "/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/loop_compare.py " + (dir / "two.csv").string() +
                          " " + (dir / "two.csv").string() + " " + (dir / "weights.json").string() + " " +
                          (dir / "out").string() + " 2> " + (dir / "stderr").string();
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_EQ(slurp(dir / "stderr"), "loop_compare.py: " + (dir / "two.csv").string() +
                                       " holds trials of several engines (bullet, mujoco); compare one engine's trials\n");
}
