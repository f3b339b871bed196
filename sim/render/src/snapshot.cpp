// Snapshots of a trial's key moments: the hand's visual meshes and the object prism placed at
// the poses runTrial reports, rendered off-screen; and contact sheets of several grips.
#include "gripsim/render/snapshot.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "gripsim/error.hpp"
#include "gripsim/io/raster.hpp"
#include "gripsim/polygon.hpp"

namespace gripsim::render {

namespace {

// Warm object, dark steel-blue hand: distinct from each other and from the grey table.
const Rgb kObjectColour{0.93f, 0.58f, 0.22f};
const Rgb kHandColour{0.55f, 0.60f, 0.70f};
const Rgb kPalmColour{0.45f, 0.50f, 0.60f};
const Rgb kPlannedColour{0.15f, 0.45f, 0.95f};
const Rgb kContactColour{0.9f, 0.1f, 0.1f};
const Rgb kForceColour{0.95f, 0.85f, 0.1f};

Mat4d multiply(const Mat4d& a, const Mat4d& b) {
  Mat4d c{};
  for (int col = 0; col < 4; ++col)
    for (int row = 0; row < 4; ++row) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = s;
    }
  return c;
}

// Column-major, the translation in mm.
Mat4d toMat4dMm(const physics::Transform& t_m) {
  Mat4d out{};
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) out[c * 4 + r] = t_m.rotation.m(r, c);
  for (int r = 0; r < 3; ++r) out[12 + r] = t_m.translation[r] * 1000.0;  // metres to mm
  out[15] = 1;
  return out;
}

Vec3d apply(const Mat4d& m, const Vec3d& p) {
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12], m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

bool finitePose(const Mat4d& m) {
  return std::all_of(m.begin(), m.end(), [](double v) { return std::isfinite(v); });
}

bool wanted(const SnapshotOptions& o, const std::string& moment) {
  return o.moments.empty() || std::find(o.moments.begin(), o.moments.end(), moment) != o.moments.end();
}

}  // namespace

const std::vector<std::string>& trialMomentNames() {
  static const std::vector<std::string> names{"before_closing", "closed", "lifted", "end"};
  return names;
}

std::shared_ptr<const RenderMesh> makePrismMesh(const Contour& contour, double height_mm) {
  const auto& poly = contour.vertices;
  const unsigned n = unsigned(poly.size());
  std::vector<Vec3f> v;
  std::vector<std::array<unsigned, 3>> t;
  // Side walls share the ring vertices, so curved outlines shade smoothly (crease angle).
  for (const auto& p : poly) v.push_back({float(p.x()), float(p.y()), 0.f});
  for (const auto& p : poly) v.push_back({float(p.x()), float(p.y()), float(height_mm)});
  for (unsigned i = 0; i < n; ++i) {
    const unsigned j = (i + 1) % n;
    t.push_back({i, j, n + j});
    t.push_back({i, n + j, n + i});
  }
  // Caps: the convex pieces of the physics body, each a fan (counter-clockwise from above).
  for (const auto& piece : convexPartition(poly)) {
    const unsigned base = unsigned(v.size());
    for (const auto& p : piece) v.push_back({float(p.x()), float(p.y()), float(height_mm)});
    for (const auto& p : piece) v.push_back({float(p.x()), float(p.y()), 0.f});
    const unsigned m = unsigned(piece.size());
    for (unsigned k = 1; k + 1 < m; ++k) {
      t.push_back({base, base + k, base + k + 1});
      t.push_back({base + m, base + m + k + 1, base + m + k});
    }
  }
  return makeRenderMesh(v, t, 1.0, 35.0);
}

SnapshotModels makeSnapshotModels(const physics::HandModel& hand, const Contour& contour, double object_height_mm) {
  SnapshotModels models;
  models.object_height_mm = object_height_mm;
  models.object = makePrismMesh(contour, object_height_mm);
  for (const auto& link : hand.links) {
    if (!link.visual || link.visual->triangles.empty()) continue;
    SnapshotModels::LinkVisual lv;
    lv.mesh = makeRenderMesh(link.visual->vertices_m, link.visual->triangles, 1000.0, 35.0);
    lv.link_from_mesh = toMat4dMm(link.visual_origin);
    models.links[link.name] = lv;
  }
  return models;
}

