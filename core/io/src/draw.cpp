// Grip figures like the thesis's figures 2.1(d), 4.1-4.3 and 5.1, and the region-space plot
// of figure 5.7, drawn with OpenCV (anti-aliased, sub-pixel coordinates).
#include "gripsim/io/draw.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "gripsim/format.hpp"
#include "opencv_image.hpp"

namespace gripsim::io {

namespace {

// Colours, BGR.
const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kContour(70, 70, 70);
const cv::Scalar kRegion(200, 130, 30), kAxes(150, 150, 150), kPalm(140, 140, 140);
const cv::Scalar kNormal(40, 150, 40), kForce(40, 40, 215), kForceFocus(200, 90, 0);
const cv::Scalar kCone(150, 210, 150), kTriangle(20, 150, 210);
const cv::Scalar kRealFocus(0, 0, 190), kColF1(0, 140, 255), kColF2(170, 60, 170), kColThumb(120, 110, 0);
constexpr int kShift = 4;  // sub-pixel bits of every drawing call
constexpr double kSub = 1 << kShift;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// World (mm, y up) to pixels (y down) for a rectangle of the image.
struct View {
  double scale = 1;  // px per mm
  Vec2 centre_mm{0, 0};
  cv::Point2d centre_px;
  cv::Point2d px(const Vec2& p) const {
    return {centre_px.x + (p.x() - centre_mm.x()) * scale, centre_px.y - (p.y() - centre_mm.y()) * scale};
  }
  cv::Point sub(const Vec2& p) const {
    const cv::Point2d q = px(p);
    return {int(std::lround(q.x * kSub)), int(std::lround(q.y * kSub))};
  }
};

View fitView(const std::vector<Vec2>& points, const cv::Rect& area) {
  Vec2 lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  View v;
  const Vec2 size = (hi - lo).cwiseMax(Vec2(1, 1));
  v.scale = std::min(area.width / size.x(), area.height / size.y());
  v.centre_mm = 0.5 * (lo + hi);
  v.centre_px = {area.x + area.width / 2.0, area.y + area.height / 2.0};
  return v;
}

void line(cv::Mat& img, const View& v, const Vec2& a, const Vec2& b, const cv::Scalar& c, int t) {
  cv::line(img, v.sub(a), v.sub(b), c, t, cv::LINE_AA, kShift);
}
void dot(cv::Mat& img, const View& v, const Vec2& p, double radius_px, const cv::Scalar& c, int t = -1) {
  cv::circle(img, v.sub(p), int(radius_px * kSub), c, t, cv::LINE_AA, kShift);
}
void arrow(cv::Mat& img, const View& v, const Vec2& from, const Vec2& to, const cv::Scalar& c, int t) {
  cv::arrowedLine(img, v.sub(from), v.sub(to), c, t, cv::LINE_AA, kShift, 0.25);
}
void square(cv::Mat& img, const cv::Point2d& p, double half, const cv::Scalar& c, int t) {
  const cv::Point a(int((p.x - half) * kSub), int((p.y - half) * kSub));
  const cv::Point b(int((p.x + half) * kSub), int((p.y + half) * kSub));
  cv::rectangle(img, a, b, c, t, cv::LINE_AA, kShift);
}
void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, const cv::Scalar& c,
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, c, thickness, cv::LINE_AA);
}
cv::Size textSize(const std::string& s, double scale, int thickness = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &base);
}
void centredText(cv::Mat& img, const std::string& s, cv::Point2d centre, double scale,
                 const cv::Scalar& c, int thickness = 1, bool halo = false) {
  const cv::Size sz = textSize(s, scale, thickness);
  const cv::Point at(int(centre.x - sz.width / 2.0), int(centre.y + sz.height / 2.0));
  // A white halo keeps labels readable where they cross lines.
  if (halo) text(img, s, at, scale, kWhite, thickness + 3);
  text(img, s, at, scale, c, thickness);
}

// Legend entries: a symbol and its label.
struct LegendItem {
  enum Kind { Line, Arrow, Dot, Square, Cross } kind;
  cv::Scalar colour;
  std::string label;
};

