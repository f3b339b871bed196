// Off-screen rendering of a simple scene with OSMesa (no X server, no GPU): shaded triangle
// meshes on a checkered table, overlay markers, a camera. Generic: it knows nothing of
// Bullet or of the hand; sim/snapshot builds scenes from trial moments.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "gripsim/io/raster.hpp"

namespace gripsim::render {

using Vec3f = std::array<float, 3>;
using Vec3d = std::array<double, 3>;
using Rgb = std::array<float, 3>;        // components in [0, 1]
using Mat4d = std::array<double, 16>;    // column-major 4x4, translation in mm

Mat4d identityMat4();

// A mesh ready to draw: triangles unrolled (three vertices each) with per-vertex normals.
// Normals are averaged over the faces around a vertex whose normals lie within the crease
// angle, so a prism has flat sides and sharp edges while a curved surface looks smooth.
struct RenderMesh {
  std::vector<Vec3f> positions_mm;   // 3 per triangle
  std::vector<Vec3f> normals;        // unit, one per position
  Vec3f min_mm{0, 0, 0}, max_mm{0, 0, 0};  // bounding box in mesh coordinates
  std::size_t triangleCount() const { return positions_mm.size() / 3; }
};
// Builds a RenderMesh from an indexed mesh; scale_to_mm converts its units (1000 for metres).
// Degenerate triangles and out-of-range indices are dropped.
std::shared_ptr<const RenderMesh> makeRenderMesh(const std::vector<Vec3f>& vertices,
                                                 const std::vector<std::array<unsigned, 3>>& triangles,
                                                 double scale_to_mm = 1.0, double crease_deg = 35.0);
// Simple solids, in mm, centred on the origin (box) or standing on z = 0 along +z (cylinder).
std::shared_ptr<const RenderMesh> makeBoxMesh(const Vec3d& size_mm);
std::shared_ptr<const RenderMesh> makeSphereMesh(double radius_mm, int segments = 16);

struct SceneItem {
  std::shared_ptr<const RenderMesh> mesh;
  Mat4d world_from_mesh = identityMat4();  // column-major, translation in mm
  Rgb colour{0.7f, 0.7f, 0.7f};
  bool casts_shadow = true;
  float opacity = 1.0f;  // < 1: drawn see-through after the opaque items (a hand over the object)
};

// Overlay markers drawn on top of the shaded scene (depth-tested, unlit-ish bright colours).
struct Marker {
  enum class Kind { Point, Arrow };
  Kind kind = Kind::Point;
  Vec3d from_mm{0, 0, 0};    // the point, or the arrow's tail
  Vec3d to_mm{0, 0, 0};      // the arrow's head (ignored for points)
  Rgb colour{1.0f, 0.1f, 0.1f};
  double size_mm = 4.0;      // point radius, or arrow shaft radius x 2
};

struct RenderScene {
  std::vector<SceneItem> items;
  std::vector<Marker> markers;
  bool table = true;              // checkered ground plane at z = table_z_mm, with shadows
  double table_z_mm = 0.0;
  double checker_mm = 20.0;       // side of a checker square
  Rgb background{0.93f, 0.95f, 0.98f};
  // Bounding box of the items in world mm (markers included), for framing cameras.
  void bounds(Vec3d* min_mm, Vec3d* max_mm) const;
};

enum class CameraPreset { Top, Oblique, Side };
// "top", "oblique", "side"; returns false for an unknown name.
bool parseCameraPreset(const std::string& name, CameraPreset* out);

struct Camera {
  Vec3d eye_mm{0, -400, 300};
  Vec3d target_mm{0, 0, 0};
  Vec3d up{0, 0, 1};
  double fov_y_deg = 35.0;
  // A preset camera framing the box [min_mm, max_mm] for an image of the given aspect ratio
  // (width / height), with a small margin.
  static Camera framing(CameraPreset preset, const Vec3d& min_mm, const Vec3d& max_mm,
                        double aspect);
  // The same framing every point tightly (the nearest eye that sees them all, centred).
  static Camera framing(CameraPreset preset, const std::vector<Vec3d>& points_mm, double aspect);
};

struct RenderResult {
  bool ok = false;
  std::string failure;            // why it failed, when !ok
  io::Image image;
};

// One OSMesa context with its buffer. A failure (no context, a bad size) is reported in the
// result, never thrown: a snapshot that cannot be rendered is marked, the program goes on.
// One Renderer per thread (OSMesa binds a context to the calling thread).
class Renderer {
public:
  // samples > 1: multisampled anti-aliasing (llvmpipe: about 3x the cost of a plain frame,
  // see results/bench); 1 renders straight into the OSMesa buffer.
  Renderer(int width = 640, int height = 480, int samples = 1);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  bool ok() const { return failure_.empty(); }
  const std::string& failure() const { return failure_; }
  int width() const { return width_; }
  int height() const { return height_; }

  RenderResult render(const RenderScene& scene, const Camera& camera);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  std::string failure_;
};

}  // namespace gripsim::render
