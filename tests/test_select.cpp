// gripsim select (campaign/select.hpp): the sequential scheme on fake trials of known
// probability, its determinism, the variation model's draws, the pose a robot executes
// (physics::graspPose) against the planned contacts, and the command itself.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "file_util.hpp"
#include "mesh_fixtures.hpp"

#include "gripsim/campaign/select.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/ranking.hpp"

using namespace gripsim;
using campaign::SelectOptions;
using campaign::SelectResult;
using campaign::VariationModel;
using physics::TrialOutcome;

namespace {

std::string runGripsim(const std::string& args, int* exit_code, bool with_stderr = true) {
  const CommandOutput r = capture(std::string(GRIPSIM_EXE) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null"));
  *exit_code = r.exit_code;
  return r.out;
}

const Ranking& duck() {
  static const Ranking r = rankContour(io::builtinShape("duck"));
  return r;
}

// A fake trial: clean with probability p[config] (by a hash of the config and the trial's
// seed, so the same conditions give the same outcome), dropped otherwise.
campaign::SelectTrialFn fakeTrials(std::map<int, double> p, double default_p = 0) {
  return [p, default_p](const RankedConfiguration& rc, const physics::TrialConditions& c) {
    const auto it = p.find(rc.config.id);
    const double prob = it == p.end() ? default_p : it->second;
    std::uint64_t h = c.seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(rc.config.id) * 0xbf58476d1ce4e5b9ULL;
    h ^= h >> 31;
    h *= 0x94d049bb133111ebULL;
    h ^= h >> 29;
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
    return u < prob ? TrialOutcome::Clean : TrialOutcome::Dropped;
  };
}

int survivorsTrials(const SelectResult& r) {
  int n = -1;
  for (const auto& c : r.candidates) {
    if (c.dropped_round != 0) continue;
    if (n >= 0) {
      EXPECT_EQ(c.clean.trials, n);
    }
    n = c.clean.trials;
  }
  return n;
}

}  // namespace

// The candidate that holds is found behind worse-ranked and better-ranked ones that do not, the
// budget is kept, and each drop is recorded with its round.
TEST(Select, FindsTheCandidateThatHoldsWithinTheBudget) {
  const Ranking& r = duck();
  ASSERT_GE(r.config_order.size(), 10u);
  const int good = r.config_order[6];  // rank 7
  SelectOptions o;
  o.jobs = 2;
  const SelectResult s = campaign::selectGrip(r, VariationModel{}, {}, o, {}, fakeTrials({{good, 0.95}}, 0.1));
  ASSERT_EQ(s.candidates.size(), 10u);
  EXPECT_EQ(s.candidates[static_cast<std::size_t>(s.chosen)].config_id, good);
  EXPECT_TRUE(s.holds);
  EXPECT_LE(s.total_trials, o.budget);
  EXPECT_EQ(s.planned_rounds, 4);
  int total = 0, dropped = 0;
  for (const auto& c : s.candidates) {
    total += c.clean.trials;
    EXPECT_EQ(c.counts[0], c.clean.successes);
    EXPECT_GE(c.clean.trials, 1);
    if (c.dropped_round > 0) {
      ++dropped;
      EXPECT_NE(c.dropped_why.find("round " + std::to_string(c.dropped_round)), std::string::npos) << c.dropped_why;
    }
  }
  EXPECT_EQ(total, s.total_trials);
  EXPECT_EQ(dropped, 9);
  EXPECT_GE(s.runner_up, 0);
  EXPECT_FALSE(s.runner_up_why.empty());
  survivorsTrials(s);
}

// A leader whose interval clears every other's stops the selection early: 2 trials each in round
// 1 (10 candidates, 4 rounds of 100), the better 5 on for 5 more, where 7 of 7 against 0 of 7
// separates.
TEST(Select, StopsWhenTheLeaderIsSeparated) {
  const Ranking& r = duck();
  const int good = r.config_order[2];
  SelectOptions o;
  o.jobs = 1;
  const SelectResult s = campaign::selectGrip(r, VariationModel{}, {}, o, {}, fakeTrials({{good, 1.0}}, 0.0));
  EXPECT_EQ(s.candidates[static_cast<std::size_t>(s.chosen)].config_id, good);
  EXPECT_EQ(s.stop, "separated");
  EXPECT_TRUE(s.separated);
  EXPECT_EQ(s.total_trials, 10 * 2 + 5 * 5);
  ASSERT_EQ(s.rounds.size(), 2u);
  EXPECT_EQ(s.rounds[0].trials_each, 2);
  EXPECT_EQ(s.rounds[1].trials_each, 5);
  int by_wilson = 0;
  for (const auto& c : s.candidates)
    if (c.dropped_why.find("below the leader") != std::string::npos) ++by_wilson;
  EXPECT_EQ(by_wilson, 4);
}

// The same seed gives the same choice, trial for trial, on one thread and on four; another seed
// draws other trials.
TEST(Select, SameSeedSameChoiceWhateverTheThreadCount) {
  const Ranking& r = duck();
  std::map<int, double> p;
  for (std::size_t i = 0; i < 10; ++i) p[r.config_order[i]] = 0.3 + 0.05 * double(i % 5);
  SelectOptions one, four;
  one.jobs = 1;
  four.jobs = 4;
  one.seed = four.seed = 11;
  const SelectResult a = campaign::selectGrip(r, VariationModel{}, {}, one, {}, fakeTrials(p));
  const SelectResult b = campaign::selectGrip(r, VariationModel{}, {}, four, {}, fakeTrials(p));
  EXPECT_EQ(a.chosen, b.chosen);
  EXPECT_EQ(a.total_trials, b.total_trials);
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].outcomes, b.candidates[i].outcomes);
    EXPECT_EQ(a.candidates[i].dropped_round, b.candidates[i].dropped_round);
  }
  one.seed = 12;
  const SelectResult c = campaign::selectGrip(r, VariationModel{}, {}, one, {}, fakeTrials(p));
  bool differs = false;
  for (std::size_t i = 0; i < a.candidates.size(); ++i) differs = differs || a.candidates[i].outcomes != c.candidates[i].outcomes;
  EXPECT_TRUE(differs);
}

