// End-to-end checks of the gripsim command line: the contract of docs/design.md §Contract as
// scripts see it.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "mesh_fixtures.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/io/weights_file.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

struct CliResult {
  int code = -1;
  std::string out, err;
};

// Runs build/gripsim with arguments (shell-quoted by the caller), capturing both streams.
CliResult runGripsim(const std::string& args) {
  const fs::path dir = gripsim::testing::processTempDir() / "cli";
  fs::create_directories(dir);
  const std::string out = (dir / "out").string(), err = (dir / "err").string();
  const std::string cmd = std::string(GRIPSIM_EXE) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}


fs::path tempDir(const std::string& name) {
  const fs::path d = gripsim::testing::processTempDir() / "cli" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void expectBadInput(const std::string& args, const std::string& source) {
  const CliResult r = runGripsim(args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
  EXPECT_EQ(r.err.find("gripsim: error: " + source), 0u) << args << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
}

}  // namespace

TEST(Cli, ShapesListsEveryBuiltinNameFirst) {
  const CliResult r = runGripsim("shapes");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<std::string> names;
  while (std::getline(lines, line)) names.push_back(line.substr(0, line.find(' ')));
  EXPECT_EQ(names, gripsim::io::builtinShapeNames());
  for (const char* required : {"duck", "bridge", "ghost", "rabbit", "spoon", "star", "nut", "calliper",
                               "shazia", "disk", "square", "triangle", "brick", "lshape"})
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
}

TEST(Cli, RankWritesTheContractFiles) {
  const fs::path dir = tempDir("rank_duck");
  const CliResult r = runGripsim("rank duck --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Rank  Config"), std::string::npos);
  std::ifstream configs(dir / "configurations.csv");
  std::string header;
  std::getline(configs, header);
  EXPECT_EQ(header.rfind("config_id,rank,grasp_id,two_finger,thumb,quality,c1,c2,c3,c4,c5,c6,s1,s2,s3,s4,g1,g2", 0), 0u)
      << header;
  std::string first;
  std::getline(configs, first);
  EXPECT_EQ(first.substr(first.find(',') + 1, 2), "1,");  // rank 1 first
  std::ifstream grasps(dir / "grasps.csv");
  std::getline(grasps, header);
  EXPECT_EQ(header.rfind("grasp_id,rank,two_finger,quality,s1,s2,s3,s4,g1,g2", 0), 0u) << header;
  std::ifstream summary(dir / "summary.json");
  std::stringstream s;
  s << summary.rdbuf();
  for (const char* key : {"\"shape\"", "\"vertices\"", "\"area_mm2\"", "\"centroid_mm\"", "\"regions\"",
                          "\"grasps\"", "\"configurations\"", "\"parameters\"", "\"best\""})
    EXPECT_NE(s.str().find(key), std::string::npos) << key;
}

// Splits a CSV line without quoted cells (configurations.csv has none).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

