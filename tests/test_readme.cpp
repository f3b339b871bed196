// The README cannot drift from the program: every command example it shows (a code block whose
// first line is "$ build/gripsim ...") is run and its output compared with the block, line by
// line ("..." stands for any lines); every option of every command's --help is in the README;
// no user-facing text (the README, the campaign file's and the models' READMEs, every --help)
// points outside the repository or to an issue number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "file_util.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSource = GRIPSIM_SOURCE_DIR;

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    while (!l.empty() && (l.back() == ' ' || l.back() == '\r')) l.pop_back();
    out.push_back(l);
  }
  return out;
}

// stdout of gripsim with `args` (run from the source folder), and its exit code.
std::string gripsimOutput(const std::string& args, int* code) {
  const fs::path out = gripsim::testing::processTempDir() / "readme_out.txt";
  *code = run("cd " + kSource.string() + " && " + GRIPSIM_EXE + " " + args + " >" + out.string() + " 2>/dev/null");
  return slurp(out);
}

struct Example {
  int line = 0;                        // of the "$ build/gripsim" line in README.md
  std::string args;                    // after "build/gripsim "
  std::vector<std::string> expected;   // the block's lines after the command
};

std::vector<Example> commandExamples(const std::string& readme) {
  std::vector<Example> out;
  const auto lines = splitLines(readme);
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    if (lines[i].rfind("```", 0) != 0 || lines[i + 1].rfind("$ build/gripsim ", 0) != 0) continue;
    Example e;
    e.line = static_cast<int>(i + 2);
    e.args = lines[i + 1].substr(std::string("$ build/gripsim ").size());
    std::size_t k = i + 2;
    for (; k < lines.size() && lines[k].rfind("```", 0) != 0; ++k) e.expected.push_back(lines[k]);
    out.push_back(e);
    i = k;
  }
  return out;
}

// Whether `actual` matches `expected`, where an expected "..." matches any lines (none too);
// *where is the first expected line that could not be matched.
bool matches(const std::vector<std::string>& expected, std::size_t e, const std::vector<std::string>& actual,
             std::size_t a, std::size_t* where) {
  if (e == expected.size()) return a == actual.size() || (*where = e, false);
  if (expected[e] == "...") {
    for (std::size_t k = a; k <= actual.size(); ++k)
      if (matches(expected, e + 1, actual, k, where)) return true;
    return false;
  }
  if (a < actual.size() && actual[a] == expected[e]) return matches(expected, e + 1, actual, a + 1, where);
  *where = std::max(*where, e);
  return false;
}

std::vector<std::string> commands() {
  int code = 0;
  const auto lines = splitLines(gripsimOutput("--help", &code));
  std::vector<std::string> out;
  bool in = false;
  for (const auto& l : lines) {
    if (l == "Subcommands:") {
      in = true;
    } else if (in && l.size() > 2 && l[0] == ' ') {
      std::istringstream s(l);
      std::string name;
      s >> name;
      out.push_back(name);
    }
  }
  return out;
}

}  // namespace

TEST(Readme, EveryCommandExampleShowsWhatTheProgramPrints) {
  const auto examples = commandExamples(slurp(kSource / "README.md"));
  ASSERT_GE(examples.size(), 3u) << "the rank, analyse and simulate examples";
  for (const Example& e : examples) {
    // --out DIR goes to a folder of the test's own: the committed results are not rewritten.
    std::string args = std::regex_replace(e.args, std::regex("--out [^ ]+"),
                                          "--out " + (gripsim::testing::processTempDir() / "readme_out").string());
    int code = -1;
    const auto actual = splitLines(gripsimOutput(args, &code));
    EXPECT_EQ(code, 0) << "README.md:" << e.line << ": " << e.args;
    std::size_t where = 0;
    EXPECT_TRUE(matches(e.expected, 0, actual, 0, &where))
        << "README.md:" << e.line << ": `gripsim " << e.args << "` prints otherwise than the README shows, from its line "
        << e.line + 1 + static_cast<int>(where) << " ("
        << (where < e.expected.size() ? "'" + e.expected[where] + "'" : std::string("the end")) << "); it prints:\n"
        << slurp(gripsim::testing::processTempDir() / "readme_out.txt");
  }
}

TEST(Readme, EveryOptionOfEveryCommandIsDocumented) {
  const std::string readme = slurp(kSource / "README.md");
  const auto names = commands();
  ASSERT_GE(names.size(), 10u);
  const std::regex flag("(--[a-z][a-z0-9-]*)");
  int options = 0;
  for (const auto& c : names) {
    int code = 0;
    const std::string help = gripsimOutput(c + " --help", &code);
    EXPECT_EQ(code, 0) << c;
    std::set<std::string> flags;
    for (auto it = std::sregex_iterator(help.begin(), help.end(), flag); it != std::sregex_iterator(); ++it)
      flags.insert((*it)[1]);
    flags.erase("--help");
    for (const auto& f : flags) {
      ++options;
      const std::regex word(f + "(?![a-z0-9-])");
      EXPECT_TRUE(std::regex_search(readme, word)) << "gripsim " << c << " " << f << " is not in README.md";
    }
  }
  EXPECT_GT(options, 80);
}

TEST(Readme, NoUserFacingTextPointsOutsideTheRepositoryOrToAnIssue) {
  const std::regex outside(R"((\.\./shared|[Ii]ssues? #?[0-9]+))");
  std::vector<std::pair<std::string, std::string>> texts;  // (where, text)
  for (const char* doc : {"README.md", "scenes/campaigns/README.md", "models/objects/README.md",
                          "models/barrett/README.md", "sim/README.md", "docs/design.md",
                          "docs/libraries.md"})
    if (fs::exists(kSource / doc)) texts.emplace_back(doc, slurp(kSource / doc));
  ASSERT_GE(texts.size(), 3u);
  int code = 0;
  texts.emplace_back("gripsim --help", gripsimOutput("--help", &code));
  for (const auto& c : commands()) texts.emplace_back("gripsim " + c + " --help", gripsimOutput(c + " --help", &code));
  for (const auto& [where, text] : texts) {
    const auto lines = splitLines(text);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      std::smatch m;
      EXPECT_FALSE(std::regex_search(lines[i], m, outside)) << where << ":" << i + 1 << ": '" << m.str() << "' in: " << lines[i];
    }
  }
}