// Every candidate fails: the answer says so, with the best probability (0) and the ranking's
// first candidate; a small budget is kept exactly.
TEST(Select, EveryCandidateFailingIsNoCandidateHolds) {
  const Ranking& r = duck();
  SelectOptions o;
  o.budget = 30;
  const SelectResult s = campaign::selectGrip(r, VariationModel{}, {}, o, {}, fakeTrials({}, 0.0));
  EXPECT_FALSE(s.holds);
  EXPECT_EQ(s.candidates[static_cast<std::size_t>(s.chosen)].rank, 1);
  EXPECT_LE(s.total_trials, 30);
  EXPECT_DOUBLE_EQ(s.candidates[static_cast<std::size_t>(s.chosen)].clean.p, 0.0);
}

TEST(Select, BadOptionsAndEmptyRankingsAreInputErrors) {
  const Ranking& r = duck();
  SelectOptions o;
  o.budget = 5;  // fewer than the 10 candidates
  EXPECT_THROW(campaign::selectGrip(r, VariationModel{}, {}, o, {}, fakeTrials({})), InputError);
  o.budget = 100;
  o.candidates = 0;
  EXPECT_THROW(campaign::selectGrip(r, VariationModel{}, {}, o, {}, fakeTrials({})), InputError);
  Ranking empty = r;
  empty.config_order.clear();
  EXPECT_THROW(campaign::selectGrip(empty, VariationModel{}, {}, SelectOptions{}, {}, fakeTrials({})), InputError);
}

