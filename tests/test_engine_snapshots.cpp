// tools/engine_snapshots.py: each engine's end state of the report's listed disagreements,
// rendered by a stand-in for gripsim snapshot that records what it is asked (the real report
// runs before and after it), so that the flags a stored trial needs are checked without physics.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "gripsim/campaign/campaign_store.hpp"
#include "temp_dir.hpp"
#include "file_util.hpp"

using namespace gripsim;
using namespace gripsim::campaign;
using physics::EngineKind;
using physics::TrialOutcome;
using physics::TrialStatus;
namespace fs = std::filesystem;

namespace {

// Records its arguments (one line each call, tab-separated); `report` goes to the real gripsim;
// `snapshot` writes an image and prints the outcome FAKE_OUTCOME_<shape>_<engine> says.
const char* kFakeGripsim = R"(#!/usr/bin/python3
import os, sys
args = sys.argv[1:]
with open(os.environ["FAKE_LOG"], "a") as f:
    f.write("\t".join(args) + "\n")
if args[0] == "report":
    os.execv(os.environ["REAL_GRIPSIM"], [os.environ["REAL_GRIPSIM"]] + args)
out = args[args.index("--out") + 1]
os.makedirs(out, exist_ok=True)
shape, config, engine = args[1], args[args.index("--config") + 1], args[args.index("--engine") + 1]
with open(os.path.join(out, "stem_config" + config + "_end.png"), "w") as f:
    f.write(shape + " " + engine)
key = "FAKE_OUTCOME_" + "".join(c if c.isalnum() else "_" for c in shape) + "_" + engine
print("stem config " + config + " (rank 1): " + os.environ[key])
)";

// Two trials, each run by both engines: duck (engines agree) and an image (they do not).
std::string twoEngineStore(const fs::path& dir) {
  std::ofstream(dir / "part.png") << "not read";
  const Campaign c = parseCampaign("shapes: [duck, {file: part.png, mm_per_px: 0.5}]\nselection: {mu: 0.5}\n"
                                   "physics: {hold_s: 0.25, base_mass_kg: 0.2}\nengines: [bullet, mujoco]\n",
                                   (dir / "c.yaml").string(), dir.string());
  const std::string db = (dir / "two.db").string();
  CampaignStore store(db, makeStoreMeta(c, "gripsim test", 1, 1));
  std::vector<TrialRecord> records;
  for (const std::string shape : {"duck", "part.png"})
    for (const EngineKind e : {EngineKind::Bullet, EngineKind::Mujoco}) {
      TrialRecord r;
      r.trial.key = {shape, 4, 1, 0, e};
      r.trial.rank = 2;
      r.trial.criteria[C1] = shape == "duck" ? 0.1 : 0.3;
      r.trial.quality = r.trial.criteria[C1];
      r.trial.conditions = {0.3, 2, 2, 1.5, 77};
      const bool clean = shape == "duck" || e == EngineKind::Mujoco;
      r.result.outcome = clean ? TrialOutcome::Clean : TrialOutcome::Dropped;
      r.result.status = clean ? TrialStatus::Success : TrialStatus::Failure;
      r.result.success = clean;
      records.push_back(r);
    }
  store.insert(records);
  return db;
}

}  // namespace

