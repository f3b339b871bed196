// The registry of engines: one row per EngineKind in its order, and the names, choices, help
// and factories every front end reads from it.
#include "gripsim/physics/engine.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace gripsim::physics;

TEST(EngineRegistry, OneRowPerKindInOrderTheFirstTheDefault) {
  const auto& rows = engineRegistry();
  ASSERT_EQ(rows.size(), 2u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(static_cast<std::size_t>(rows[i].kind), i) << rows[i].name;
    EXPECT_EQ(&engineEntry(rows[i].kind), &rows[i]);
    EXPECT_TRUE(names.insert(rows[i].name).second) << rows[i].name;
    EXPECT_NE(std::string(rows[i].description), "") << rows[i].name;
    EXPECT_NE(rows[i].make, nullptr) << rows[i].name;
  }
  EXPECT_EQ(rows.front().kind, PhysicsSettings{}.engine);
  EXPECT_EQ(rows[0].make, &makeBulletEngine);
  EXPECT_EQ(rows[1].make, &makeMujocoEngine);
}

TEST(EngineRegistry, NamesParseBackAndNothingElseDoes) {
  for (const auto& e : engineRegistry()) EXPECT_EQ(parseEngine(engineName(e.kind)), e.kind) << e.name;
  EXPECT_STREQ(engineName(EngineKind::Bullet), "bullet");
  EXPECT_STREQ(engineName(EngineKind::Mujoco), "mujoco");
  for (const char* other : {"", "Bullet", "MuJoCo", "ode", "bullet ", "mujoco2"}) EXPECT_EQ(parseEngine(other), std::nullopt) << other;
  EXPECT_EQ(engineChoices(), "bullet or mujoco");
  EXPECT_EQ(engineHelp(), "physics engine of the trial: bullet (" + std::string(engineRegistry()[0].description) +
                              ") or mujoco (" + engineRegistry()[1].description + ")");
}