// The variation model: a campaign file's distributions from the command line; trial k's
// conditions from (seed, k) alone, inside the range, with the perturbation on top.
TEST(Select, VariationModelDrawsFromTheSeedAndTheTrialIndex) {
  VariationModel m;
  m["mu"] = campaign::parseConditionDistribution("0.3:0.8", "--mu");
  m["weight"] = campaign::parseConditionDistribution("choice:0.5,2", "--weight");
  m["pos_error_mm"] = campaign::parseConditionDistribution("1.5", "--pos-error-mm");
  m["yaw_error_deg"] = campaign::parseConditionDistribution("normal:2,1,0,3", "--yaw-error-deg");
  EXPECT_EQ(m["mu"].kind, campaign::ConditionDistribution::Uniform);
  std::set<std::uint64_t> seeds;
  std::set<double> weights;
  for (int k = 0; k < 40; ++k) {
    const physics::TrialConditions c = campaign::selectTrialConditions(m, 5, k);
    const physics::TrialConditions again = campaign::selectTrialConditions(m, 5, k);
    EXPECT_EQ(c.seed, again.seed);
    EXPECT_EQ(c.mu, again.mu);
    EXPECT_GE(c.mu, 0.3 * 0.95);
    EXPECT_LE(c.mu, 0.8 * 1.05);
    const double w = c.weight < 1 ? 0.5 : 2.0;  // a choice of 0.5 or 2, each x (1 +- 0.05)
    EXPECT_NEAR(c.weight, w, w * 0.05 + 1e-12);
    weights.insert(w);
    EXPECT_GE(c.pos_error_mm, 1.5);        // hypot with the perturbation's 0.5 mm
    EXPECT_LE(c.yaw_error_deg, std::hypot(3.0, 0.5) + 1e-9);
    seeds.insert(c.seed);
  }
  EXPECT_EQ(seeds.size(), 40u);
  EXPECT_EQ(weights, (std::set<double>{0.5, 2.0}));
  EXPECT_NE(campaign::selectTrialConditions(m, 5, 0).seed, campaign::selectTrialConditions(m, 6, 0).seed);
  EXPECT_THROW(campaign::parseConditionDistribution("0.8:0.3", "--mu"), InputError);
  EXPECT_THROW(campaign::parseConditionDistribution("abc", "--mu"), InputError);
  EXPECT_THROW(campaign::parseConditionDistribution("normal:1", "--mu"), InputError);
  VariationModel bad;
  bad["mu"] = campaign::parseConditionDistribution("-0.5:0.5", "--mu");
  EXPECT_NE(campaign::variationProblem(bad, 1, 100).find("mu"), std::string::npos);
  EXPECT_TRUE(campaign::variationProblem(m, 1, 100).empty());
  EXPECT_THROW(m["gravity"], InputError);  // a condition the table does not have
  EXPECT_EQ(VariationModel{}.conditions.size(), physics::conditionFields().size());
  EXPECT_EQ(VariationModel{}["mu"].values, std::vector<double>{physics::TrialConditions{}.mu});
}

