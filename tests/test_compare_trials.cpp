// tools/compare_trials.py (make demo's check of its campaign against the committed reference)
// on tiny exports: the engine is part of the key, and an export written before the engine
// column holds Bullet trials.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = gripsim::testing::processTempDir() / "compare_trials";
    fs::create_directories(p);
    return p;
  }();
  return d;
}

fs::path write(const std::string& name, const std::string& text) {
  std::ofstream(dir() / name) << text;
  return dir() / name;
}

struct Compared {
  int code = -1;
  std::string out;
};

Compared compare(const fs::path& fresh, const fs::path& reference) {
  const fs::path out = dir() / "stdout";
  const std::string cmd = "/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/compare_trials.py " + fresh.string() + " " +
                          reference.string() + " > " + out.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

// The reference of before engines, and the same trials exported today.
const char* kOld = "shape,config_id,condition_index,repeat_index,mu,outcome\n"
                   "duck,3,0,0,0.3,clean\nduck,3,1,0,0.8,held\n";
const char* kNew = "shape,config_id,condition_index,repeat_index,mu,outcome,engine\n"
                   "duck,3,0,0,0.3,clean,bullet\nduck,3,1,0,0.8,held,bullet\n";

}  // namespace

TEST(CompareTrials, AnExportFromBeforeEnginesHoldsBulletTrials) {
  const fs::path old_ref = write("old.csv", kOld), fresh = write("new.csv", kNew);
  Compared c = compare(fresh, old_ref);
  EXPECT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(c.out.rfind("compare: 2 of 2 trials of " + fresh.string() + " identical to " + old_ref.string() +
                            " (0 differ, 0 not in it)\n",
                        0),
            0u)
      << c.out;
  EXPECT_EQ(compare(old_ref, fresh).code, 0);
  EXPECT_EQ(compare(fresh, fresh).code, 0);
}

TEST(CompareTrials, TheEngineIsPartOfTheKey) {
  const fs::path old_ref = write("old2.csv", kOld);
  // A MuJoCo trial is not the reference's Bullet trial of the same key.
  const fs::path mujoco = write("mujoco.csv", std::string(kNew) + "duck,3,0,0,0.3,dropped,mujoco\n");
  Compared c = compare(mujoco, old_ref);
  EXPECT_EQ(c.code, 1);
  EXPECT_NE(c.out.find("2 of 3 trials"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("(0 differ, 1 not in it)"), std::string::npos) << c.out;
  // A measure that differs is named with the key.
  const fs::path differs = write("differs.csv", "shape,config_id,condition_index,repeat_index,mu,outcome,engine\n"
                                                "duck,3,0,0,0.3,dropped,bullet\n");
  c = compare(differs, old_ref);
  EXPECT_EQ(c.code, 1);
  EXPECT_NE(c.out.find("differs: duck/3/0/0/bullet: outcome"), std::string::npos) << c.out;
}
