// Silhouette images: the real MPEG-7 silhouettes, synthetic images with known answers, and
// every kind of bad image.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "contour_measures.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/polygon.hpp"
#include "scratch_dir.hpp"

namespace fs = std::filesystem;
using gripsim::Contour;
using gripsim::InputError;
using gripsim::kPi;
using gripsim::io::ImageScale;
using gripsim::io::LoadNotes;
using gripsim::io::readSilhouetteImage;

using gripsim::testing::longestSide;
namespace {

ImageScale sizeMm(double s) { return ImageScale{0, s}; }
ImageScale mmPerPx(double s) { return ImageScale{s, 0}; }

bool anyNoteContains(const LoadNotes& notes, const std::string& s) {
  return std::any_of(notes.lines.begin(), notes.lines.end(),
                     [&](const std::string& l) { return l.find(s) != std::string::npos; });
}

class Image : public gripsim::testing::ScratchDirTest {
protected:
  std::string save(const std::string& name, const cv::Mat& img) const {
    const std::string p = path(name);
    EXPECT_TRUE(cv::imwrite(p, img));
    return p;
  }
  // The problem part of the InputError loading path throws ("" when none).
  static std::string problemOf(const std::string& path, const ImageScale& scale) {
    try {
      readSilhouetteImage(path, scale, nullptr);
    } catch (const InputError& e) {
      EXPECT_EQ(e.source(), path);
      return e.problem();
    }
    return "";
  }
};

const std::string kMpeg7 = std::string(GRIPSIM_TEST_DATA) + "/mpeg7";

TEST_F(Image, EveryMpeg7SilhouetteLoadsAt150mm) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kMpeg7)) {
    if (entry.path().extension() != ".png") continue;
    ++count;
    const std::string p = entry.path().string();
    LoadNotes notes;
    const Contour c = readSilhouetteImage(p, sizeMm(150), &notes);
    EXPECT_NEAR(longestSide(c), 150, 1.5) << p;
    EXPECT_GT(c.area_mm2, 0) << p;
    EXPECT_GT(gripsim::polygonArea(c.vertices), 0) << p << " is not counter-clockwise";
    EXPECT_GE(c.vertices.size(), 4u) << p;
    EXPECT_LT(c.vertices.size(), 3000u) << p << ": collinear runs were not dropped";
  }
  EXPECT_EQ(count, 32);
}

TEST_F(Image, CupHandleBecomesAHoleWhenClosed) {
  // In cup-1 the handle's lower end stops 3 px short of the body (x 297-299, y < 260), so
  // the space inside the handle is open to the outside: no hole.
  LoadNotes open_notes;
  const Contour open_cup = readSilhouetteImage(kMpeg7 + "/cup-1.png", sizeMm(150), &open_notes);
  EXPECT_TRUE(open_notes.lines.empty()) << open_notes.lines.front();
  // Closing the gap encloses it: the hole is noted and ignored, the area grows by the channel.
  cv::Mat cup = cv::imread(kMpeg7 + "/cup-1.png", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(cup.empty());
  cv::rectangle(cup, {294, 250}, {304, 258}, cv::Scalar(255), cv::FILLED);
  LoadNotes notes;
  const Contour closed = readSilhouetteImage(save("cup-closed.png", cup), sizeMm(150), &notes);
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "1 hole ignored: the outer contour is the grasping contour");
  EXPECT_GT(closed.area_mm2, open_cup.area_mm2);
}

TEST_F(Image, DiskAreaAndScale) {
  // White disk on black, radius 200 px at 0.25 mm/px: radius 50 mm.
  cv::Mat img(500, 600, CV_8U, cv::Scalar(0));
  cv::circle(img, {300, 250}, 200, cv::Scalar(255), cv::FILLED);
  LoadNotes notes;
  const Contour c = readSilhouetteImage(save("disk.png", img), mmPerPx(0.25), &notes);
  EXPECT_NEAR(c.area_mm2, kPi * 50 * 50, 0.01 * kPi * 50 * 50);
  EXPECT_NEAR(longestSide(c), 100, 1.0);
  EXPECT_TRUE(notes.lines.empty());
  // y flipped: the image centre row maps to y = (rows - 1 - 250) * 0.25.
  EXPECT_NEAR(c.centroid_mm.x(), 300 * 0.25, 0.05);
  EXPECT_NEAR(c.centroid_mm.y(), (499 - 250) * 0.25, 0.05);
  EXPECT_LT(c.vertices.size(), 600u);
}