RenderScene sceneOfMoment(const SnapshotModels& models, const physics::TrialMoment& moment,
                          const Configuration* planned, const SnapshotOptions& options) {
  RenderScene scene;
  Mat4d object_pose = identityMat4();
  bool have_object = false;
  for (const auto& body : moment.bodies) {
    if (!finitePose(body.world_from_body_mm)) continue;  // an exploded trial: skip that body
    if (body.name == "object") {
      object_pose = body.world_from_body_mm;
      have_object = true;
      scene.items.push_back({models.object, object_pose, kObjectColour, true});
      continue;
    }
    const auto it = models.links.find(body.name);
    if (it == models.links.end()) continue;  // the table (drawn by the renderer), the mount
    const bool palm = body.name.find("palm") != std::string::npos;
    const float opacity = options.hand_opacity >= 0 ? float(std::min(options.hand_opacity, 1.0))
                          : options.preset == CameraPreset::Top && !options.camera ? 0.3f : 1.0f;
    // A see-through hand casts no shadow: it would darken the object's outline on the table.
    scene.items.push_back({it->second.mesh, multiply(body.world_from_body_mm, it->second.link_from_mesh),
                           palm ? kPalmColour : kHandColour, opacity >= 1.0f, opacity});
  }
  if (options.overlay_planned && planned && have_object) {
    // The planned contacts on the object as it is now, at mid-height of the prism.
    for (const auto& c : planned->contacts_mm)
      scene.markers.push_back({Marker::Kind::Point, apply(object_pose, {c.x(), c.y(), 0.5 * models.object_height_mm}),
                               {0, 0, 0}, kPlannedColour, 3.5});
  }
  if (options.overlay_contacts) {
    for (const auto& c : moment.contacts) {
      const Vec3d p{c[0], c[1], c[2]}, f{c[3], c[4], c[5]};
      scene.markers.push_back({Marker::Kind::Point, p, {0, 0, 0}, kContactColour, 3.0});
      const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
      if (!(fn > 1e-6) || !std::isfinite(fn)) continue;
      // The arrow ends at the contact, pointing along the force on the object.
      const double len = std::clamp(fn * options.arrow_mm_per_n, 8.0, 60.0);
      const Vec3d tail{p[0] - f[0] / fn * len, p[1] - f[1] / fn * len, p[2] - f[2] / fn * len};
      scene.markers.push_back({Marker::Kind::Arrow, tail, p, kForceColour, 3.0});
    }
  }
  return scene;
}

TrialSnapshotter::TrialSnapshotter(const SnapshotModels& models, SnapshotOptions options,
                                   std::optional<Configuration> planned)
    : models_(models), options_(std::move(options)), planned_(std::move(planned)) {}

physics::MomentObserver TrialSnapshotter::observer() {
  return [this](const physics::TrialMoment& m) {
    if (wanted(options_, m.name)) moments_.push_back(m);
  };
}

