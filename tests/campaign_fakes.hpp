// Shared by the campaign tests: hand-made rankings (no selection pipeline needed) and a
// cheap deterministic fake of physics::runTrial, so that the store, scheduler, resume and shards are
// tested without physics.
#pragma once


#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "gripsim/campaign/campaign.hpp"
#include "gripsim/campaign/campaign_runner.hpp"
#include "gripsim/campaign/campaign_store.hpp"
#include "temp_dir.hpp"

namespace gripsim::campaign::testing {

inline std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A ranking of `n` configurations whose rank order is a fixed permutation of the ids.
inline Ranking fakeRanking(const std::string& name, int n) {
  Ranking r;
  r.contour.name = name;
  r.grasps.resize(static_cast<std::size_t>(n));
  for (int g = 0; g < n; ++g) r.grasps[static_cast<std::size_t>(g)].quality = 1.0 + 0.25 * g;
  r.configs.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) r.config_order.push_back((i * 7 + 3) % n);  // n not a multiple of 7
  for (int pos = 0; pos < n; ++pos) {
    auto& rc = r.configs[static_cast<std::size_t>(r.config_order[static_cast<std::size_t>(pos)])];
    rc.config.id = r.config_order[static_cast<std::size_t>(pos)];
    rc.config.grasp_id = (rc.config.id * 3) % n;
    rc.config.two_finger = rc.config.id % 4 == 0;
    rc.rank = pos + 1;
    for (int k = 0; k < kNumCriteria; ++k) rc.criteria[static_cast<std::size_t>(k)] = 0.01 * (k + 1) * (pos + 1) / 3.0;
    rc.quality = 0.1 * (pos + 1);
  }
  return r;
}

inline std::string fakeCampaignText() {
  return "name: fake\nseed: 99\nshapes: [disk, star, duck]\nconfigurations: {top: 3, sample: 2}\n"
         "conditions:\n  mu: [0.3, 0.8]\n  weight: [1, 2]\n  pos_error_mm: {uniform: [0, 3]}\n  samples: 2\n"
         "  repeats: 2\n";
}
// 3 shapes x 5 configurations x 8 condition sets x 2 repeats = 240 trials.
inline Campaign fakeCampaign() { return parseCampaign(fakeCampaignText(), "fake.yaml", "."); }
inline Plan fakePlan(const Campaign& c) {
  std::vector<Ranking> rs;
  for (const auto& s : c.shapes) rs.push_back(fakeRanking(s.name, 17));
  return buildPlan(c, std::move(rs), false);  // no epsilon of the fake configurations
}

// Deterministic in its inputs; optionally slow, to leave time to interrupt a run.
inline physics::TrialResult fakeTrialResult(const Configuration& cfg, const physics::TrialConditions& c) {
  const std::uint64_t h = mix(c.seed ^ mix(static_cast<std::uint64_t>(cfg.id)));
  physics::TrialResult r;
  const int k = static_cast<int>(h % 10);
  r.status = k < 6 ? physics::TrialStatus::Success : k < 9 ? physics::TrialStatus::Failure : physics::TrialStatus::Unstable;
  r.success = r.status == physics::TrialStatus::Success;
  if (r.status == physics::TrialStatus::Failure) r.failure_reason = "slipped, then \"dropped\" during lift";
  if (r.status == physics::TrialStatus::Unstable) r.unstable_reason = "non-finite state at step 17";
  r.slip_time_s = r.success ? -1 : static_cast<double>(h >> 40) / (1 << 24);
  r.com_displacement_grasp_mm = c.mu * static_cast<double>((h >> 8) & 0xffff) / 1000.0;
  r.com_displacement_transport_mm = c.weight * static_cast<double>((h >> 24) & 0xffff) / 3000.0;
  r.rotation_out_of_plane_deg = c.pos_error_mm / 3.0;
  r.object_height_mm = 50;
  r.object_mass_kg = 0.3 * c.weight;
  for (std::size_t f = 0; f < 3; ++f) {
    r.finger_slide_mm[f] = static_cast<double>((h >> (f * 7)) & 0x7f) / 10.0;
    r.contact_force_n[f] = 1.0 / (1.0 + static_cast<double>(f) + c.mu);
    r.contact_error_mm[f] = std::sqrt(static_cast<double>(f) + c.pos_error_mm);
  }
  r.applied_palm_offset_mm = c.pos_error_mm * 0.5;
  r.steps = 1350;
  r.simulated_s = 2.7;
  return r;
}

struct FakeTrial {
  std::atomic<long>* calls = nullptr;
  int sleep_us = 0;
  physics::TrialResult operator()(const Contour&, const Configuration& cfg, const physics::TrialConditions& c,
                         const physics::PhysicsSettings&) const {
    if (calls) ++*calls;
    if (sleep_us) std::this_thread::sleep_for(std::chrono::microseconds(sleep_us));
    return fakeTrialResult(cfg, c);
  }
};

inline std::filesystem::path tempPath(const std::string& name) {
  const auto dir = gripsim::testing::processTempDir() / "campaign";
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(p.string() + s);
  return p;
}

inline std::string exportText(const std::string& db) {
  std::ostringstream out;
  exportCsv(db, out);
  return out.str();
}

// Runs the fake campaign into db (created if needed) and returns the summary.
inline RunSummary runFake(const std::string& db, int jobs, int shard_k = 1, int shard_n = 1,
                          const FakeTrial& fake = {}, const std::atomic<bool>* stop = nullptr) {
  const Campaign c = fakeCampaign();
  const Plan plan = fakePlan(c);
  CampaignStore store(db, makeStoreMeta(c, "gripsim test", shard_k, shard_n));
  RunOptions o;
  o.jobs = jobs;
  o.shard_k = shard_k;
  o.shard_n = shard_n;
  o.stop = stop;
  o.batch_trials = 16;
  o.batch_interval_s = 0.05;
  return runCampaign(c, plan, store, fake, o);
}

}  // namespace gripsim::campaign::testing
