// libFuzzer harness: the campaign-file reader (yaml-cpp, then every key's type,
// range and file checks) and the canonical text of an accepted campaign. Relative paths
// resolve in an empty folder, so shape files never exist there.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "gripsim/error.hpp"
#include "gripsim/campaign/campaign.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gripsim;
  static const std::string dir = [] {
    const auto d = std::filesystem::temp_directory_path() / ("gripsim_fuzz_campaign_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  try {
    const campaign::Campaign c = campaign::parseCampaign(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml", dir);
    if (c.shapes.empty() || c.conditions.empty() || c.repeats < 1) __builtin_trap();
    (void)c.canonical();
  } catch (const InputError&) {
  }
  return 0;
}
