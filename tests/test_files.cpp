// Output files: the atomic writer (replaces, creates folders, never leaves a temporary file,
// names the file it could not write) and the CSV rows.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "gripsim/error.hpp"
#include "gripsim/io/files.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gripsim::InputError;
using gripsim::io::writeCsvRow;
using gripsim::io::writeFileAtomic;

namespace {

class Files : public gripsim::testing::ScratchDirTest {
protected:
  std::string read(const std::string& p) const {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) names.push_back(e.path().lexically_relative(dir_).string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

std::string csv(const std::vector<std::string>& cells) {
  std::ostringstream o;
  writeCsvRow(o, cells);
  return o.str();
}

}  // namespace

TEST_F(Files, AtomicWriteCreatesFoldersAndReplacesTheFile) {
  const std::string p = path("a/b/out.csv");
  writeFileAtomic(p, "first\n");
  EXPECT_EQ(read(p), "first\n");
  writeFileAtomic(p, std::string("x\0y", 3));
  EXPECT_EQ(read(p), std::string("x\0y", 3));
  writeFileAtomic(p, [](std::ostream& out) {
    for (int i = 0; i < 100000; ++i) out << i << '\n';
  });
  EXPECT_EQ(read(p).substr(0, 8), "0\n1\n2\n3\n");
  EXPECT_EQ(entries(), (std::vector<std::string>{"a", "a/b", "a/b/out.csv"}));  // no temporary left
}

TEST_F(Files, AFailedWriteKeepsTheOldFileAndLeavesNoTemporary) {
  const std::string p = path("out.txt");
  writeFileAtomic(p, "old");
  // The streaming writer's exception propagates; the file is untouched.
  EXPECT_THROW(writeFileAtomic(p,
                               [](std::ostream& out) {
                                 out << "half of the new ";
                                 throw std::runtime_error("the source failed");
                               }),
               std::runtime_error);
  // A stream that went bad while writing is a write failure naming the file.
  try {
    writeFileAtomic(p, [](std::ostream& out) { out.setstate(std::ios::badbit); });
    FAIL() << "a bad stream was not reported";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), p);
    EXPECT_EQ(std::string(e.problem()).rfind("writing failed: ", 0), 0u) << e.what();
  }
  EXPECT_EQ(read(p), "old");
  // A folder in the way cannot be replaced by a file.
  fs::create_directory(path("folder"));
  try {
    writeFileAtomic(path("folder"), "new");
    FAIL() << "a folder was replaced";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path("folder"));
    EXPECT_EQ(std::string(e.problem()).rfind("cannot replace the file: ", 0), 0u) << e.what();
  }
  EXPECT_EQ(entries(), (std::vector<std::string>{"folder", "out.txt"}));
}

TEST_F(Files, AnUnwritableFolderIsAnInputErrorNamingTheFile) {
  // Even root can neither create files in /proc nor folders under a regular file.
  try {
    writeFileAtomic("/proc/gripsim_test_files.csv", "x");
    FAIL() << "wrote into /proc";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/proc/gripsim_test_files.csv");
    EXPECT_EQ(std::string(e.problem()).rfind("cannot write the file: ", 0), 0u) << e.what();
  }
  const std::string file = write("plain", "x");
  try {
    writeFileAtomic(file + "/sub/out.csv", "x");
    FAIL() << "wrote under a regular file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), file + "/sub/out.csv");
    EXPECT_EQ(e.problem(), "cannot create its folder: Not a directory");
  }
  EXPECT_EQ(entries(), std::vector<std::string>{"plain"});
}

TEST_F(Files, ThreadsWritingAtOnceNeverShareATemporary) {
  // Every thread writes the same file repeatedly: each result is one whole write.
  const std::string p = path("shared.txt");
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i) writeFileAtomic(p, std::string(1000, char('a' + t)));
    });
  for (auto& t : threads) t.join();
  const std::string s = read(p);
  ASSERT_EQ(s.size(), 1000u);
  EXPECT_EQ(s, std::string(1000, s[0]));
  EXPECT_EQ(entries(), std::vector<std::string>{"shared.txt"});
}

TEST(Csv, CellsAreQuotedOnlyWhereNeeded) {
  EXPECT_EQ(csv({"shape", "1", "2.5", ""}), "shape,1,2.5,\n");
  EXPECT_EQ(csv({}), "\n");
  EXPECT_EQ(csv({"a,b", "say \"hi\"", "two\nlines", "cr\r", "plain text"}),
            "\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",\"cr\r\",plain text\n");
  EXPECT_EQ(csv({"\""}), "\"\"\"\"\n");
}