std::vector<LegendItem> configurationLegend() {
  using K = LegendItem;
  return {{K::Line, kRegion, "region"},          {K::Arrow, kNormal, "normal N"},
          {K::Arrow, kForce, "finger force F"},  {K::Dot, kForceFocus, "focus C_G"},
          {K::Square, kRealFocus, "real focus C_C"}, {K::Cross, kBlack, "centroid C, axes"},
          {K::Line, kColF1, "F1"},               {K::Line, kColF2, "F2"},
          {K::Line, kColThumb, "thumb T"},       {K::Line, kPalm, "palm"}};
}

std::vector<LegendItem> graspLegend(bool two_finger) {
  using K = LegendItem;
  return {{K::Line, kRegion, "region"},
          {K::Arrow, kNormal, "ideal force N"},
          {K::Line, kCone, "friction cone (criterion mu)"},
          {K::Line, kTriangle, "grasping triangle"},
          {K::Dot, kForceFocus, two_finger ? "triangle centre C_T" : "force focus C_G"},
          {K::Cross, kBlack, "centroid C, axes"}};
}

// Draws the legend in rows wrapped to the band's width (or only measures it when draw is
// false); returns the height it takes.
int drawLegend(cv::Mat& img, const cv::Rect& band, double fs, const std::vector<LegendItem>& items,
               bool draw = true) {
  const int row_h = int(std::ceil(22 * fs / 0.45));
  const int symbol_w = int(26 * fs / 0.45);
  int x = band.x + 6, y = band.y + row_h / 2 + 2;
  auto sub = [](cv::Point2d p) { return cv::Point(int(p.x * kSub), int(p.y * kSub)); };
  for (const auto& it : items) {
    const int w = symbol_w + 6 + textSize(it.label, fs).width + 14;
    if (x + w > band.x + band.width && x > band.x + 6) {
      x = band.x + 6;
      y += row_h;
    }
    if (draw) {
      const cv::Point2d a(x, y), b(x + symbol_w, y), m(x + symbol_w / 2.0, y);
      switch (it.kind) {
        case LegendItem::Line: cv::line(img, sub(a), sub(b), it.colour, 3, cv::LINE_AA, kShift); break;
        case LegendItem::Arrow: cv::arrowedLine(img, sub(a), sub(b), it.colour, 2, cv::LINE_AA, kShift, 0.35); break;
        case LegendItem::Dot: cv::circle(img, sub(m), int(5 * kSub), it.colour, -1, cv::LINE_AA, kShift); break;
        case LegendItem::Square: square(img, m, 4.5, it.colour, -1); break;
        case LegendItem::Cross:
          cv::line(img, sub(m - cv::Point2d(7, 0)), sub(m + cv::Point2d(7, 0)), it.colour, 1, cv::LINE_AA, kShift);
          cv::line(img, sub(m - cv::Point2d(0, 7)), sub(m + cv::Point2d(0, 7)), it.colour, 1, cv::LINE_AA, kShift);
      }
      text(img, it.label, {x + symbol_w + 6, y + textSize("F", fs).height / 2}, fs, kBlack);
    }
    x += w;
  }
  return y + row_h / 2 + 4 - band.y;
}

int legendHeight(int width, double fs, const std::vector<LegendItem>& items) {
  cv::Mat none;
  return drawLegend(none, {0, 0, width, 0}, fs, items, false);
}

// A scale bar of a round length, its right end at `right`.
void scaleBar(cv::Mat& img, const View& v, cv::Point right, double max_px, double fs) {
  double length_mm = 1;
  for (double c : {1.0, 2.0, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0, 200.0, 500.0})
    if (c * v.scale <= max_px) length_mm = c;
  const double len_px = length_mm * v.scale;
  const cv::Point2d b(right.x, right.y), a(right.x - len_px, right.y);
  auto sub = [](cv::Point2d p) { return cv::Point(int(p.x * kSub), int(p.y * kSub)); };
  cv::line(img, sub(a), sub(b), kBlack, 2, cv::LINE_AA, kShift);
  for (const auto& e : {a, b})
    cv::line(img, sub(e - cv::Point2d(0, 5)), sub(e + cv::Point2d(0, 5)), kBlack, 2, cv::LINE_AA, kShift);
  const std::string label = formatFixed(length_mm, 0) + " mm";
  const cv::Size sz = textSize(label, fs);
  text(img, label, {int((a.x + b.x) / 2 - sz.width / 2.0), int(a.y - 9)}, fs, kBlack);
}

