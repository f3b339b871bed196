// Non-finite watchdog (docs/design.md §Outcome): a NaN injected into a trial's state ends that
// trial as `unstable` with the phase and step it was caught at, never as a success, a failure or
// a crash, and the campaign goes on with the other trials. The NaN enters mid-trial through
// TrialFaults (the object's velocity after a chosen step, in every phase) and at the start
// through the configuration's palm pose and spread, which become the hand's initial state.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include "campaign_fakes.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "gripsim/campaign/campaign_runner.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/physics/trial.hpp"

using namespace gripsim;
using namespace gripsim::physics;
using namespace gripsim::campaign;

namespace {

// The CSV rows of an export, split into fields (no quoted commas in the columns read here).
std::vector<std::vector<std::string>> rowsOf(const std::string& db) {
  std::ostringstream out;
  exportCsv(db, out);
  std::istringstream in(out.str());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    rows.push_back(f);
  }
  return rows;
}

int column(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

}  // namespace

TEST(TrialWatchdog, NaNInjectedInAnyPhaseEndsTheTrialAsUnstableAtThatStep) {
  const Campaign c = parseCampaign("shapes: [disk]\nconfigurations: {top: 1}\nphysics: {hold_s: 0.3}\n", "w.yaml", ".");
  const Plan plan = buildPlan(c, rankCampaignShapes(c, 1), false);
  ASSERT_FALSE(plan.trials.empty());
  const auto& rk = plan.rankings[0];
  const Configuration& config = rk.configs[static_cast<size_t>(plan.trials[0].key.config_id)].config;
  const TrialResult clean = runTrial(rk.contour, config, plan.trials[0].conditions, c.physics);
  ASSERT_NE(clean.status, TrialStatus::Unstable) << clean.unstable_reason;
  ASSERT_GT(clean.steps, 100);
  // Steps spread over the whole trial: the first, the last and one in every fortieth of it
  // (the approach is a twentieth of the trial).
  std::vector<long> at = {1, clean.steps};
  for (int k = 1; k < 40; ++k) at.push_back(clean.steps * k / 40);
  std::set<std::string> phases;
  for (const long step : at) {
    TrialFaults faults;
    faults.nan_object_velocity_at_step = step;
    const TrialResult r = runTrial(rk.contour, config, plan.trials[0].conditions, c.physics, {}, faults);
    EXPECT_EQ(r.status, TrialStatus::Unstable) << "NaN after step " << step << ": " << statusName(r.status);
    EXPECT_FALSE(r.success);
    EXPECT_EQ(r.steps, step) << "the trial should end at the step the NaN appeared";
    const std::string tail = " at step " + std::to_string(step);
    ASSERT_GE(r.unstable_reason.size(), tail.size());
    EXPECT_EQ(r.unstable_reason.substr(r.unstable_reason.size() - tail.size()), tail) << r.unstable_reason;
    const auto during = r.unstable_reason.find(" during ");
    ASSERT_NE(during, std::string::npos) << r.unstable_reason;
    phases.insert(r.unstable_reason.substr(during + 8, r.unstable_reason.size() - tail.size() - during - 8));
  }
  // The injections fell in every stepped phase of the protocol.
  EXPECT_EQ(phases, (std::set<std::string>{"settle", "approach", "close", "lift", "hold", "shake", "disturb"}));
}

