// The physics settings' table of keys: it lists every key a campaign file's `physics:`
// section accepts, each key reaches its own member, and validate() checks each range with
// the messages it always gave.
#include "gripsim/physics/physics_settings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace gripsim::physics;

namespace {

// The `physics:` keys of the campaign file format (scenes/campaigns/README.md), in the order
// of the canonical text.
const std::vector<std::string> kCampaignKeys = {
    "object_height_mm", "base_mass_kg", "time_step_s", "solver_iterations", "lift_mm", "lift_s", "hold_s",
    "shake_accel_mps2", "shake_frequency_hz", "finger_torque_nm", "thumb_torque_nm", "close_velocity_radps",
    "pad_patch_radius_mm", "clean_tilt_deg", "clean_shift_mm", "clean_shove_mm", "judge_window_s", "success_is_clean", "disturbance", "hand_urdf", "engine"};

// Each key's member, read directly (not through the table).
const std::map<std::string, std::function<std::string(const PhysicsSettings&)>> kDirect = {
    {"object_height_mm", [](const PhysicsSettings& p) { return std::to_string(p.object_height_mm); }},
    {"base_mass_kg", [](const PhysicsSettings& p) { return std::to_string(p.base_mass_kg); }},
    {"time_step_s", [](const PhysicsSettings& p) { return std::to_string(p.time_step_s); }},
    {"solver_iterations", [](const PhysicsSettings& p) { return std::to_string(p.solver_iterations); }},
    {"lift_mm", [](const PhysicsSettings& p) { return std::to_string(p.lift_mm); }},
    {"lift_s", [](const PhysicsSettings& p) { return std::to_string(p.lift_s); }},
    {"hold_s", [](const PhysicsSettings& p) { return std::to_string(p.hold_s); }},
    {"shake_accel_mps2", [](const PhysicsSettings& p) { return std::to_string(p.shake_accel_mps2); }},
    {"shake_frequency_hz", [](const PhysicsSettings& p) { return std::to_string(p.shake_frequency_hz); }},
    {"finger_torque_nm", [](const PhysicsSettings& p) { return std::to_string(p.finger_torque_nm); }},
    {"thumb_torque_nm", [](const PhysicsSettings& p) { return std::to_string(p.thumb_torque_nm); }},
    {"close_velocity_radps", [](const PhysicsSettings& p) { return std::to_string(p.close_velocity_radps); }},
    {"clean_tilt_deg", [](const PhysicsSettings& p) { return std::to_string(p.clean_tilt_deg); }},
    {"clean_shift_mm", [](const PhysicsSettings& p) { return std::to_string(p.clean_shift_mm); }},
    {"clean_shove_mm", [](const PhysicsSettings& p) { return std::to_string(p.clean_shove_mm); }},
    {"pad_patch_radius_mm", [](const PhysicsSettings& p) { return std::to_string(p.pad_patch_radius_mm); }},
    {"judge_window_s", [](const PhysicsSettings& p) { return std::to_string(p.judge_window_s); }},
    {"success_is_clean", [](const PhysicsSettings& p) { return std::string(p.success_is_clean ? "true" : "false"); }},
    {"disturbance", [](const PhysicsSettings& p) { return std::string(p.disturbance ? "true" : "false"); }},
    {"hand_urdf", [](const PhysicsSettings& p) { return p.hand_urdf; }},
    {"engine", [](const PhysicsSettings& p) { return std::string(p.engine == EngineKind::Mujoco ? "mujoco" : "bullet"); }},
};

// validate()'s message for each ranged key, as it was before the table.
const std::map<std::string, std::string> kProblems = {
    {"object_height_mm", "object_height_mm must be in (0, 1000]"},
    {"base_mass_kg", "base_mass_kg must be in (0, 50]"},
    {"time_step_s", "time_step_s must be in (0, 0.01]"},
    {"solver_iterations", "solver_iterations must be in [1, 1000]"},
    {"lift_mm", "lift_mm must be in [0, 500]"},
    {"lift_s", "lift_s must be in (0, 10]"},
    {"hold_s", "hold_s must be in [0, 60]"},
    {"shake_accel_mps2", "shake_accel_mps2 must be in [0, 100]"},
    {"shake_frequency_hz", "shake_frequency_hz must be in (0, 50]"},
    {"finger_torque_nm", "finger and thumb torques must be positive"},
    {"thumb_torque_nm", "finger and thumb torques must be positive"},
    {"close_velocity_radps", "close_velocity_radps must be in (0, 20]"},
    {"clean_tilt_deg", "clean_tilt_deg must be in [0, 180]"},
    {"clean_shift_mm", "clean_shift_mm must be in [0, 1000]"},
    {"clean_shove_mm", "clean_shove_mm must be in [0, 1000]"},
    {"pad_patch_radius_mm", "pad_patch_radius_mm must be in [0, 50]"},
    {"judge_window_s", "judge_window_s must be in [0, 5]"},
};

// The value of a field through the table, as text.
std::string throughTable(const PhysicsSettings& p, const Field<PhysicsSettings>& f) {
  const gripsim::CellValue v = f.get(p);
  switch (f.type) {
    case FieldType::Real: return std::to_string(std::get<double>(v));
    case FieldType::Integer: return std::to_string(std::get<long long>(v));
    case FieldType::Boolean: return std::get<long long>(v) ? "true" : "false";
    default: return std::get<std::string>(v);
  }
}

// Sets a numeric field through the table (integer fields get v rounded down).
void setNumber(PhysicsSettings* p, const Field<PhysicsSettings>& f, double v) {
  if (f.type == FieldType::Real) f.set(*p, v);
  else f.set(*p, static_cast<long long>(std::floor(v)));
}

bool isInteger(const Field<PhysicsSettings>& f) { return f.type == FieldType::Integer; }

}  // namespace