// What a grip's figure must show: the contour, the palm centre and the three knuckles.
std::vector<Vec2> gripExtent(const Ranking& r, const Configuration& cfg) {
  std::vector<Vec2> extent = r.contour.vertices;
  // Room for the finger labels beyond the knuckles: a tenth of the object's size.
  const double label_mm = 0.2 * (r.contour.semi_major_mm + r.contour.semi_minor_mm);
  for (int f = 0; f < 3; ++f) {
    const Vec2 k = cfg.palm.toWorld(fingerLine(r.params.configurations.hand, f, cfg.spread_rad).knuckle_mm);
    const Vec2 d = k - cfg.contacts_mm[f];
    extent.push_back(k);
    if (d.norm() > 1e-9) extent.push_back(k + label_mm * d.normalized());
  }
  extent.push_back(cfg.palm.centre_mm);
  return extent;
}

// The object as in figure 2.1(d): contour, numbered regions, centroid C and inertia axes.
void drawObject(cv::Mat& img, const View& v, const Ranking& r, double fs, int thin) {
  const Contour& c = r.contour;
  std::vector<cv::Point> poly;
  for (const auto& p : c.vertices) poly.push_back(v.sub(p));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(242, 242, 242), cv::LINE_AA, kShift);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, kContour, thin, cv::LINE_AA, kShift);
  for (const auto& reg : r.regions) {
    line(img, v, reg.a_mm, reg.b_mm, kRegion, 4 * thin);
    const Vec2 mid = 0.5 * (reg.a_mm + reg.b_mm) - (11 * thin / v.scale) * reg.inward_normal;
    centredText(img, std::to_string(reg.index), v.px(mid), fs * 0.75, kRegion);
  }
  // Inertia axes: the equivalent ellipse's semi-axes through the centroid.
  const Vec2 major = unitFromAngle(c.major_axis_rad), minor = perpLeft(major);
  line(img, v, c.centroid_mm - c.semi_major_mm * major, c.centroid_mm + c.semi_major_mm * major, kAxes, thin);
  line(img, v, c.centroid_mm - c.semi_minor_mm * minor, c.centroid_mm + c.semi_minor_mm * minor, kAxes, thin);
  const double cross_mm = 7 / v.scale;
  line(img, v, c.centroid_mm - cross_mm * Vec2(1, 0), c.centroid_mm + cross_mm * Vec2(1, 0), kBlack, thin);
  line(img, v, c.centroid_mm - cross_mm * Vec2(0, 1), c.centroid_mm + cross_mm * Vec2(0, 1), kBlack, thin);
  const cv::Point2d cp = v.px(c.centroid_mm);
  text(img, "C", {int(cp.x + 5), int(cp.y - 5)}, fs * 0.9, kBlack);
}

double arrowLengthMm(const Contour& c, const View& v) {
  return std::max(0.28 * 0.5 * (c.semi_major_mm + c.semi_minor_mm), 12 / v.scale);
}

void labelNear(cv::Mat& img, const cv::Point2d& p, const std::string& s, double fs, const cv::Scalar& c) {
  centredText(img, s, {p.x + 14, p.y - 12}, fs * 0.85, c, 1, true);
}