TEST(TrialWatchdog, NonFiniteInitialStateEndsTheTrialAsUnstableWithItsStep) {
  const Campaign c = parseCampaign("shapes: [disk]\nconfigurations: {top: 1}\nphysics: {hold_s: 0.1}\n", "w.yaml", ".");
  const Plan plan = buildPlan(c, rankCampaignShapes(c, 1), false);
  ASSERT_FALSE(plan.trials.empty());
  const auto& rk = plan.rankings[0];
  const Configuration good = rk.configs[static_cast<size_t>(plan.trials[0].key.config_id)].config;
  for (int which = 0; which < 4; ++which) {
    Configuration bad = good;
    if (which == 0) bad.palm.centre_mm.x() = kNaN;
    if (which == 1) bad.palm.yaw_rad = kNaN;
    if (which == 2) bad.spread_rad = kNaN;
    if (which == 3) bad.palm.centre_mm.y() = std::numeric_limits<double>::infinity();
    const TrialResult r = runTrial(rk.contour, bad, plan.trials[0].conditions, c.physics);
    EXPECT_EQ(r.status, TrialStatus::Unstable) << "injection " << which << ": " << statusName(r.status);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.unstable_reason.find("step"), std::string::npos) << "injection " << which << ": '" << r.unstable_reason
                                                                  << "' does not say the step";
  }
}

TEST(TrialWatchdog, TheCampaignGoesOnAfterAnUnstableTrial) {
  const Campaign c =
      parseCampaign("shapes: [disk, square]\nconfigurations: {top: 2}\nphysics: {hold_s: 0.1}\n", "w.yaml", ".");
  const Plan plan = buildPlan(c, rankCampaignShapes(c, 1), false);
  ASSERT_GE(plan.trials.size(), 4u);
  const TrialKey poisoned = plan.trials[1].key;
  const std::uint64_t poisoned_seed = plan.trials[1].conditions.seed;
  // The real trial, with a NaN velocity mid-trial for one trial of the plan (recognised by its seed).
  auto trial = [poisoned_seed](const Contour& contour, const Configuration& config, const TrialConditions& cond,
                               const PhysicsSettings& physics) {
    TrialFaults faults;
    if (cond.seed == poisoned_seed) faults.nan_object_velocity_at_step = 150;  // while closing: every trial gets there
    return runTrial(contour, config, cond, physics, {}, faults);
  };
  const auto db = gripsim::campaign::testing::tempPath("watchdog.db").string();
  CampaignStore store(db, makeStoreMeta(c, "gripsim test", 1, 1));
  RunOptions o;
  o.jobs = 2;
  const RunSummary s = runCampaign(c, plan, store, trial, o);
  EXPECT_FALSE(s.interrupted);
  EXPECT_EQ(s.run, static_cast<long>(plan.trials.size())) << "every trial ran, the poisoned one included";
  EXPECT_EQ(s.unstable, 1);
  EXPECT_EQ(s.errors, 0);
  EXPECT_EQ(s.success + s.failure, static_cast<long>(plan.trials.size()) - 1);
  const auto rows = rowsOf(db);
  ASSERT_EQ(rows.size(), plan.trials.size() + 1);
  const int shape = column(rows[0], "shape"), cfg = column(rows[0], "config_id"), status = column(rows[0], "status");
  // Read from the end (quoted commas before it): unstable_reason, the engine, then the prism
  // simulated, last.
  ASSERT_GE(rows[0].size(), 4u);
  const std::size_t reason = rows[0].size() - 4;
  EXPECT_EQ(rows[0].back(), "object_mass_kg");
  EXPECT_EQ(rows[0][rows[0].size() - 3], "engine");
  EXPECT_EQ(rows[0][reason], "unstable_reason");
  int unstable_rows = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    const bool is_poisoned = rows[i][static_cast<size_t>(shape)] == poisoned.shape &&
                             rows[i][static_cast<size_t>(cfg)] == std::to_string(poisoned.config_id);
    if (rows[i][static_cast<size_t>(status)] == "unstable") {
      ++unstable_rows;
      EXPECT_TRUE(is_poisoned);
      EXPECT_NE(rows[i][reason].find("at step 150"), std::string::npos) << rows[i][reason];
    } else {
      EXPECT_FALSE(is_poisoned);
    }
  }
  EXPECT_EQ(unstable_rows, 1);
  EXPECT_EQ(integrityCheck(db), "ok");
}
