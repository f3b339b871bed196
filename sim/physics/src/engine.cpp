// The registry of engines (engine.hpp) and everything read from it: names, help, factories.
#include "gripsim/physics/engine.hpp"

#include <algorithm>

#include "gripsim/error.hpp"

namespace gripsim::physics {

const std::vector<EngineEntry>& engineRegistry() {
  static const std::vector<EngineEntry> rows = {
      {EngineKind::Bullet, "bullet", "Bullet 3, the default", makeBulletEngine},
      {EngineKind::Mujoco, "mujoco", "MuJoCo 2.2, the cross-check", makeMujocoEngine},
  };
  return rows;
}

const EngineEntry& engineEntry(EngineKind kind) {
  const auto& rows = engineRegistry();
  const auto row = std::find_if(rows.begin(), rows.end(), [kind](const EngineEntry& e) { return e.kind == kind; });
  GRIPSIM_DEMAND(row != rows.end());  // every EngineKind has its row
  return *row;
}

std::unique_ptr<Engine> makeEngine(EngineKind kind, const EngineSetup& setup) { return engineEntry(kind).make(setup); }

const char* engineName(EngineKind e) { return engineEntry(e).name; }

std::optional<EngineKind> parseEngine(std::string_view name) {
  for (const auto& e : engineRegistry())
    if (name == e.name) return e.kind;
  return std::nullopt;
}

namespace {

// "a, b or c" of each row's text.
template <class Text>
std::string listed(Text text) {
  std::vector<std::string> texts;
  for (const auto& e : engineRegistry()) texts.push_back(text(e));
  return orList(texts);
}

}  // namespace

std::string engineChoices() {
  return listed([](const EngineEntry& e) { return std::string(e.name); });
}

const std::string& engineHelp() {
  static const std::string help = "physics engine of the trial: " + listed([](const EngineEntry& e) {
                                    return std::string(e.name) + " (" + e.description + ")";
                                  });
  return help;
}

}  // namespace gripsim::physics