// A configuration as in figures 4.3 and 5.1.
void drawGrip(cv::Mat& img, const Ranking& r, const RankedConfiguration& rc, const cv::Rect& area,
              double fs, const std::vector<Vec2>& extent, View* view_out) {
  const Configuration& cfg = rc.config;
  const Grasp& g = r.grasps[cfg.grasp_id].grasp;
  const BarrettGeometry& hand = r.params.configurations.hand;

  std::array<Vec2, 3> knuckle, base;
  for (int f = 0; f < 3; ++f) {
    const FingerLine fl = fingerLine(hand, f, cfg.spread_rad);
    knuckle[f] = cfg.palm.toWorld(fl.knuckle_mm);
    base[f] = cfg.palm.toWorld(fl.base_mm);
  }
  const View v = fitView(extent, area);
  if (view_out) *view_out = v;
  const int thin = std::max(1, int(std::lround(fs / 0.45)));
  drawObject(img, v, r, fs, thin);

  // Hand: palm (spread axes, palm centre, thumb knuckle) and finger lines knuckle -> contact.
  line(img, v, base[kF1], base[kF2], kPalm, 2 * thin);
  line(img, v, cfg.palm.centre_mm, knuckle[kThumb], kPalm, 2 * thin);
  line(img, v, base[kF1], knuckle[kF1], kPalm, 2 * thin);
  line(img, v, base[kF2], knuckle[kF2], kPalm, 2 * thin);
  square(img, v.px(cfg.palm.centre_mm), 3.5 * thin, kPalm, -1);
  const cv::Scalar finger_colour[3] = {kColF1, kColF2, kColThumb};
  const char* finger_label[3] = {"F1", "F2", "T"};
  for (int f = 0; f < 3; ++f) {
    line(img, v, knuckle[f], cfg.contacts_mm[f], finger_colour[f], 2 * thin);
    dot(img, v, knuckle[f], 4.0 * thin, finger_colour[f]);
    const Vec2 away = (knuckle[f] - cfg.contacts_mm[f]).normalized();
    centredText(img, finger_label[f], v.px(knuckle[f] + (16 * thin / v.scale) * away), fs * 1.15,
                finger_colour[f], 2, true);
  }

  // Forces: ideal normals N_i and real finger forces F_i from each contact, into the object.
  const double arrow_mm = arrowLengthMm(r.contour, v);
  for (int f = 0; f < 3; ++f) {
    arrow(img, v, cfg.contacts_mm[f], cfg.contacts_mm[f] + arrow_mm * cfg.normals[f], kNormal, 2 * thin);
    arrow(img, v, cfg.contacts_mm[f], cfg.contacts_mm[f] + arrow_mm * cfg.forces[f], kForce, 2 * thin);
    dot(img, v, cfg.contacts_mm[f], 4.0 * thin, kBlack);
  }
  // Foci: the grasp's force focus C_G and the hand's real focus C_C.
  dot(img, v, g.focus_mm, 5.0 * thin, kForceFocus);
  square(img, v.px(cfg.real_focus_mm), 4.5 * thin, kRealFocus, -1);
}

// A grasp as in figures 4.1 and 4.2.
void drawGraspFeatures(cv::Mat& img, const Ranking& r, const RankedGrasp& rg, const View& v, double fs) {
  const Grasp& g = rg.grasp;
  const int thin = std::max(1, int(std::lround(fs / 0.45)));
  drawObject(img, v, r, fs, thin);
  for (int i = 0; i < 3; ++i) line(img, v, g.contacts_mm[i], g.contacts_mm[(i + 1) % 3], kTriangle, thin);
  const double arrow_mm = arrowLengthMm(r.contour, v);
  const double half_cone = std::atan(r.params.criteria.mu);
  for (int i = 0; i < 3; ++i) {
    for (double side : {-1.0, 1.0})
      line(img, v, g.contacts_mm[i], g.contacts_mm[i] + 1.6 * arrow_mm * rotate(g.normals[i], side * half_cone),
           kCone, thin);
    arrow(img, v, g.contacts_mm[i], g.contacts_mm[i] + arrow_mm * g.normals[i], kNormal, 2 * thin);
    dot(img, v, g.contacts_mm[i], 4.0 * thin, kBlack);
    // P_i outside the object, beyond the contact.
    centredText(img, "P" + std::to_string(i + 1), v.px(g.contacts_mm[i] - (14 * thin / v.scale) * g.normals[i]),
                fs, kBlack, 1, true);
  }
  dot(img, v, g.focus_mm, 5.0 * thin, kForceFocus);
  labelNear(img, v.px(g.focus_mm), g.two_finger ? "C_T" : "C_G", fs, kForceFocus);
}

// The layout every single-grip figure shares: legend band, drawing area, caption band.
struct Layout {
  double fs;
  int margin, caption_y, caption_h;
  cv::Rect area;
};
Layout layout(cv::Mat& img, const std::vector<LegendItem>* legend) {
  Layout l;
  l.fs = 0.45 * std::clamp(img.cols / 640.0, 0.75, 2.5);
  const int legend_h = legend ? legendHeight(img.cols, l.fs, *legend) : 0;
  l.caption_h = int(46 * l.fs / 0.45);
  l.margin = int(18 * l.fs / 0.45);
  if (legend) drawLegend(img, {0, 0, img.cols, legend_h}, l.fs, *legend);
  l.area = cv::Rect(l.margin, legend_h + l.margin, std::max(10, img.cols - 2 * l.margin),
                    std::max(10, img.rows - legend_h - l.caption_h - 2 * l.margin));
  l.caption_y = img.rows - l.caption_h;
  return l;
}

