// tools/gallery.py: the report's gallery drawn and rendered by a stand-in for gripsim draw and
// gripsim snapshot that records what it is asked (the real report runs before and after it), so
// that the flags a listed grip and its trial need are checked without physics.
#include <gtest/gtest.h>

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
// `draw` writes DIR/config<ID>.png; `snapshot` writes an image and prints the outcome
// FAKE_OUTCOME_<config> says.
const char* kFakeGripsim = R"py(#!/usr/bin/python3
import os, sys
args = sys.argv[1:]
with open(os.environ["FAKE_LOG"], "a") as f:
    f.write("\t".join(args) + "\n")
if args[0] == "report":
    os.execv(os.environ["REAL_GRIPSIM"], [os.environ["REAL_GRIPSIM"]] + args)
out = args[args.index("--out") + 1]
os.makedirs(out, exist_ok=True)
config = args[args.index("--config") + 1]
if args[0] == "draw":
    with open(os.path.join(out, "config" + config + ".png"), "w") as f:
        f.write("drawing " + args[1])
    sys.exit(0)
with open(os.path.join(out, "stem_config" + config + "_end.png"), "w") as f:
    f.write("snapshot " + args[1])
print("stem config " + config + " (rank 1): " + os.environ["FAKE_OUTCOME_" + config])
print("wrote " + out + "/stem_config" + config + "_end.png (end at 1.00 s, object's lowest point " + config + "2 mm above the table)")
)py";

// duck: config 4 (rank 1 by the sum, clean in one of two trials) and config 7 (rank 3, clean in
// both: the most successful); part.png: config 2 alone, dropped (rank 1 and most successful).
std::string galleryStore(const fs::path& dir, const fs::path& shapes) {
  std::ofstream(shapes / "part.png") << "not read";
  const Campaign c = parseCampaign("shapes: [duck, {file: part.png, mm_per_px: 0.5}]\nselection: {mu: 0.5}\n"
                                   "physics: {hold_s: 0.25}\n",
                                   (shapes / "c.yaml").string(), shapes.string());
  const std::string db = (dir / "gallery.db").string();
  CampaignStore store(db, makeStoreMeta(c, "gripsim test", 1, 1));
  struct Row {
    const char* shape;
    int config, rank, condition;
    double quality;
    bool clean;
  };
  const Row rows[] = {{"duck", 4, 1, 0, 1.0, false}, {"duck", 4, 1, 1, 1.0, true}, {"duck", 7, 3, 0, 2.0, true},
                      {"duck", 7, 3, 1, 2.0, true},  {"part.png", 2, 1, 0, 1.5, false}};
  std::vector<TrialRecord> records;
  for (const Row& row : rows) {
    TrialRecord r;
    r.trial.key = {row.shape, row.config, row.condition, 0, EngineKind::Bullet};
    r.trial.rank = row.rank;
    r.trial.quality = row.quality;
    r.trial.criteria[C1] = row.quality;
    r.trial.conditions = {0.3 + row.condition, 2, 2, 1.5, static_cast<std::uint64_t>(77 + row.condition)};
    r.result.outcome = row.clean ? TrialOutcome::Clean : TrialOutcome::Dropped;
    r.result.status = row.clean ? TrialStatus::Success : TrialStatus::Failure;
    r.result.success = row.clean;
    records.push_back(r);
  }
  store.insert(records);
  return db;
}

}  // namespace