// The pose a robot executes: the URDF hand placed at graspPose's palm transform with the closing
// joint angles puts each pad's middle within 2 mm of the contact the ranking planned (in the
// plane) and between the table and the object's top; an engine placing the hand there agrees.
TEST(Select, GraspPosePutsThePadsOnThePlannedContacts) {
  const physics::HandModel hand = physics::loadHandModel(physics::defaultHandUrdf());
  const BarrettGeometry g;
  const physics::PhysicsSettings settings;
  int checked = 0;
  for (const char* name : {"brick", "duck", "calliper"}) {
    const Contour contour = io::builtinShape(name);
    const Ranking r = rankContour(contour);
    const physics::ObjectModel object = physics::makeObjectModel(contour, settings.object_height_mm, 0.3);
    for (std::size_t i = 0; i < std::min<std::size_t>(5, r.config_order.size()); ++i) {
      const Configuration& cfg = r.configs[static_cast<std::size_t>(r.config_order[i])].config;
      const physics::GraspPose pose = physics::graspPose(contour, cfg, settings);
      const auto& m = pose.object_from_palm_m;  // column-major
      physics::Rotation::Matrix rotation;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) rotation(r, c) = physics::Real(m[static_cast<std::size_t>(4 * c + r)]);
      const physics::Transform object_from_palm{
          physics::Rotation(rotation), physics::Vec3(physics::Real(m[12]), physics::Real(m[13]), physics::Real(m[14]))};
      EXPECT_NEAR(std::atan2(m[1], m[0]), pose.yaw_rad, 1e-12);
      EXPECT_DOUBLE_EQ(m[10], 1.0);  // the palm's z axis vertical
      EXPECT_NEAR(pose.object_from_palm_m[14] * 1e3, pose.palm_z_mm, 1e-9);
      const std::vector<physics::Transform> frames = physics::linkFramesInPalm(hand, pose.spread_rad, pose.closing_rad);
      // An engine's hand placed at the pose: its link frames are the URDF's.
      physics::EngineSetup s;
      s.hand = &hand;
      s.object = &object;
      s.mu = 0.5;
      s.pad_torsion_m = physics::padTorsionM(0.5, settings.pad_patch_radius_mm * 1e-3);
      s.time_step_s = settings.time_step_s;
      s.gravity_mps2 = 9.81;
      const auto engine = physics::makeEngine(physics::EngineKind::Bullet, s);
      engine->placePalm(object_from_palm.translation, pose.yaw_rad, pose.spread_rad, pose.closing_rad);
      std::map<std::string, physics::Transform> placed;
      for (const auto& [link, t] : engine->linkTransforms()) placed[link] = t;
      for (int f = 0; f < 3; ++f) {
        // Where the pad meets a wall across the finger's push at the planned contact: the
        // support of the distal link's collision mesh along the push (the vertices within
        // 0.2 mm of the farthest, averaged: a line across the pad's width).
        const auto& joint = hand.joints[static_cast<std::size_t>(hand.jointIndex(physics::kDistalJointNames[f]))];
        const int link = hand.linkIndex(joint.child);
        const physics::HandModel::Link& l = hand.links[static_cast<std::size_t>(link)];
        ASSERT_TRUE(l.collision);
        const FingerLine line = fingerLine(g, f, cfg.spread_rad);
        const physics::Vec3 push =
            object_from_palm.rotation * physics::Vec3(physics::Real(line.push.x()), physics::Real(line.push.y()), 0);
        const physics::Transform t = object_from_palm * frames[static_cast<std::size_t>(link)] * l.collision_origin;
        std::vector<physics::Vec3> v;
        double far = -1e9;
        for (const auto& p : l.collision->vertices_m) {
          v.push_back(t * physics::Vec3(p[0], p[1], p[2]));
          far = std::max(far, double(physics::dot(v.back(), push)));
        }
        physics::Vec3 pad = physics::Vec3::Zero();
        int k = 0;
        for (const auto& p : v)
          if (physics::dot(p, push) > far - 0.2e-3) pad += p, ++k;
        pad /= physics::Real(k);
        const Vec2 planned = cfg.contacts_mm[f];
        EXPECT_LT(std::hypot(pad.x() * 1e3 - planned.x(), pad.y() * 1e3 - planned.y()), 2.0)
            << name << " config " << cfg.id << " finger " << f << " pad at z " << pad.z() * 1e3;
        EXPECT_GT(pad.z() * 1e3, 0.0);
        EXPECT_LT(pad.z() * 1e3, settings.object_height_mm);
        // The engine's hand, placed there, has the same link frame.
        ASSERT_TRUE(placed.count(joint.child));
        const physics::Transform urdf = object_from_palm * frames[static_cast<std::size_t>(link)];
        EXPECT_LT(physics::length(placed[joint.child].translation - urdf.translation) * 1e3, 0.5)
            << name << " config " << cfg.id << " finger " << f;
        ++checked;
      }
      // Joint angles by URDF name: the distal ones by their coupling, the pre-shape short of the closing.
      std::map<std::string, double> pre(pose.preshape_joints.begin(), pose.preshape_joints.end()),
          closing(pose.closing_joints.begin(), pose.closing_joints.end());
      EXPECT_DOUBLE_EQ(closing.at("f1_spread"), cfg.spread_rad);
      for (int f = 0; f < 3; ++f) {
        EXPECT_LT(pre.at(physics::kProximalJointNames[f]), closing.at(physics::kProximalJointNames[f]));
        EXPECT_NEAR(pose.planned_rad[static_cast<std::size_t>(f)], pose.closing_rad[static_cast<std::size_t>(f)], 0.06);
        EXPECT_NEAR(closing.at(physics::kDistalJointNames[f]),
                    closing.at(physics::kProximalJointNames[f]) * g.distal_coupling + g.distal_offset_rad, 1e-9);
      }
    }
  }
  EXPECT_GE(checked, 30);
}