// Caption under the grip (rank and overall quality, as under the thesis's figures), scale bar.
void caption(cv::Mat& img, const Layout& l, const View& v, const std::string& title, const std::string& detail) {
  text(img, title, {l.margin, l.caption_y + int(l.caption_h * 0.45)}, l.fs * 1.25, kBlack, 2);
  text(img, detail, {l.margin, l.caption_y + int(l.caption_h * 0.85)}, l.fs * 0.85, kContour);
  scaleBar(img, v, {img.cols - l.margin, l.caption_y + int(l.caption_h * 0.6)}, 0.3 * img.cols, l.fs);
}

void drawConfigurationInto(cv::Mat& img, const Ranking& r, int config_id, bool legend,
                           const std::vector<Vec2>& extent, PixelMap* map) {
  const RankedConfiguration& rc = r.configs.at(config_id);
  const auto items = configurationLegend();
  const Layout l = layout(img, legend ? &items : nullptr);
  View v;
  drawGrip(img, r, rc, l.area, l.fs, extent, &v);
  if (map) *map = {v.scale, v.centre_mm, {v.centre_px.x, v.centre_px.y}};
  const Configuration& cfg = rc.config;
  std::ostringstream sub;
  sub << "config " << cfg.id << ", grasp " << cfg.grasp_id << (cfg.two_finger ? ", two-finger" : "")
      << ", spread " << formatFixed(cfg.spread_rad * 180 / kPi, 0) << " deg";
  caption(img, l, v, "#" + std::to_string(rc.rank) + "  Q = " + formatFixed(rc.quality, 2), sub.str());
}

}  // namespace

Image drawConfiguration(const Ranking& r, int config_id, const DrawStyle& style, PixelMap* map) {
  cv::Mat img(std::max(64, style.height_px), std::max(64, style.width_px), CV_8UC3, kWhite);
  drawConfigurationInto(img, r, config_id, style.legend, gripExtent(r, r.configs.at(config_id).config),
                        map);
  return imageOfBgrMat(img);
}

Image drawGrasp(const Ranking& r, int grasp_id, const DrawStyle& style, PixelMap* map) {
  cv::Mat img(std::max(64, style.height_px), std::max(64, style.width_px), CV_8UC3, kWhite);
  const RankedGrasp& rg = r.grasps.at(grasp_id);
  const auto items = graspLegend(rg.grasp.two_finger);
  const Layout l = layout(img, style.legend ? &items : nullptr);
  const View v = fitView(r.contour.vertices, l.area);
  drawGraspFeatures(img, r, rg, v, l.fs);
  if (map) *map = {v.scale, v.centre_mm, {v.centre_px.x, v.centre_px.y}};
  std::ostringstream sub;
  sub << "grasp " << rg.grasp.id << (rg.grasp.two_finger ? " (two-finger)" : "") << ", regions "
      << rg.grasp.regions[0] << ", " << rg.grasp.regions[1] << ", " << rg.grasp.regions[2] << "; "
      << rg.config_ids.size() << " configurations";
  caption(img, l, v, "grasp #" + std::to_string(rg.rank) + "  Q = " + formatFixed(rg.quality, 2), sub.str());
  return imageOfBgrMat(img);
}

Image drawRegions(const Ranking& r, const DrawStyle& style) {
  cv::Mat img(std::max(64, style.height_px), std::max(64, style.width_px), CV_8UC3, kWhite);
  using K = LegendItem;
  const std::vector<LegendItem> items{{K::Line, kRegion, "grasping region (index)"},
                                      {K::Cross, kBlack, "centroid C, inertia axes"}};
  const Layout l = layout(img, style.legend ? &items : nullptr);
  const View v = fitView(r.contour.vertices, l.area);
  drawObject(img, v, r, l.fs, std::max(1, int(std::lround(l.fs / 0.45))));
  caption(img, l, v, r.contour.name + ": " + std::to_string(r.regions.size()) + " grasping regions",
          formatFixed(r.contour.area_mm2, 0) + " mm2, " + std::to_string(r.contour.vertices.size()) + " vertices");
  return imageOfBgrMat(img);
}

