// Meshes seen from above (README "Shapes"): every triangle projected on the xy plane and
// rasterised at about 1/1000 of the object's extent, then the outer contour as for images.
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <opencv2/imgproc.hpp>

#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "io_util.hpp"
#include "silhouette.hpp"

namespace gripsim::io {
namespace {

constexpr double kPixelsAcross = 1000;  // raster resolution: extent / 1000 per pixel
constexpr int kMarginPx = 4;            // background frame around the silhouette
constexpr int kShiftBits = 8;           // sub-pixel precision of the rasteriser
constexpr double kMetresHintMm = 10;    // no object for a Barrett hand is smaller: likely metres

using Triangle = std::array<Vec2, 3>;

// Scene coordinates to the top view: right-handed seen from above the up axis, in mm.
Vec2 topView(const aiVector3D& p, const MeshUnits& units) {
  const double mm = units.mm_per_unit > 0 ? units.mm_per_unit : 1.0;
  if (units.up == 'y') return mm * Vec2(p.x, -p.z);
  if (units.up == 'x') return mm * Vec2(p.y, p.z);
  return mm * Vec2(p.x, p.y);
}

// A scene point's height along the up axis, in mm.
double upHeight(const aiVector3D& p, const MeshUnits& units) {
  const double mm = units.mm_per_unit > 0 ? units.mm_per_unit : 1.0;
  return mm * (units.up == 'y' ? p.y : units.up == 'x' ? p.x : p.z);
}

// Collects the triangles of node and its children, seen from above, and the range of their
// vertices' heights along the up axis.
void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, const MeshUnits& units,
             std::vector<Triangle>* out, double* low_mm, double* high_mm) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines have no area
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        const aiVector3D p = transform * mesh->mVertices[face.mIndices[k]];
        t[k] = topView(p, units);
        const double h = upHeight(p, units);
        *low_mm = std::min(*low_mm, h), *high_mm = std::max(*high_mm, h);
      }
      out->push_back(t);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect(scene, node->mChildren[c], transform, units, out, low_mm, high_mm);
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown format or corrupt file" : s;
}

}  // namespace

Contour readMeshSilhouette(const std::string& path, LoadNotes* notes) {
  return readMeshSilhouette(path, MeshUnits{}, notes);
}

Contour readMeshSilhouette(const std::string& path, const MeshUnits& units, LoadNotes* notes) {
  requireRegularFile(path);
  GRIPSIM_DEMAND(units.up == 'x' || units.up == 'y' || units.up == 'z');
  Assimp::Importer importer;
  // No normal generation: it would split shared vertices and changes nothing seen from above;
  // validation makes assimp reject out-of-range indices instead of handing them to us.
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                        aiProcess_ValidateDataStructure);
  if (!scene || !scene->mRootNode)
    throw InputError(path, "cannot read the mesh: " + oneLine(importer.GetErrorString()));
  std::vector<Triangle> tris;
  double low_mm = INFINITY, high_mm = -INFINITY;
  collect(scene, scene->mRootNode, aiMatrix4x4(), units, &tris, &low_mm, &high_mm);
  if (tris.empty()) throw InputError(path, "the mesh contains no triangles");

  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const Triangle& t : tris)
    for (const Vec2& p : t) {
      if (!std::isfinite(p.x()) || !std::isfinite(p.y()))
        throw InputError(path, "the mesh has a non-finite vertex");
      min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
      min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
    }
  const double extent = std::max(max_x - min_x, max_y - min_y);
  if (!(std::min(max_x - min_x, max_y - min_y) > 1e-9 * extent) || extent <= 0)
    throw InputError(path, "the mesh is degenerate: it covers no area seen from above (zero xy extent)");
  // Robotics meshes (URDF, YCB) are in metres: without a unit, a mesh that would make a
  // sensible object in metres gets the hint, as an error when absurd in mm, else as a note.
  const bool looks_metres = units.mm_per_unit == 0 && extent < kMetresHintMm &&
                            detail::objectSizeProblem(extent * 1000).empty();
  if (const std::string problem = detail::objectSizeProblem(extent); !problem.empty())
    throw InputError(path, problem + (looks_metres ? "; pass --mesh-unit m" : ""));
  if (looks_metres && notes) {
    std::ostringstream s;
    s << "only " << extent << " mm across: if the file is in metres, pass --mesh-unit m";
    notes->lines.push_back(s.str());
  }

  const double mm_per_px = extent / kPixelsAcross;
  const int cols = static_cast<int>(std::ceil((max_x - min_x) / mm_per_px)) + 2 * kMarginPx + 1;
  const int rows = static_cast<int>(std::ceil((max_y - min_y) / mm_per_px)) + 2 * kMarginPx + 1;
  cv::Mat mask(rows, cols, CV_8U, cv::Scalar(0));
  const double sub = 1 << kShiftBits;
  // Image y points down: row 0 is the mesh's largest y.
  auto toPx = [&](const Vec2& p) {
    return cv::Point(static_cast<int>(std::lround(((p.x() - min_x) / mm_per_px + kMarginPx) * sub)),
                     static_cast<int>(std::lround(((max_y - p.y()) / mm_per_px + kMarginPx) * sub)));
  };
  for (const Triangle& t : tris) {
    // Walls seen edge-on add no area; rasterising them would only thicken the outline.
    if (std::abs(cross(t[1] - t[0], t[2] - t[0])) <= 1e-12 * extent * extent) continue;
    const cv::Point pts[3] = {toPx(t[0]), toPx(t[1]), toPx(t[2])};
    cv::fillConvexPoly(mask, pts, 3, cv::Scalar(255), cv::LINE_8, kShiftBits);
  }

  const detail::Outline outline = detail::largestOutline(mask, path, notes);
  Contour c = detail::contourFromOutline(
      outline,
      [&](const cv::Point& p) {
        return Vec2(min_x + (p.x - kMarginPx) * mm_per_px, max_y - (p.y - kMarginPx) * mm_per_px);
      },
      path);
  // The object stands on the table with its lowest point: its prism is as tall as the mesh.
  c.height_mm = std::isfinite(high_mm - low_mm) && high_mm > low_mm ? high_mm - low_mm : 0.0;
  return c;
}

}  // namespace gripsim::io