// The command: a real physics selection on a small budget, as JSON and as tables; no feasible
// grip is exit 2 with one line.
TEST(Select, CommandPrintsTheChoiceItsIntervalAndItsPose) {
  int code = -1;
  const std::string out =
      runGripsim("select brick --candidates 3 --budget 9 --mu 0.6:0.9 --jobs 2 --json", &code, false);
  ASSERT_EQ(code, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("candidates").size(), 3u);
  EXPECT_LE(j.at("total_trials").get<int>(), 9);
  EXPECT_GE(j.at("p_clean_hi").get<double>(), j.at("p_clean").get<double>());
  EXPECT_EQ(j.at("pose").at("object_from_palm").size(), 4u);
  EXPECT_TRUE(j.at("pose").at("joints").at("closing").contains("f3_distal"));
  EXPECT_EQ(j.at("variation").at("mu"), "uniform 0.6..0.9");
  const std::string table = runGripsim("select brick --candidates 2 --budget 4 --jobs 2", &code);
  ASSERT_EQ(code, 0) << table;
  EXPECT_NE(table.find("p_clean"), std::string::npos);
  EXPECT_NE(table.find("f1_proximal"), std::string::npos);
  const std::string bad = runGripsim("select brick --mu 0.9:0.3", &code);
  EXPECT_EQ(code, 2);
  EXPECT_EQ(bad.rfind("gripsim: error: --mu: ", 0), 0u) << bad;
}

// A mesh's prism is its own height in select as in simulate (and --object-height-mm overrides
// it); rank --json gives every configuration the pose select gives the chosen one.
TEST(Select, TakesTheMeshsHeightAndRankJsonHasTheSamePoses) {
  int code = -1;
  const std::string box = ::testing::TempDir() + "/select_box_m.obj";
  gripsim::testing::writeBoxInMetres(box, {60, 40, 120});
  const std::string opts = " --candidates 1 --budget 1 --jobs 1 --json";
  const auto own = nlohmann::json::parse(runGripsim("select " + box + " --mesh-unit m" + opts, &code, false));
  ASSERT_EQ(code, 0);
  EXPECT_NE(own.at("pose").at("object_frame").get<std::string>().find("to 120 mm"), std::string::npos)
      << own.at("pose").at("object_frame");
  const auto given =
      nlohmann::json::parse(runGripsim("select " + box + " --mesh-unit m --object-height-mm 70" + opts, &code, false));
  ASSERT_EQ(code, 0);
  EXPECT_NE(given.at("pose").at("object_frame").get<std::string>().find("to 70 mm"), std::string::npos);
  // The grasp height rises with the prism's top.
  EXPECT_GT(own.at("pose").at("palm_mm")[2].get<double>(), given.at("pose").at("palm_mm")[2].get<double>() + 10);

  const auto ranked = nlohmann::json::parse(runGripsim("rank " + box + " --mesh-unit m --json", &code, false));
  ASSERT_EQ(code, 0);
  EXPECT_NE(ranked.at("pose_frames").at("object_frame").get<std::string>().find("to 120 mm"), std::string::npos);
  const auto& configs = ranked.at("configurations");
  ASSERT_FALSE(configs.empty());
  for (const auto& c : configs) ASSERT_TRUE(c.contains("pose")) << c;
  const auto it = std::find_if(configs.begin(), configs.end(),
                               [&](const nlohmann::json& c) { return c.at("config_id") == own.at("config_id"); });
  ASSERT_NE(it, configs.end());
  auto select_pose = own.at("pose");
  select_pose.erase("object_frame");
  select_pose.erase("palm_frame");
  EXPECT_EQ(it->at("pose"), select_pose);
}

TEST(Select, NoFeasibleGripIsExitTwoWithOneLine) {
  int code = -1;
  // A thin sliver: no region is long enough for a grasp.
  const std::string path = ::testing::TempDir() + "/sliver.txt";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("0 0\n3 0\n3 2\n0 2\n", f);
  std::fclose(f);
  const std::string out = runGripsim("select " + path, &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_EQ(out.rfind("gripsim: error: " + path + ": ", 0), 0u) << out;
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 1) << out;
}