Image drawContactSheet(const Ranking& r, const std::vector<int>& config_ids, int columns, int panel_px) {
  columns = std::max(1, std::min<int>(columns, std::max<std::size_t>(1, config_ids.size())));
  panel_px = std::max(96, panel_px);
  const int rows = std::max<int>(1, (int(config_ids.size()) + columns - 1) / columns);
  const int width = columns * panel_px;
  const double fs = 0.45 * std::clamp(panel_px / 640.0 * 1.6, 0.6, 2.0);
  const auto items = configurationLegend();
  const int legend_h = legendHeight(width, fs, items);
  const int title_h = int(30 * fs / 0.45);
  cv::Mat img(title_h + legend_h + rows * panel_px, width, CV_8UC3, kWhite);
  text(img, r.contour.name + ": best " + std::to_string(config_ids.size()) + " of " +
                std::to_string(r.configs.size()) + " configurations",
       {8, int(title_h * 0.75)}, fs * 1.2, kBlack, 2);
  drawLegend(img, {0, title_h, width, legend_h}, fs, items);
  // One scale for every panel, so that the grips compare at a glance.
  std::vector<Vec2> extent;
  for (int id : config_ids) {
    const auto e = gripExtent(r, r.configs.at(id).config);
    extent.insert(extent.end(), e.begin(), e.end());
  }
  for (std::size_t i = 0; i < config_ids.size(); ++i) {
    const cv::Rect cell(int(i % columns) * panel_px, title_h + legend_h + int(i / columns) * panel_px,
                        panel_px, panel_px);
    cv::Mat panel = img(cell);
    drawConfigurationInto(panel, r, config_ids[i], false, extent, nullptr);
    cv::rectangle(img, cell, cv::Scalar(210, 210, 210), 1);
  }
  return imageOfBgrMat(img);
}