TEST(PhysicsSettings, TableListsEveryCampaignKeyOnceInOrder) {
  std::vector<std::string> names;
  for (const auto& f : physicsFields()) {
    names.push_back(f.name);
    EXPECT_GT(f.help.size(), 10u) << f.name;
    EXPECT_EQ(findPhysicsField(f.name), &f) << f.name;
  }
  EXPECT_EQ(names, kCampaignKeys);
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_EQ(findPhysicsField("hold"), nullptr);
  EXPECT_EQ(findPhysicsField(""), nullptr);
}

TEST(PhysicsSettings, EachKeyRoundTripsThroughItsOwnMember) {
  const PhysicsSettings defaults;
  int n = 0;
  for (const auto& f : physicsFields()) {
    ASSERT_TRUE(kDirect.count(f.name)) << f.name;
    EXPECT_EQ(throughTable(defaults, f), kDirect.at(f.name)(defaults)) << f.name;
    PhysicsSettings p;
    std::string written;
    if (f.path) {
      written = "hand_" + std::to_string(++n) + ".urdf";
      f.set(p, written);
    } else if (f.type == FieldType::Boolean) {
      written = std::get<long long>(f.get(p)) ? "false" : "true";
      f.set(p, std::get<long long>(f.get(p)) ? 0LL : 1LL);
    } else if (f.type == FieldType::Text) {
      f.set(p, std::string("mujoco"));  // the engine, not the default
      written = "mujoco";
    } else {
      setNumber(&p, f, 7 + ++n);
      written = isInteger(f) ? std::to_string(7 + n) : std::to_string(7.0 + n);
    }
    // The value lands in the member of that name, reads back through the table, and no
    // other member moves.
    EXPECT_EQ(kDirect.at(f.name)(p), written) << f.name;
    EXPECT_EQ(throughTable(p, f), written) << f.name;
    for (const auto& other : physicsFields()) {
      if (&other == &f) continue;
      EXPECT_EQ(throughTable(p, other), throughTable(defaults, other)) << f.name << " moved " << other.name;
    }
  }
}

TEST(PhysicsSettings, DefaultsAreValid) { EXPECT_EQ(PhysicsSettings{}.validate(), ""); }

