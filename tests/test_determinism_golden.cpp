// Determinism golden hash (docs/design.md §Determinism): a fixed small campaign of real physics
// trials, run with --jobs 1, 2, 3 and 5 (fewer and more threads than trials per shape, and
// than cores) by the gripsim executable; every export must be byte-identical and hash to the
// committed tests/data/golden/golden.fnv1a64.
// After a deliberate change of the physics or the ranking:
//   GRIPSIM_UPDATE_GOLDEN=1 <build>/tests/test_determinism_golden
// rewrites the hash file (commit it, saying why). Last regenerated after the wrench LP took the
// pads' torsional friction about each contact's normal, and solved each LP a second way only
// when the first found no positive optimum (which moved its figures in their sixth digit): only
// wrench_force_n, wrench_torque_nmm, wrench_weakest_deg and wrench_force_ratio changed. Before
// that, after its drive bounds changed (each motor pushing its closing torque, a ratchet holding
// more only on its catch or under a load into its finger): the same four. Before that, after
// the contact solve's
// change (articulated warm starting, the implicit friction cone, soft pads, the judge window,
// the drive-load jam rule), the wrench space's columns (wrench_force_n ... wrench_note) and the
// prism simulated (object_height_mm, object_mass_kg). Before that: the export's last column
// engine (bullet for every trial); before that the rounded finger pads move the fingertip
// contacts (same configurations, new
// trial measures).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "process_util.hpp"
#include "temp_dir.hpp"
#include "file_util.hpp"

namespace fs = std::filesystem;
using gripsim::testing::runProcess;

namespace {

const std::string kDir = std::string(GRIPSIM_TEST_DATA) + "/golden";

// 64-bit FNV-1a: tiny, no dependency, plenty for telling two CSVs apart.
std::string fnv1a64(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// Runs the golden campaign with `jobs` threads into a fresh database; returns the CSV.
std::string exportWithJobs(const std::string& exe, const fs::path& dir, int jobs) {
  const fs::path db = dir / ("golden_j" + std::to_string(jobs) + ".db");
  const fs::path csv = dir / ("golden_j" + std::to_string(jobs) + ".csv");
  gripsim::testing::ProcessOptions po;
  po.timeout_s = 600;
  auto r = runProcess({exe, "campaign", kDir + "/golden.yaml", "--jobs", std::to_string(jobs), "--db", db.string(), "-q"}, po);
  EXPECT_TRUE(r.exited && r.code == 0) << "campaign --jobs " << jobs << ": " << r.err;
  r = runProcess({exe, "export", db.string(), "--csv", csv.string()}, po);
  EXPECT_TRUE(r.exited && r.code == 0) << r.err;
  return slurp(csv);
}

}  // namespace

TEST(DeterminismGolden, SameCsvHashForEveryJobCountAndTheCommittedHash) {
  const std::string exe = GRIPSIM_EXE;
  if (exe.empty()) GTEST_SKIP() << "gripsim executable not built (core-only build)";
  // Only the campaign command's absence skips: everything else is a failure.
  const auto help = runProcess({exe, "campaign", "--help"});
  if (!(help.exited && help.code == 0)) GTEST_SKIP() << "this gripsim has no campaign command";

  const fs::path dir = gripsim::testing::processTempDir() / "golden";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string one = exportWithJobs(exe, dir, 1);
  ASSERT_FALSE(one.empty());
  EXPECT_GT(std::count(one.begin(), one.end(), '\n'), 10) << "the golden campaign should have a dozen trials or more";
  for (const int jobs : {2, 3, 5})
    EXPECT_EQ(exportWithJobs(exe, dir, jobs), one) << "--jobs 1 and --jobs " << jobs << " exports differ";
  const std::string hash = fnv1a64(one);
  std::cout << "golden campaign: " << std::count(one.begin(), one.end(), '\n') - 1
            << " trials, --jobs 1, 2, 3 and 5 identical, CSV hash " << hash << "\n";

  const fs::path hash_file = fs::path(kDir) / "golden.fnv1a64";
  if (std::getenv("GRIPSIM_UPDATE_GOLDEN")) {
    std::ofstream(hash_file) << hash << "\n";
    std::ofstream(fs::path(kDir) / "golden.csv", std::ios::binary) << one;  // to diff against next time
    std::cout << "wrote " << hash_file << "\n";
  } else {
    std::string want = slurp(hash_file);
    while (!want.empty() && (want.back() == '\n' || want.back() == '\r')) want.pop_back();
    ASSERT_FALSE(want.empty()) << hash_file << " is missing";
    EXPECT_EQ(hash, want) << "the golden campaign's results changed (diff " << (dir / "golden_j1.csv") << " against "
                          << (fs::path(kDir) / "golden.csv")
                          << "); if the change is deliberate, regenerate with GRIPSIM_UPDATE_GOLDEN=1";
    if (hash == want) fs::remove_all(dir);
  }
}