namespace {

// A vertical axis label, rotated, its left edge at x and its middle at centre_y (left out where
// it would not fit).
void verticalLabel(cv::Mat& img, const std::string& s, double fs, int x, double centre_y) {
  const cv::Size sz = textSize(s, fs);
  cv::Mat label(sz.height + 8, sz.width + 4, CV_8UC3, kWhite);
  text(label, s, {2, sz.height + 2}, fs, kBlack);
  cv::Mat rotated;
  cv::rotate(label, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int y = int(centre_y - rotated.rows / 2.0);
  if (y >= 0 && y + rotated.rows <= img.rows) rotated.copyTo(img(cv::Rect(x, y, rotated.cols, rotated.rows)));
}

}  // namespace

Image drawRegionSpace(const Ranking& r, const ClusterResult& clusters, int panel_px) {
  panel_px = std::max(160, panel_px);
  const int n = std::max<int>(1, int(r.regions.size()));
  const double fs = 0.45 * std::clamp(panel_px / 420.0, 0.7, 2.0);
  const int title_h = int(52 * fs / 0.45);
  cv::Mat img(title_h + panel_px, 3 * panel_px, CV_8UC3, kWhite);
  std::ostringstream title;
  title << r.contour.name << ": region space of " << r.configs.size() << " configurations, "
        << clusters.num_clusters << " chain clusters, " << clusters.num_minima << " local minima ("
        << formatFixed(clusters.minima_percent, 1) << "%, bold red)";
  text(img, title.str(), {8, int(title_h * 0.42)}, fs * 1.05, kBlack, 1);
  text(img, "number: best overall rank in the cell (+k: more behind it); tint: chain cluster; regions wrap around", {8, int(title_h * 0.85)},
       fs * 0.85, kContour);

  const int axes[3][2] = {{kF1, kF2}, {kF1, kThumb}, {kF2, kThumb}};
  const char* names[3] = {"F1 region", "F2 region", "thumb region"};
  const int margin_l = int(44 * fs / 0.45), margin_b = int(40 * fs / 0.45), margin_t = 8, margin_r = 10;
  const double cell = std::min(panel_px - margin_l - margin_r, panel_px - margin_t - margin_b) / double(n);
  const int tick_every = std::max(1, int(std::ceil(18 * fs / 0.45 / cell)));

  for (int k = 0; k < 3; ++k) {
    const int ox = k * panel_px + margin_l, oy = title_h + margin_t;
    auto cellRect = [&](int i, int j) {  // i along x, j along y (upwards)
      return cv::Rect2d(ox + i * cell, oy + (n - 1 - j) * cell, cell, cell);
    };
    // Collect each cell's configurations (rank order).
    std::map<std::pair<int, int>, std::vector<int>> items;
    for (std::size_t i = 0; i < r.config_order.size(); ++i) {
      const auto& reg = r.configs[r.config_order[i]].config.regions;
      items[{reg[axes[k][0]], reg[axes[k][1]]}].push_back(int(i));
    }
    for (const auto& [ij, list] : items) {
      const int cl = clusters.cluster[list.front()];
      // Distinct light tints per cluster: golden-ratio hues.
      cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(std::fmod(cl * 0.618034, 1.0) * 180, 60, 255)), bgr;
      cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
      const cv::Vec3b t = bgr.at<cv::Vec3b>(0, 0);
      const cv::Rect2d rc = cellRect(ij.first, ij.second);
      cv::rectangle(img, cv::Rect(int(rc.x), int(rc.y), int(std::ceil(rc.width)), int(std::ceil(rc.height))),
                    cv::Scalar(t[0], t[1], t[2]), -1);
    }
    // Grid and axes.
    for (int i = 0; i <= n; ++i) {
      const cv::Scalar grid = i % tick_every == 0 ? cv::Scalar(200, 200, 200) : cv::Scalar(232, 232, 232);
      cv::line(img, {int(ox + i * cell), oy}, {int(ox + i * cell), int(oy + n * cell)}, grid, 1);
      cv::line(img, {ox, int(oy + i * cell)}, {int(ox + n * cell), int(oy + i * cell)}, grid, 1);
    }
    cv::rectangle(img, cv::Rect(ox, oy, int(n * cell), int(n * cell)), kContour, 1);
    for (int i = 0; i < n; i += tick_every) {
      centredText(img, std::to_string(i), {ox + (i + 0.5) * cell, oy + n * cell + 10 * fs / 0.45}, fs * 0.8, kContour);
      const std::string s = std::to_string(i);
      text(img, s, {ox - 6 - textSize(s, fs * 0.8).width, int(oy + (n - 1 - i + 0.5) * cell + 4)}, fs * 0.8, kContour);
    }
    centredText(img, names[axes[k][0]], {ox + n * cell / 2, oy + n * cell + 28 * fs / 0.45}, fs, kBlack);
    verticalLabel(img, names[axes[k][1]], fs, k * panel_px + 2, oy + n * cell / 2);
    // Ranks: local minima bold red; several configurations in a cell share it.
    for (const auto& [ij, list] : items) {
      struct Token {
        std::string s;
        bool bold;
      };
      // The cell's best rank; "+k" for the k others behind it in the projection (red when
      // one of them is a local minimum).
      std::vector<Token> tokens{{std::to_string(list.front() + 1), bool(clusters.local_minimum[list.front()])}};
      if (list.size() > 1) {
        bool hidden_minimum = false;
        for (std::size_t q = 1; q < list.size(); ++q) hidden_minimum |= clusters.local_minimum[list[q]];
        tokens.push_back({"+" + std::to_string(list.size() - 1), hidden_minimum});
      }
      const cv::Rect2d rc = cellRect(ij.first, ij.second);
      double scale = fs * 0.9;
      auto width = [&](double sc) {
        double w = 0;
        for (std::size_t q = 0; q < tokens.size(); ++q)
          w += textSize(tokens[q].s, q == 0 ? sc : sc * 0.7, tokens[q].bold && q == 0 ? 2 : 1).width + 1;
        return w;
      };
      if (width(scale) > rc.width * 0.92) scale = std::max(0.25, scale * rc.width * 0.92 / width(scale));
      double x = rc.x + (rc.width - width(scale)) / 2;
      const int y = int(rc.y + rc.height / 2 + textSize("0", scale).height / 2.0);
      for (std::size_t q = 0; q < tokens.size(); ++q) {
        const Token& t = tokens[q];
        const double sc = q == 0 ? scale : scale * 0.7;  // the "+k" smaller, as an index
        text(img, t.s, {int(x), q == 0 ? y : y - int(textSize("0", scale).height * 0.35)}, sc,
             t.bold ? kRealFocus : kContour, t.bold && q == 0 ? 2 : 1);
        x += textSize(t.s, sc, t.bold && q == 0 ? 2 : 1).width + 1;
      }
    }
  }
  return imageOfBgrMat(img);
}

}  // namespace gripsim::io