TEST(PhysicsSettings, TheEngineIsBulletByDefaultAndItsKeyNamesTheEngines) {
  EXPECT_EQ(PhysicsSettings{}.engine, EngineKind::Bullet);
  EXPECT_EQ(findPhysicsField("engine")->help, engineHelp());
  EXPECT_EQ(findPhysicsField("engine")->choices, (std::vector<std::string>{"bullet", "mujoco"}));
}

TEST(PhysicsSettings, ValidateChecksEveryRangeWithItsMessage) {
  for (const auto& f : physicsFields()) {
    if (!f.range) {
      EXPECT_FALSE(kProblems.count(f.name)) << f.name << " lost its range";
      continue;
    }
    ASSERT_TRUE(kProblems.count(f.name)) << f.name;
    const std::string problem = kProblems.at(f.name);
    const ValueRange& r = *f.range;
    auto check = [&](double v, bool valid) {
      PhysicsSettings p;
      setNumber(&p, f, v);
      EXPECT_EQ(p.validate(), valid ? "" : problem) << f.name << " = " << v;
    };
    check(r.lo, !r.lo_open);
    check(r.lo - 1, false);
    if (std::isfinite(r.hi)) {
      check(r.hi, !r.hi_open);
      check(r.hi + 1, false);
      check(0.5 * (r.lo + r.hi), true);
    } else {
      check(r.lo + 1e6, true);
    }
    if (!isInteger(f)) {
      check(std::numeric_limits<double>::quiet_NaN(), false);
      check(std::numeric_limits<double>::infinity(), false);
    }
  }
}

// Every key from its text, as --physics KEY=VALUE gives it; ranges stay validate()'s.
TEST(PhysicsSettings, EachKeySetsFromItsTextAndRefusesOtherText) {
  struct Texts {
    std::string good, read_back, bad;
  };
  // The number keys not listed take "3.5" and refuse "x".
  const std::map<std::string, Texts> texts = {
      {"solver_iterations", {"12", "12", "12.5"}},     {"success_is_clean", {"false", "false", "0"}},
      {"disturbance", {"no", "false", "off"}},        {"hand_urdf", {"h.urdf", "h.urdf", ""}},
      {"engine", {"mujoco", "mujoco", "MuJoCo"}}};
  for (const auto& f : physicsFields()) {
    const Texts t = texts.count(f.name) ? texts.at(f.name) : Texts{"3.5", std::to_string(3.5), "x"};
    PhysicsSettings p;
    EXPECT_EQ(setFieldFromText(p, f, t.good), "") << f.name;
    EXPECT_EQ(kDirect.at(f.name)(p), t.read_back) << f.name;
    PhysicsSettings untouched;
    EXPECT_NE(setFieldFromText(untouched, f, t.bad), "") << f.name;
    EXPECT_EQ(throughTable(untouched, f), throughTable(PhysicsSettings{}, f)) << f.name << " changed by bad text";
  }
  PhysicsSettings p;
  EXPECT_EQ(setFieldFromText(p, *findPhysicsField("engine"), "ode"), "expected bullet or mujoco, got 'ode'");
  EXPECT_EQ(setFieldFromText(p, *findPhysicsField("hold_s"), "1e999"), "expected a number");
  EXPECT_EQ(setFieldFromText(p, *findPhysicsField("hold_s"), "nan"), "expected a number");
  EXPECT_EQ(setFieldFromText(p, *findPhysicsField("solver_iterations"), "99999999999"), "expected an integer");
  EXPECT_EQ(setFieldFromText(p, *findPhysicsField("disturbance"), "1"), "expected true or false");
  // In range or not is validate()'s business.
  EXPECT_EQ(setFieldFromText(p, *findPhysicsField("hold_s"), "-1"), "");
  EXPECT_EQ(p.validate(), "hold_s must be in [0, 60]");
}

TEST(PhysicsSettings, FirstFieldOutOfRangeIsReported) {
  PhysicsSettings p;
  p.lift_mm = -1;
  p.time_step_s = 1;
  EXPECT_EQ(p.validate(), "time_step_s must be in (0, 0.01]");
}
