// Shared by the tests: one folder of this test process's own under the system's temporary
// folder. mkdtemp makes it new and unique: a folder named after the pid alone was sometimes
// a leftover of an earlier process with the same pid (pids wrap at 32768 here), and removing
// its stale files failed a test ("cannot remove: Directory not empty").
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace gripsim::testing {

inline const std::filesystem::path& processTempDir() {
  // Never destroyed, so that the exit handler below can still read it.
  static const std::filesystem::path* const dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "gripsim_test_XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder like " + pattern);
    // Removed at exit when every test passed; kept for a look when one failed.
    std::atexit([] {
      std::error_code ec;
      if (::testing::UnitTest::GetInstance()->Passed()) std::filesystem::remove_all(processTempDir(), ec);
    });
    return new std::filesystem::path(pattern);
  }();
  return *dir;
}

}  // namespace gripsim::testing