TEST(EngineSnapshots, RendersEachEnginesEndStateWithTheStoredTrialsFlagsAndRewritesThePage) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const fs::path dir = gripsim::testing::processTempDir() / "engine_snapshots";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string db = twoEngineStore(dir), report = (dir / "report").string();
  ASSERT_EQ(run(exe + " report " + db + " --out " + report + " --no-plots -q --bootstrap 10"), 0);
  const fs::path fake = dir / "fake-gripsim";
  std::ofstream(fake) << kFakeGripsim;
  fs::permissions(fake, fs::perms::owner_all);
  const std::string env = "FAKE_LOG=" + (dir / "log").string() + " REAL_GRIPSIM=" + exe +
                          " FAKE_OUTCOME_duck_bullet=clean FAKE_OUTCOME_duck_mujoco=clean"
                          " FAKE_OUTCOME_part_png_mujoco=clean ";
  const std::string script = "/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/engine_snapshots.py " + db + " " + report +
                             " --gripsim " + fake.string() + " --size 64x48 -- --no-plots --bootstrap 10";
  const std::string err = (dir / "stderr").string();
  EXPECT_EQ(run(env + "FAKE_OUTCOME_part_png_bullet=dropped " + script + " > /dev/null 2>" + err), 0) << slurp(err);
  // Every listed trial on each engine, in its file.
  for (const char* f : {"duck_config4_c1_r0_bullet.png", "duck_config4_c1_r0_mujoco.png",
                        "part_png_config4_c1_r0_bullet.png", "part_png_config4_c1_r0_mujoco.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(report) / "engine_snapshots" / f)) << f;
  EXPECT_EQ(slurp(fs::path(report) / "engine_snapshots" / "part_png_config4_c1_r0_mujoco.png"), "part.png mujoco");
  // What snapshot was asked: the trial's conditions, seed and engine, the campaign's selection
  // and physics (not its engines: each run has its own), the image's scale; then the report again.
  std::vector<std::string> calls;
  {
    std::istringstream in(slurp(dir / "log"));
    for (std::string line; std::getline(in, line);) calls.push_back("\t" + line + "\t");
  }
  ASSERT_EQ(calls.size(), 5u);
  const std::string& part_mujoco = calls[1];  // listed first: two labels apart
  for (const char* flag : {"\tsnapshot\tpart.png\t", "\t--config\t4\t", "\t--engine\tmujoco\t", "\t--mu\t0.3\t",
                           "\t--weight\t2\t", "\t--pos-error-mm\t2\t", "\t--yaw-error-deg\t1.5\t", "\t--seed\t77\t",
                           "\t--moments\tend\t", "\t--camera\tside\t", "\t--select-mu\t0.5\t", "\t--select-pos-error-mm\t2\t",
                           "\t--physics\thold_s=0.25\t", "\t--physics\tbase_mass_kg=0.2\t",
                           "\t--physics\tsolver_iterations=50\t", "\t--mm-per-px\t0.5\t", "\t--size\t64x48\t"})
    EXPECT_NE(part_mujoco.find(flag), std::string::npos) << flag << " in " << part_mujoco;
  EXPECT_EQ(part_mujoco.find("engine="), std::string::npos) << part_mujoco;
  EXPECT_EQ(part_mujoco.find("hand_urdf"), std::string::npos) << part_mujoco;
  EXPECT_NE(calls[0].find("\t--engine\tbullet\t"), std::string::npos) << calls[0];
  EXPECT_EQ(calls[2].find("--mm-per-px"), std::string::npos) << calls[2];  // duck: a built-in
  EXPECT_EQ(calls[4].rfind("\treport\t" + db + "\t--out\t" + report + "\t-q\t--no-plots\t--bootstrap\t10\t", 0), 0u)
      << calls[4];
  const std::string page = slurp(fs::path(report) / "index.html");
  EXPECT_NE(page.find("<img src=\"engine_snapshots/part_png_config4_c1_r0_bullet.png\""), std::string::npos);

  // A rendered trial that ends otherwise than the stored one is named, and the exit says so.
  fs::remove(dir / "log");
  EXPECT_EQ(run(env + "FAKE_OUTCOME_part_png_bullet=clean " + script + " > /dev/null 2>" + err), 1);
  EXPECT_EQ(slurp(err), "engine_snapshots.py: part.png config 4 condition 1 repeat 0 on bullet: the rendered trial "
                        "ended clean, the store says dropped\n");
  // No report of both engines in the folder: one line, exit 2.
  EXPECT_EQ(run("/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/engine_snapshots.py " + db + " " + (dir / "none").string() +
                " 2>" + err),
            2);
  EXPECT_NE(slurp(err).find("engines_disagreements.csv: missing"), std::string::npos) << slurp(err);
}
