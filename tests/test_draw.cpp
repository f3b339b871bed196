// Grip figures: PNGs of the asked size that decode, with ink where the contour is.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "gripsim/error.hpp"
#include "gripsim/io/draw.hpp"
#include "gripsim/io/shape_source.hpp"
#include "temp_dir.hpp"

using namespace gripsim;

namespace {

const Ranking& ranking() {
  static const Ranking r = rankContour(io::builtinShape("shazia"));
  return r;
}

std::string tempPath(const std::string& name) {
  return (gripsim::testing::processTempDir() / ("draw_" + name)).string();
}

int darkest(const io::Image& im, int x, int y, int radius) {
  int best = 255;
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= im.width || yy >= im.height) continue;
      const std::uint8_t* p = &im.rgb[3 * (std::size_t(yy) * im.width + xx)];
      best = std::min<int>(best, std::min({p[0], p[1], p[2]}));
    }
  return best;
}

}  // namespace

TEST(Draw, ConfigurationFigureHasTheAskedSizeAndInkOnTheContour) {
  const Ranking& r = ranking();
  ASSERT_FALSE(r.configs.empty());
  io::DrawStyle style;
  style.width_px = 520;
  style.height_px = 460;
  io::PixelMap map;
  const io::Image im = io::drawConfiguration(r, r.config_order.front(), style, &map);
  ASSERT_EQ(im.width, 520);
  ASSERT_EQ(im.height, 460);
  const std::string path = tempPath("config.png");
  io::writePng(im, path);
  const io::Image back = io::readImage(path);
  std::remove(path.c_str());
  ASSERT_EQ(back.width, 520);
  ASSERT_EQ(back.height, 460);
  EXPECT_EQ(back.rgb, im.rgb);  // PNG is lossless

  // Every contour vertex and edge midpoint lands on drawn (dark) pixels.
  const auto& v = r.contour.vertices;
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (const Vec2& p : {v[i], Vec2(0.5 * (v[i] + v[(i + 1) % v.size()]))}) {
      const Vec2 q = map.toPixel(p);
      ASSERT_GE(q.x(), 0);
      ASSERT_LT(q.x(), im.width);
      ASSERT_GE(q.y(), 0);
      ASSERT_LT(q.y(), im.height);
      EXPECT_LT(darkest(back, int(std::lround(q.x())), int(std::lround(q.y())), 1), 200)
          << "contour point " << p.transpose();
    }
  }
  // The background stays white: the top-right corner holds nothing.
  EXPECT_EQ(darkest(back, im.width - 3, 2, 1), 255);
}

TEST(Draw, ContactSheetAndRegionSpaceSizes) {
  const Ranking& r = ranking();
  std::vector<int> ids(r.config_order.begin(), r.config_order.begin() + std::min<int>(4, r.config_order.size()));
  const io::Image sheet = io::drawContactSheet(r, ids, 2, 300);
  EXPECT_EQ(sheet.width, 600);
  EXPECT_GT(sheet.height, 600);  // two rows of panels plus the title and the legend
  const io::Image space = io::drawRegionSpace(r, clusterConfigurations(r), 300);
  EXPECT_EQ(space.width, 900);
  EXPECT_GT(space.height, 300);
  // Red ink for the local minima (bold red rank numbers).
  bool red = false;
  for (std::size_t i = 0; i + 2 < space.rgb.size(); i += 3)
    red |= space.rgb[i] > 150 && space.rgb[i + 1] < 60 && space.rgb[i + 2] < 60;
  EXPECT_TRUE(red);
}

TEST(Draw, GraspAndRegionFigures) {
  const Ranking& r = ranking();
  io::DrawStyle style;
  style.width_px = 480;
  style.height_px = 400;
  io::PixelMap map;
  const RankedGrasp& best = r.grasps[r.grasp_order.front()];
  const io::Image g = io::drawGrasp(r, best.grasp.id, style, &map);
  ASSERT_EQ(g.width, 480);
  ASSERT_EQ(g.height, 400);
  // The contact points are drawn as black dots.
  for (const Vec2& p : best.grasp.contacts_mm) {
    const Vec2 q = map.toPixel(p);
    EXPECT_LT(darkest(g, int(std::lround(q.x())), int(std::lround(q.y())), 1), 40) << p.transpose();
  }
  const io::Image regions = io::drawRegions(r, style);
  EXPECT_EQ(regions.width, 480);
  EXPECT_EQ(regions.height, 400);
  EXPECT_NE(regions.rgb, g.rgb);
}

TEST(Draw, UnwritablePathIsAnInputError) {
  const io::Image im = io::drawConfiguration(ranking(), ranking().config_order.front());
  EXPECT_THROW(io::writePng(im, "/proc/gripsim_nonexistent/x.png"), InputError);  // even for root
  EXPECT_THROW(io::readImage("/nonexistent-dir/x.png"), InputError);
}