TEST(Cli, RankByLearnedWeightsOrdersByTheLearnedScoreAndKeepsTheSum) {
  const fs::path dir = tempDir("rank_weights");
  gripsim::LearnedWeights w;
  w.campaign = "probe";
  w.criteria[gripsim::C2] = {gripsim::Transform::Clip, 1e9, 3};  // only C2 counts: lower is better
  {
    std::ofstream f(dir / "weights.json");
    f << gripsim::io::weightsJson(w);
  }
  const CliResult r = runGripsim("rank duck --weights " + (dir / "weights.json").string() + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Rank  Config   Value  Learned"), std::string::npos);
  std::ifstream configs(dir / "configurations.csv");
  std::string line;
  std::getline(configs, line);
  const auto header = cells(line);
  ASSERT_EQ(header.back(), "learned_score");
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  int expected_rank = 1;
  double last_c2 = -1, last_score = 2;
  while (std::getline(configs, line)) {
    const auto row = cells(line);
    EXPECT_EQ(std::stoi(row[col("rank")]), expected_rank++);
    const double c2 = std::stod(row[col("c2")]), score = std::stod(row[col("learned_score")]);
    EXPECT_GE(c2, last_c2 - 1e-6);
    EXPECT_LE(score, last_score);
    last_c2 = c2;
    last_score = score;
    double sum = 0;  // quality stays the thesis's sum of the ten
    for (const char* k : {"c1", "c2", "c3", "c4", "c5", "c6", "s1", "s2", "s3", "s4"}) sum += std::stod(row[col(k)]);
    EXPECT_NEAR(std::stod(row[col("quality")]), sum, 1e-5);
  }
  EXPECT_GT(expected_rank, 3);
  std::ifstream summary(dir / "summary.json");
  std::stringstream s;
  s << summary.rdbuf();
  EXPECT_NE(s.str().find("\"ranked_by\": \"learned_score\""), std::string::npos);
  // Without --weights: no learned_score column.
  ASSERT_EQ(runGripsim("rank duck --out " + dir.string()).code, 0);
  std::ifstream plain(dir / "configurations.csv");
  std::getline(plain, line);
  EXPECT_EQ(line.find("learned_score"), std::string::npos);
}

TEST(Cli, ABadWeightsFileNamesTheFileAndTheKey) {
  const fs::path dir = tempDir("bad_weights");
  std::string text = gripsim::io::weightsJson(gripsim::LearnedWeights{});
  text.replace(text.find("\"weight\": 0.0"), 13, "\"weight\": \"x\"");
  const fs::path bad = dir / "weights.json";
  {
    std::ofstream f(bad);
    f << text;
  }
  for (const char* cmd : {"rank", "simulate", "snapshot"}) {
    const CliResult r = runGripsim(std::string(cmd) + " disk --weights " + bad.string());
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_EQ(r.err, "gripsim: error: " + bad.string() + ": key 'criteria.c1.weight': must be a finite number\n") << cmd;
  }
}

TEST(Cli, EveryBuiltinShapeRanks) {
  for (const std::string& name : gripsim::io::builtinShapeNames()) {
    const CliResult r = runGripsim("rank " + name + " --top 1 --table 0");
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
    EXPECT_NE(r.out.find("Rank  Config"), std::string::npos) << name << " has no grip:\n" << r.out;
  }
}

TEST(Cli, EveryMpeg7SilhouetteRanksOrSaysNoGripExists) {
  int ranked = 0, total = 0;
  for (const auto& e : fs::directory_iterator(fs::path(GRIPSIM_TEST_DATA) / "mpeg7")) {
    if (e.path().extension() != ".png") continue;
    ++total;
    const CliResult r = runGripsim("rank " + e.path().string() + " --size-mm 150 --top 1 --table 0");
    ASSERT_EQ(r.code, 0) << e.path() << ": " << r.err;
    const bool has = r.out.find("Rank  Config") != std::string::npos;
    const bool none = r.out.find("no feasible configuration") != std::string::npos;
    EXPECT_TRUE(has || none) << e.path() << "\n" << r.out;
    ranked += has;
  }
  EXPECT_EQ(total, 32);
  EXPECT_GE(ranked, 28) << "most real silhouettes have grips";
}

// One rule for an outline the hand cannot grasp (a 400 mm square: every placement out of
// reach): the commands that report on its grips answer "none" and exit 0, the commands that
// need a grip to act on exit 2 with one line.
TEST(Cli, NoFeasibleGripIsAnAnswerForRankAnalyseDrawAndAnErrorForSimulateSnapshot) {
  const fs::path dir = tempDir("no_grip");
  const std::string big = (dir / "big.txt").string();
  std::ofstream(big) << "0 0\n400 0\n400 400\n0 400\n";
  const std::string line = "no feasible configuration: the Barrett hand cannot grasp this outline with these parameters";
  for (const std::string args : {"rank " + big, "rank " + big + " --out " + (dir / "r").string(), "analyse " + big,
                                 "analyse " + big + " --format json", "draw " + big + " --out " + (dir / "d").string()}) {
    const CliResult r = runGripsim(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    EXPECT_NE(r.out.find(line), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(r.err, "") << args;
  }
  std::stringstream summary;
  summary << std::ifstream(dir / "r" / "summary.json").rdbuf();
  EXPECT_NE(summary.str().find("\"best\": null"), std::string::npos) << summary.str();
  expectBadInput("simulate " + big, big + ": no feasible configuration to simulate");
  expectBadInput("snapshot " + big, big + ": no feasible configuration to simulate");
}

TEST(Cli, BadInputIsOneLineAndExitCodeTwo) {
  const fs::path dir = tempDir("bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  expectBadInput("rank " + (dir / "missing.txt").string(), (dir / "missing.txt").string());
  expectBadInput("rank " + write("empty.txt", ""), (dir / "empty.txt").string());
  expectBadInput("rank " + write("two.txt", "0 0\n1 1\n"), (dir / "two.txt").string());
  expectBadInput("rank " + write("word.txt", "0 0\n10 zero\n10 10\n"), (dir / "word.txt").string());
  expectBadInput("rank " + write("bowtie.txt", "0 0\n10 10\n10 0\n0 10\n"), (dir / "bowtie.txt").string());
  expectBadInput("rank " + write("nan.txt", "0 0\n10 nan\n10 10\n"), (dir / "nan.txt").string());
  expectBadInput("rank " + dir.string(), dir.string());
  expectBadInput("rank " + write("junk.png", "not a png at all"), (dir / "junk.png").string());
  expectBadInput("rank duck --mu -1", "--mu: must be in (0, 5], got -1");
  expectBadInput("rank duck --weight 0", "--weight: must be in (0, 100], got 0");
  expectBadInput("rank", "command line");
  expectBadInput("rank duck --no-such-option", "command line");
  expectBadInput("frobnicate", "command line");
  // An image needs a scale.
  const std::string png = (fs::path(GRIPSIM_TEST_DATA) / "mpeg7" / "apple-1.png").string();
  expectBadInput("rank " + png, png);
  // A selection parameter out of range is named by the flag it came from.
  expectBadInput("rank duck --mu 7", "--mu: must be in (0, 5], got 7");
  expectBadInput("rank duck --min-region-mm 0", "--min-region-mm: must be a positive number");
  expectBadInput("simulate duck --select-mu 7", "--select-mu: must be in (0, 5], got 7");
  // An unwritable output directory is named.
  expectBadInput("rank duck --out /proc/gripsim_nope", "/proc/gripsim_nope");
}

// --engine and --physics KEY=VALUE (the shared physics options of docs/design.md §Contract): the
// engine is in the JSON beside the key and among the settings; a key set by --physics overrides its flag.
TEST(Cli, SimulateTakesTheEngineAndAnyPhysicsKey) {
  const CliResult plain = runGripsim("simulate square --json --physics hold_s=0.1 --physics disturbance=false");
  ASSERT_EQ(plain.code, 0) << plain.err;
  EXPECT_NE(plain.out.find("\"engine\":\"bullet\""), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("\"hold_s\":0.1,"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("\"disturbance\":false"), std::string::npos) << plain.out;
  EXPECT_NE(plain.out.find("\"resisted_force_n\":null"), std::string::npos) << plain.out;  // the phase was off
  // Bullet is the default, however it is said.
  for (const char* same : {"--engine bullet --physics hold_s=0.1 --physics disturbance=false",
                           "--hold-s 3 --no-disturbance --physics hold_s=0.1 --physics engine=bullet"})
    EXPECT_EQ(runGripsim(std::string("simulate square --json ") + same).out, plain.out) << same;
  const CliResult longer = runGripsim("simulate square --json --physics hold_s=0.3 --physics disturbance=false");
  EXPECT_NE(longer.out.find("\"hold_s\":0.3,"), std::string::npos) << longer.out;
  EXPECT_NE(longer.out, plain.out);

  for (const char* cmd : {"simulate", "snapshot"}) {
    const std::string c = std::string(cmd) + " square ";
    expectBadInput(c + "--engine ode", "--engine: unknown engine 'ode' (expected bullet or mujoco)");
    expectBadInput(c + "--physics engine=ode", "--physics: engine: expected bullet or mujoco, got 'ode'");
    expectBadInput(c + "--physics warp_drive=9", "--physics: unknown key 'warp_drive'");
    expectBadInput(c + "--physics hold_s", "--physics: expected KEY=VALUE, got 'hold_s'");
    expectBadInput(c + "--physics hold_s=long", "--physics: hold_s: expected a number");
    expectBadInput(c + "--physics hold_s=-1", "physics: hold_s must be in [0, 60]");
    expectBadInput(c + "--time-step-ms 50", "--time-step-ms: must be in (0, 10] ms, got 50");
    expectBadInput(c + "--time-step-ms 0", "--time-step-ms: must be in (0, 10] ms, got 0");
    expectBadInput(c + "--solver-iterations 0", "--solver-iterations: must be in [1, 1000], got 0");
  }
  expectBadInput("snapshot square --pos-error-mm -1", "--pos-error-mm: must be in [0, 100] mm, got -1");
  expectBadInput("snapshot square --yaw-error-deg 91", "--yaw-error-deg: must be in [0, 90] deg, got 91");
  expectBadInput("simulate square --mu 10", "--mu: must be in (0, 10), got 10");
}

TEST(Cli, MeshInMetresYUpRanksLikeTheMillimetreMesh) {
  const fs::path dir = tempDir("mesh");
  gripsim::testing::writePrismInMmAndMetres(dir);
  const std::string mm_path = (dir / "mm.obj").string(), m_path = (dir / "m.obj").string();
  const CliResult a = runGripsim("rank " + mm_path + " --top 5 --table 0");
  const CliResult b = runGripsim("rank " + m_path + " --mesh-unit m --up y --top 5 --table 0");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  auto body = [](const std::string& out) { return out.substr(out.find('\n')); };  // past the name
  EXPECT_EQ(body(a.out), body(b.out));
  const CliResult bad = runGripsim("rank " + m_path + " --up y");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err, "gripsim: error: " + m_path +
                         ": the object would be 0.11 mm across: absurd scale (expected 1 to 5000 mm); "
                         "pass --mesh-unit m\n");
  expectBadInput("rank " + m_path + " --mesh-unit ft", "command line");
  expectBadInput("rank " + m_path + " --mesh-unit mm --up y", m_path);
}

TEST(Cli, HelpAndVersionExitZero) {
  for (const char* a : {"--help", "rank --help", "shapes --help", "--version"}) {
    const CliResult r = runGripsim(a);
    EXPECT_EQ(r.code, 0) << a;
    EXPECT_FALSE(r.out.empty()) << a;
  }
  // The version is CMake's project(VERSION), not a literal of its own.
  EXPECT_EQ(runGripsim("--version").out, "gripsim " GRIPSIM_PROJECT_VERSION "\n");
}
