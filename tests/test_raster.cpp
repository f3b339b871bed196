// The one Image type and its PNG files: RGB order in memory, standard colours in the file,
// lossless round trips with either compression, InputError naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "gripsim/error.hpp"
#include "gripsim/io/raster.hpp"
#include "scratch_dir.hpp"

using gripsim::InputError;
using gripsim::io::Image;
using gripsim::io::PngCompression;

namespace {

class Raster : public gripsim::testing::ScratchDirTest {};

// 40 x 30: red left half, blue right half, a green top row; a gradient so no two rows match.
Image testImage() {
  Image im;
  im.width = 40;
  im.height = 30;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const std::uint8_t shade = std::uint8_t(4 * y);
      if (y == 0) im.rgb.insert(im.rgb.end(), {0, 255, 0});
      else if (x < 20) im.rgb.insert(im.rgb.end(), {255, shade, shade});
      else im.rgb.insert(im.rgb.end(), {shade, shade, 255});
    }
  return im;
}

}  // namespace

TEST_F(Raster, PngRoundTripIsLosslessWithEitherCompression) {
  const Image im = testImage();
  for (const PngCompression c : {PngCompression::Default, PngCompression::FastRle}) {
    const std::string p = path(c == PngCompression::Default ? "default.png" : "fast.png");
    gripsim::io::writePng(im, p, c);
    const Image back = gripsim::io::readImage(p);
    EXPECT_EQ(back.width, 40);
    EXPECT_EQ(back.height, 30);
    EXPECT_EQ(back.rgb, im.rgb);
  }
  // Same pixels, different bytes: the compression settings reach the encoder.
  EXPECT_NE(gripsim::io::encodePng(im, PngCompression::Default), gripsim::io::encodePng(im, PngCompression::FastRle));
}

TEST_F(Raster, TheFileHasTheImagesColours) {
  // Another reader (OpenCV's, BGR in memory) sees red on the left and green on top.
  const std::string p = path("colours.png");
  gripsim::io::writePng(testImage(), p);
  const cv::Mat m = cv::imread(p, cv::IMREAD_COLOR);
  ASSERT_EQ(m.type(), CV_8UC3);
  EXPECT_EQ(m.at<cv::Vec3b>(10, 5), cv::Vec3b(40, 40, 255));
  EXPECT_EQ(m.at<cv::Vec3b>(10, 30), cv::Vec3b(255, 40, 40));
  EXPECT_EQ(m.at<cv::Vec3b>(0, 5), cv::Vec3b(0, 255, 0));
  // The encoded bytes are the file's bytes.
  std::ifstream in(p, std::ios::binary);
  const std::vector<std::uint8_t> file{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(file, gripsim::io::encodePng(testImage()));
}

TEST_F(Raster, ProblemsAreInputErrorsNamingTheFile) {
  const std::string p = path("x.png");
  try {
    gripsim::io::writePng(Image{}, p);
    FAIL() << "an empty image was written";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), p);
    EXPECT_EQ(e.problem(), "no image to write");
  }
  Image inconsistent = testImage();
  inconsistent.rgb.pop_back();
  EXPECT_THROW(gripsim::io::writePng(inconsistent, p), InputError);
  EXPECT_TRUE(gripsim::io::encodePng(inconsistent).empty());
  EXPECT_FALSE(std::filesystem::exists(p));
  try {
    (void)gripsim::io::readImage(p);
    FAIL() << "read a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), p);
    EXPECT_EQ(e.problem(), "no such image file");
  }
  const std::string junk = write("junk.png", "not a png at all");
  try {
    (void)gripsim::io::readImage(junk);
    FAIL() << "decoded junk";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), junk);
    EXPECT_EQ(e.problem(), "cannot read the image");
  }
}