TEST(Gallery, DrawsAndRendersEachListedGripWithItsFlagsAndRewritesThePage) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built";
  const fs::path dir = gripsim::testing::processTempDir() / "gallery";
  fs::remove_all(dir);
  fs::create_directories(dir / "shapes");
  const std::string db = galleryStore(dir, dir / "shapes"), report = (dir / "report").string();
  ASSERT_EQ(run(exe + " report " + db + " --out " + report + " --no-plots -q --bootstrap 10"), 0);
  EXPECT_NE(slurp(fs::path(report) / "index.html").find("Pictures not drawn yet"), std::string::npos);
  const fs::path fake = dir / "fake-gripsim";
  std::ofstream(fake) << kFakeGripsim;
  fs::permissions(fake, fs::perms::owner_all);
  const std::string env = "FAKE_LOG=" + (dir / "log").string() + " REAL_GRIPSIM=" + exe +
                          " FAKE_OUTCOME_4=clean FAKE_OUTCOME_7=clean ";
  const std::string script = "/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/gallery.py " + db + " " + report +
                             " --gripsim " + fake.string() + " --size 64x48 --shapes-dir " + (dir / "shapes").string() +
                             " -- --no-plots --bootstrap 10";
  const std::string err = (dir / "stderr").string();
  EXPECT_EQ(run(env + "FAKE_OUTCOME_2=dropped " + script + " > /dev/null 2>" + err), 0) << slurp(err);
  for (const char* f : {"duck_config4_drawing.png", "duck_config4_end.png", "duck_config7_drawing.png",
                        "duck_config7_end.png", "part_png_config2_drawing.png", "part_png_config2_end.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::path(report) / "gallery" / f)) << f;
  const std::string part = (dir / "shapes" / "part.png").string();  // found in --shapes-dir
  EXPECT_EQ(slurp(fs::path(report) / "gallery" / "part_png_config2_end.png"), "snapshot " + part);
  std::vector<std::string> calls;
  {
    std::istringstream in(slurp(dir / "log"));
    for (std::string line; std::getline(in, line);) calls.push_back("\t" + line + "\t");
  }
  ASSERT_EQ(calls.size(), 7u);  // draw and snapshot of three grips, then the report
  // duck's rank-1 grip first: drawn with the campaign's selection, its clean trial (condition 1) rendered.
  for (const char* flag : {"\tdraw\tduck\t", "\t--config\t4\t", "\t--mu\t0.5\t", "\t--pos-error-mm\t2\t"})
    EXPECT_NE(calls[0].find(flag), std::string::npos) << flag << " in " << calls[0];
  EXPECT_EQ(calls[0].find("--physics"), std::string::npos) << calls[0];
  for (const char* flag : {"\tsnapshot\tduck\t", "\t--config\t4\t", "\t--engine\tbullet\t", "\t--mu\t1.3\t",
                           "\t--seed\t78\t", "\t--moments\tend\t", "\t--camera\tside\t", "\t--select-mu\t0.5\t",
                           "\t--physics\thold_s=0.25\t", "\t--size\t64x48\t"})
    EXPECT_NE(calls[1].find(flag), std::string::npos) << flag << " in " << calls[1];
  EXPECT_NE(calls[2].find("\t--config\t7\t"), std::string::npos) << calls[2];
  for (const std::string flag : {"\tdraw\t" + part + "\t", std::string("\t--mm-per-px\t0.5\t")})
    EXPECT_NE(calls[4].find(flag), std::string::npos) << flag << " in " << calls[4];
  EXPECT_NE(calls[5].find("\t--seed\t77\t"), std::string::npos) << calls[5];  // its one, dropped, trial
  EXPECT_EQ(calls[6].rfind("\treport\t" + db + "\t--out\t" + report + "\t-q\t--no-plots\t--bootstrap\t10\t", 0), 0u)
      << calls[6];
  const std::string page = slurp(fs::path(report) / "index.html");
  EXPECT_NE(page.find("<img src=\"gallery/duck_config7_end.png\""), std::string::npos);
  EXPECT_NE(page.find("duck, most successful: config 7 (rank 3, quality 2.00), clean in 2 of 2 trials"),
            std::string::npos);
  // The object's height snapshot printed, beside the image and in its caption.
  EXPECT_EQ(slurp(fs::path(report) / "gallery" / "duck_config7_end.txt"),
            "at the end the object's lowest point is 72 mm above the table\n");
  EXPECT_NE(page.find(", dropped; at the end the object's lowest point is 22 mm above the table</figcaption>"),
            std::string::npos)
      << page;
  EXPECT_EQ(page.find("Pictures not drawn yet"), std::string::npos);

  // A rendered trial that ends otherwise than the stored one is named, and the exit says so.
  fs::remove(dir / "log");
  EXPECT_EQ(run(env + "FAKE_OUTCOME_2=clean " + script + " > /dev/null 2>" + err), 1);
  EXPECT_EQ(slurp(err), "gallery.py: part.png config 2: the rendered trial ended clean, the store says dropped\n");
  // No report in the folder: one line, exit 2.
  EXPECT_EQ(run("/usr/bin/python3 " GRIPSIM_SOURCE_DIR "/tools/gallery.py " + db + " " + (dir / "none").string() +
                " 2>" + err),
            2);
  EXPECT_NE(slurp(err).find("gallery.csv: missing"), std::string::npos) << slurp(err);
}