TEST_F(Image, DarkObjectOnWhiteAndYFlip) {
  // A dark right triangle on white, its right angle at the image's top-left: in the world
  // (y up) the right angle is at the top-left too, so the centroid lies above the middle.
  cv::Mat img(300, 300, CV_8UC3, cv::Scalar(240, 240, 240));
  const std::vector<cv::Point> tri = {{50, 50}, {250, 50}, {50, 250}};
  cv::fillConvexPoly(img, tri, cv::Scalar(30, 20, 10));
  const Contour c = readSilhouetteImage(save("tri.jpg", img), sizeMm(100), nullptr);
  EXPECT_NEAR(c.area_mm2, 5000, 0.02 * 5000);
  EXPECT_NEAR(longestSide(c), 100, 1.0);
  // 0.5 mm/px: x = 0.5 px, y = 0.5 (299 - row); the right angle at (25, 124.5) mm.
  EXPECT_NEAR(c.centroid_mm.x(), 25 + 100.0 / 3, 0.5);
  EXPECT_NEAR(c.centroid_mm.y(), 124.5 - 100.0 / 3, 0.5);
}

TEST_F(Image, TransparentBackgroundAndSixteenBits) {
  // An icon-style silhouette: black everywhere, the object only in the alpha channel.
  cv::Mat rgba(200, 300, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  cv::rectangle(rgba, {50, 40}, {249, 139}, cv::Scalar(0, 0, 0, 255), cv::FILLED);
  const Contour a = readSilhouetteImage(save("alpha.png", rgba), mmPerPx(1), nullptr);
  EXPECT_NEAR(a.area_mm2, 199 * 99, 1e-6);
  // 16-bit grey, object darker than the background.
  cv::Mat deep(200, 300, CV_16U, cv::Scalar(60000));
  cv::rectangle(deep, {50, 40}, {249, 139}, cv::Scalar(1000), cv::FILLED);
  const Contour d = readSilhouetteImage(save("deep.png", deep), mmPerPx(1), nullptr);
  EXPECT_NEAR(d.area_mm2, 199 * 99, 1e-6);
}

TEST_F(Image, TakesTheLargestOfSeveralObjects) {
  cv::Mat img(400, 400, CV_8U, cv::Scalar(0));
  cv::rectangle(img, {20, 20}, {219, 119}, cv::Scalar(255), cv::FILLED);  // 200 x 100 px
  cv::circle(img, {300, 300}, 40, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {80, 300}, 10, cv::Scalar(255), cv::FILLED);
  LoadNotes notes;
  const Contour c = readSilhouetteImage(save("blobs.png", img), mmPerPx(0.5), &notes);
  EXPECT_NEAR(longestSide(c), 99.5, 0.01);  // pixel centres 20 .. 219
  EXPECT_NEAR(c.area_mm2, 99.5 * 49.5, 1e-6);
  EXPECT_EQ(c.vertices.size(), 4u);
  EXPECT_TRUE(anyNoteContains(notes, "took the largest of 3 objects"))
      << (notes.lines.empty() ? "no notes" : notes.lines.front());
}

TEST_F(Image, HolesAreNoted) {
  cv::Mat img(300, 300, CV_8U, cv::Scalar(0));
  cv::rectangle(img, {20, 20}, {279, 279}, cv::Scalar(255), cv::FILLED);
  cv::circle(img, {100, 100}, 30, cv::Scalar(0), cv::FILLED);
  cv::circle(img, {200, 200}, 30, cv::Scalar(0), cv::FILLED);
  LoadNotes notes;
  const Contour c = readSilhouetteImage(save("holes.png", img), mmPerPx(0.5), &notes);
  EXPECT_NEAR(c.area_mm2, 129.5 * 129.5, 1e-6) << "holes are not subtracted";
  ASSERT_EQ(notes.lines.size(), 1u);
  EXPECT_EQ(notes.lines[0], "2 holes ignored: the outer contour is the grasping contour");
}

TEST_F(Image, ObjectTouchingTheBorder) {
  cv::Mat img(200, 200, CV_8U, cv::Scalar(0));
  cv::rectangle(img, {0, 50}, {120, 199}, cv::Scalar(255), cv::FILLED);
  const Contour c = readSilhouetteImage(save("border.png", img), mmPerPx(1), nullptr);
  EXPECT_NEAR(c.area_mm2, 120 * 149, 1e-6);
}

TEST_F(Image, ThinPartsAreRemovedWhenTheOutlineWouldTouchItself) {
  // A one-pixel line sticking out of a square makes the pixel-centre boundary visit the
  // line's pixels twice: the loader removes the line and says so.
  cv::Mat img(300, 300, CV_8U, cv::Scalar(0));
  cv::rectangle(img, {50, 50}, {149, 149}, cv::Scalar(255), cv::FILLED);
  cv::line(img, {150, 100}, {280, 100}, cv::Scalar(255), 1);
  // Two squares meeting only at a corner (a diagonal pinch).
  cv::rectangle(img, {150, 150}, {199, 199}, cv::Scalar(255), cv::FILLED);
  LoadNotes notes;
  const Contour c = readSilhouetteImage(save("thin.png", img), mmPerPx(1), &notes);
  EXPECT_NEAR(longestSide(c), 149, 1.0);
  EXPECT_NEAR(c.area_mm2, 99 * 99 + 49 * 49, 0.01 * (99 * 99 + 49 * 49));
  EXPECT_TRUE(anyNoteContains(notes, "thinner than 3 pixels removed"));
}

TEST_F(Image, ScaleMustBeGivenOnceAndBeSensible) {
  cv::Mat img(100, 100, CV_8U, cv::Scalar(0));
  cv::circle(img, {50, 50}, 30, cv::Scalar(255), cv::FILLED);
  const std::string p = save("disk.png", img);
  EXPECT_EQ(problemOf(p, ImageScale{}), "needs --mm-per-px or --size-mm (an image has no scale)");
  EXPECT_EQ(problemOf(p, ImageScale{1, 100}), "needs --mm-per-px or --size-mm, not both");
  EXPECT_EQ(problemOf(p, mmPerPx(-1)), "--mm-per-px must be a positive number");
  EXPECT_EQ(problemOf(p, sizeMm(-5)), "--size-mm must be a positive number");
  EXPECT_EQ(problemOf(p, sizeMm(NAN)), "--size-mm must be a positive number");
  EXPECT_NE(problemOf(p, sizeMm(0.5)).find("absurd scale"), std::string::npos);
  EXPECT_NE(problemOf(p, sizeMm(6000)).find("absurd scale"), std::string::npos);
  EXPECT_NE(problemOf(p, mmPerPx(1000)).find("absurd scale"), std::string::npos);   // 60 m
  EXPECT_NE(problemOf(p, mmPerPx(0.001)).find("absurd scale"), std::string::npos);  // 0.06 mm
  EXPECT_EQ(problemOf(p, mmPerPx(1)), "");
}

TEST_F(Image, EmptyImagesHaveNoObject) {
  const std::string black = save("black.png", cv::Mat(100, 100, CV_8U, cv::Scalar(0)));
  EXPECT_NE(problemOf(black, sizeMm(100)).find("no object"), std::string::npos);
  const std::string white = save("white.png", cv::Mat(100, 100, CV_8U, cv::Scalar(255)));
  EXPECT_NE(problemOf(white, sizeMm(100)).find("no object"), std::string::npos);
  cv::Mat dot(100, 100, CV_8U, cv::Scalar(0));
  dot.at<uchar>(50, 50) = 255;
  EXPECT_NE(problemOf(save("dot.png", dot), sizeMm(100)).find("no object"), std::string::npos);
}

TEST_F(Image, BrokenFilesAreErrors) {
  std::ifstream in(kMpeg7 + "/apple-1.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(png.size(), 200u);
  const std::string truncated = write("truncated.png", png.substr(0, 100));
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(problemOf(truncated, sizeMm(100)), "truncated PNG (no IEND chunk at the end)");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "the decoder must stay quiet";

  // Damaged in the middle, its end intact: libpng complains, the loader alone reports it.
  std::string damaged = png;
  for (size_t i = 40; i < 60; ++i) damaged[i] = static_cast<char>(damaged[i] ^ 0x5a);
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(problemOf(write("damaged.png", damaged), sizeMm(100)),
            "cannot decode the image (truncated or corrupt)");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");

  cv::Mat img(200, 200, CV_8U, cv::Scalar(0));
  cv::circle(img, {100, 100}, 50, cv::Scalar(255), cv::FILLED);
  std::vector<uchar> jpg;
  ASSERT_TRUE(cv::imencode(".jpg", img, jpg));
  const std::string half = write("half.jpg", std::string(jpg.begin(), jpg.begin() + jpg.size() / 2));
  EXPECT_EQ(problemOf(half, sizeMm(100)), "truncated JPEG (no end-of-image marker)");
  const std::string whole = write("whole.jpg", std::string(jpg.begin(), jpg.end()));
  EXPECT_EQ(problemOf(whole, sizeMm(100)), "");

  std::mt19937 rng(7);
  std::string junk(4096, '\0');
  for (char& ch : junk) ch = static_cast<char>(rng() & 0xff);
  EXPECT_EQ(problemOf(write("junk.png", junk), sizeMm(100)),
            "not an image format OpenCV can read");
  EXPECT_EQ(problemOf(write("empty.png", ""), sizeMm(100)),
            "not an image format OpenCV can read");
  EXPECT_EQ(problemOf(path("missing.png"), sizeMm(100)), "no such file");
  EXPECT_EQ(problemOf(dir_.string(), sizeMm(100)), "is a directory, not a file");
}

}  // namespace
