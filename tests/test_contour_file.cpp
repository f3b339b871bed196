// Contour files: the accepted syntax and every bad-input message, with its file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gripsim::Contour;
using gripsim::InputError;
using gripsim::io::parseContourText;
using gripsim::io::readContourFile;

namespace {

class ContourFile : public gripsim::testing::ScratchDirTest {
protected:
  // The full message of the InputError reading the file throws ("" when none is thrown).
  std::string errorOf(const std::string& text) {
    const std::string path = write("bad.txt", text);
    try {
      readContourFile(path);
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), path);
      return std::string(e.what()).substr(path.size());
    }
    return "";
  }
};

const char* kSquare = "0 0\n100 0\n100 100\n0 100\n";

TEST_F(ContourFile, ReadsASquare) {
  const Contour c = readContourFile(write("square.txt", kSquare));
  EXPECT_EQ(c.vertices.size(), 4u);
  EXPECT_NEAR(c.area_mm2, 10000, 1e-9);
  EXPECT_NEAR(c.centroid_mm.x(), 50, 1e-9);
  EXPECT_NEAR(c.centroid_mm.y(), 50, 1e-9);
}

TEST_F(ContourFile, AcceptsCommasTabsCommentsBlankLinesAndCrLf) {
  const std::string text =
      "\xEF\xBB\xBF# a square, written clockwise, with its closing vertex\r\n"
      "\n"
      "0,0   # origin\r\n"
      "  0 , 100\n"
      "\t100\t100\t\n"
      "   \n"
      "+100, -0.0e0\n"
      "0 0\n"
      "# trailing comment";
  const Contour c = parseContourText(text, "mixed");
  EXPECT_EQ(c.name, "mixed");
  ASSERT_EQ(c.vertices.size(), 4u) << "the closing vertex equal to the first is dropped";
  EXPECT_NEAR(c.area_mm2, 10000, 1e-9) << "clockwise input is stored counter-clockwise";
  // Counter-clockwise: the signed area of the stored order is positive.
  double twice = 0;
  for (size_t i = 0; i < 4; ++i) {
    const auto& p = c.vertices[i];
    const auto& q = c.vertices[(i + 1) % 4];
    twice += p.x() * q.y() - p.y() * q.x();
  }
  EXPECT_GT(twice, 0);
}

TEST_F(ContourFile, NonNumbersNameTheFileAndTheLine) {
  EXPECT_EQ(errorOf("# header\n\n0 0\n10 0\n10 10\n\nabc 5\n"), ": line 7: 'abc' is not a number");
  EXPECT_EQ(errorOf("0 0\n10 x\n"), ": line 2: 'x' is not a number");
  EXPECT_EQ(errorOf("0 0\n0x10 5\n"), ": line 2: '0x10' is not a number");
  EXPECT_EQ(errorOf("0 0\n1.5.3 5\n"), ": line 2: '1.5.3' is not a number");
  EXPECT_EQ(errorOf("0 0\n5 1e3mm\n"), ": line 2: '1e3mm' is not a number");
}

TEST_F(ContourFile, NonFiniteCoordinates) {
  EXPECT_EQ(errorOf("0 0\n1e999 0\n0 10\n"), ": line 2: '1e999' is not a finite number");
  EXPECT_EQ(errorOf("0 0\n10 0\nnan 10\n"), ": line 3: 'nan' is not a finite number");
  EXPECT_EQ(errorOf("0 0\n10 0\n10 -inf\n"), ": line 3: '-inf' is not a finite number");
}

TEST_F(ContourFile, WrongFieldCounts) {
  EXPECT_EQ(errorOf("0 0\n1 2 3\n"),
            ": line 2: expected two numbers \"x y\" or \"x,y\", found 3 fields in '1 2 3'");
  EXPECT_EQ(errorOf("0 0\n\n7\n"),
            ": line 3: expected two numbers \"x y\" or \"x,y\", found 1 field in '7'");
  EXPECT_EQ(errorOf("1,,2\n"),
            ": line 1: expected two numbers \"x y\" or \"x,y\", found 3 fields in '1,,2'");
  EXPECT_EQ(errorOf("1,\n"), ": line 1: empty field in '1,'");
  EXPECT_EQ(errorOf("1 2,3\n"), ": line 1: '1 2' is not a number");
}

TEST_F(ContourFile, EmptyFiles) {
  EXPECT_EQ(errorOf(""), ": no vertices (empty contour file)");
  EXPECT_EQ(errorOf("# only a comment\n\n   \n"), ": no vertices (empty contour file)");
}

TEST_F(ContourFile, BinaryJunkIsRejectedWithoutEchoingIt) {
  std::string junk = "0 0\n";
  for (int i = 0; i < 256; ++i) junk += static_cast<char>((i * 37) & 0xff);
  const std::string msg = errorOf(junk);
  EXPECT_EQ(msg.rfind(": line 2: binary data (byte ", 0), 0u) << msg;
  EXPECT_EQ(errorOf(std::string("0 0\n1\0 2\n", 9)),
            ": line 2: binary data (byte 0), not a contour text file");
}

TEST_F(ContourFile, EndlessLinesAndHugeFilesStop) {
  EXPECT_EQ(errorOf("0 0\n" + std::string(100000, '1') + "\n"),
            ": line 2: longer than 4096 characters, not a contour file");
  std::string many;
  for (int i = 0; i <= 50000; ++i) many += std::to_string(i) + " " + std::to_string(i % 7) + "\n";
  EXPECT_EQ(errorOf(many), ": line 50001: more than 50000 vertices; simplify the outline");
}

TEST_F(ContourFile, BadOutlinesNameTheFile) {
  EXPECT_NE(errorOf("0 0\n10 0\n").find("at least 3 distinct vertices"), std::string::npos);
  EXPECT_NE(errorOf("5 5\n5 5\n6 6\n5 5\n").find("at least 3 distinct vertices"),
            std::string::npos);
  EXPECT_NE(errorOf("0 0\n10 10\n20 20\n").find("no area"), std::string::npos);
  EXPECT_NE(errorOf("0 0\n20 20\n20 0\n0 10\n").find("intersects itself"), std::string::npos);
}

TEST_F(ContourFile, MissingDirectoryAndSpecialFiles) {
  const std::string missing = (dir_ / "missing.txt").string();
  try {
    readContourFile(missing);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": no such file");
  }
  try {
    readContourFile(dir_.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir_.string() + ": is a directory, not a file");
  }
  try {
    readContourFile("/dev/zero");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: is not a regular file");
  }
}

TEST_F(ContourFile, ParseTextNamesItsSource) {
  try {
    parseContourText("0 0\n1 1\nfoo 2\n", "duck");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "duck: line 3: 'foo' is not a number");
  }
}

}  // namespace