std::vector<Snapshot> TrialSnapshotter::render(const std::string& out_dir, const std::string& prefix) const {
  std::vector<Snapshot> out;
  if (moments_.empty()) return out;
  const Configuration* planned = planned_ ? &*planned_ : nullptr;
  std::vector<RenderScene> scenes;
  for (const auto& m : moments_) scenes.push_back(sceneOfMoment(models_, m, planned, options_));

  // One camera for every moment, framing the vertices of all of them, kept within a metre of
  // the first object pose so that a body flung away by an unstable trial cannot shrink the view.
  Vec3d centre{0, 0, 0};
  for (const auto& body : moments_.front().bodies)
    if (body.name == "object" && finitePose(body.world_from_body_mm))
      centre = {body.world_from_body_mm[12], body.world_from_body_mm[13], body.world_from_body_mm[14]};
  std::vector<Vec3d> points;
  auto keep = [&](const Vec3d& p) {
    if (std::abs(p[0] - centre[0]) < 1000 && std::abs(p[1] - centre[1]) < 1000 && std::abs(p[2] - centre[2]) < 1000)
      points.push_back(p);
  };
  for (const auto& s : scenes) {
    for (const auto& item : s.items) {
      const auto& pos = item.mesh->positions_mm;
      const std::size_t stride = std::max<std::size_t>(1, pos.size() / 4000);  // enough to frame
      for (std::size_t i = 0; i < pos.size(); i += stride)
        keep(apply(item.world_from_mesh, {pos[i][0], pos[i][1], pos[i][2]}));
    }
    for (const auto& mk : s.markers) {
      keep(mk.from_mm);
      if (mk.kind == Marker::Kind::Arrow) keep(mk.to_mm);
    }
  }
  const Camera camera = options_.camera ? *options_.camera
                                        : Camera::framing(options_.preset, points,
                                                          double(options_.width) / std::max(options_.height, 1));

  Renderer renderer(options_.width, options_.height, options_.samples);
  for (std::size_t i = 0; i < moments_.size(); ++i) {
    Snapshot snap;
    snap.moment = moments_[i].name;
    snap.time_s = moments_[i].time_s;
    // The object's lowest point, not its frame's origin: a tilted prism's origin can sit high.
    for (const auto& body : moments_[i].bodies)
      if (body.name == "object" && finitePose(body.world_from_body_mm) && models_.object)
        for (const auto& v : models_.object->positions_mm) {
          const double z = apply(body.world_from_body_mm, {v[0], v[1], v[2]})[2];
          if (!(z >= snap.object_z_mm)) snap.object_z_mm = z;  // starts as NaN
        }
    RenderResult r = renderer.render(scenes[i], camera);
    if (!r.ok) {
      snap.failure = r.failure;
    } else {
      snap.image = std::move(r.image);
      snap.ok = true;
      if (!out_dir.empty()) {
        snap.path = out_dir + "/" + prefix + snap.moment + ".png";
        // A snapshot that cannot be written is marked; the others go on.
        try {
          io::writePng(snap.image, snap.path, io::PngCompression::FastRle);
        } catch (const InputError& e) {
          snap.ok = false;
          snap.failure = e.what();
          snap.path.clear();
        }
      }
    }
    out.push_back(std::move(snap));
  }
  return out;
}

io::Image composeContactSheet(const std::vector<SheetCell>& cells, const std::string& heading, int columns,
                              int cell_width) {
  columns = std::max(1, std::min(columns, int(std::max<std::size_t>(cells.size(), 1))));
  cell_width = std::clamp(cell_width, 64, 2048);
  // Cells keep the aspect of the first picture (4:3 when none rendered).
  double aspect = 4.0 / 3.0;
  for (const auto& c : cells)
    if (!c.image.empty()) {
      aspect = double(c.image.width) / c.image.height;
      break;
    }
  const int pic_h = int(std::lround(cell_width / aspect));
  const int caption_h = 44, heading_h = 40, pad = 8;
  const int rows = int((cells.size() + columns - 1) / columns);
  const int W = pad + columns * (cell_width + pad);
  const int H = heading_h + std::max(rows, 1) * (pic_h + caption_h + pad) + pad;
  cv::Mat sheet(H, W, CV_8UC3, cv::Scalar(255, 255, 255));  // RGB order throughout
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  cv::putText(sheet, heading, {pad, 28}, font, 0.8, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int x = pad + int(i % columns) * (cell_width + pad);
    const int y = heading_h + int(i / columns) * (pic_h + caption_h + pad);
    const cv::Rect pic(x, y, cell_width, pic_h);
    const auto& c = cells[i];
    if (!c.image.empty()) {
      cv::Mat src(c.image.height, c.image.width, CV_8UC3, const_cast<std::uint8_t*>(c.image.rgb.data()));
      cv::resize(src, sheet(pic), pic.size(), 0, 0, cv::INTER_AREA);
    } else {
      sheet(pic).setTo(cv::Scalar(235, 235, 235));
      cv::putText(sheet, "not rendered", {x + 10, y + pic_h / 2}, font, 0.6, cv::Scalar(120, 120, 120), 1,
                  cv::LINE_AA);
    }
    cv::rectangle(sheet, pic, cv::Scalar(180, 180, 180), 1);
    cv::putText(sheet, c.title, {x + 2, y + pic_h + 18}, font, 0.5, cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
    const cv::Scalar tone = c.good ? cv::Scalar(20, 130, 40) : cv::Scalar(190, 30, 30);
    cv::putText(sheet, c.caption, {x + 2, y + pic_h + 38}, font, 0.5, tone, 1, cv::LINE_AA);
  }
  io::Image out;
  out.width = W;
  out.height = H;
  out.rgb.assign(sheet.data, sheet.data + std::size_t(W) * H * 3);
  return out;
}

}  // namespace gripsim::render
