// OSMesa renderer: fixed-function GL (two lights, smooth shading, depth test), a 4x
// multisampled framebuffer object blitted into the OSMesa buffer, planar shadows on a
// checkered table, x-ray overlay markers. Link libOSMesa only (docs/libraries.md §OSMesa): it exports
// the gl* entry points itself.
#include "gripsim/render/renderer.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>

#include "gripsim/error.hpp"
#include "gripsim/units.hpp"

namespace gripsim::render {

namespace {

Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3d add(const Vec3d& a, const Vec3d& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3d scale(const Vec3d& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double dot(const Vec3d& a, const Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3d cross3(const Vec3d& a, const Vec3d& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3d& a) { return std::sqrt(dot(a, a)); }
Vec3d normalized(const Vec3d& a) {
  const double n = norm(a);
  return n > 0 ? scale(a, 1.0 / n) : Vec3d{0, 0, 1};
}
Vec3d transformPoint(const Mat4d& m, const Vec3d& p) {
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
          m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}
bool finite(const Vec3d& a) { return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]); }

// A cylinder of radius 1 from z = 0 to z = 1 and a cone of base radius 1 from z = 0 to 1,
// scaled and oriented per arrow.
std::shared_ptr<const RenderMesh> unitCylinder(bool cone) {
  constexpr int n = 20;
  std::vector<Vec3f> v;
  std::vector<std::array<unsigned, 3>> t;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * i / n;
    v.push_back({float(std::cos(a)), float(std::sin(a)), 0.f});
    v.push_back(cone ? Vec3f{0.f, 0.f, 1.f} : Vec3f{float(std::cos(a)), float(std::sin(a)), 1.f});
  }
  const unsigned bottom = unsigned(v.size());
  v.push_back({0.f, 0.f, 0.f});
  const unsigned top = unsigned(v.size());
  v.push_back({0.f, 0.f, 1.f});
  for (int i = 0; i < n; ++i) {
    const unsigned a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % n), b1 = 2 * ((i + 1) % n) + 1;
    if (cone) {
      t.push_back({a0, b0, a1});
    } else {
      t.push_back({a0, b0, b1});
      t.push_back({a0, b1, a1});
      t.push_back({a1, b1, top});
    }
    t.push_back({a0, bottom, b0});
  }
  // Cone sides are smooth (crease 60 deg); the cylinder's caps stay sharp.
  return makeRenderMesh(v, t, 1.0, 60.0);
}

// Frame whose z axis is `dir` (unit), placed at `origin` and scaled by (sxy, sxy, sz).
Mat4d alongAxis(const Vec3d& origin, const Vec3d& dir, double sxy, double sz) {
  const Vec3d helper = std::abs(dir[2]) < 0.9 ? Vec3d{0, 0, 1} : Vec3d{1, 0, 0};
  const Vec3d x = normalized(cross3(helper, dir));
  const Vec3d y = cross3(dir, x);
  return {x[0] * sxy, x[1] * sxy, x[2] * sxy, 0,  y[0] * sxy, y[1] * sxy, y[2] * sxy, 0,
          dir[0] * sz, dir[1] * sz, dir[2] * sz, 0, origin[0], origin[1], origin[2], 1};
}

void drawMesh(const RenderMesh& m) {
  if (m.positions_mm.empty()) return;
  glVertexPointer(3, GL_FLOAT, 0, m.positions_mm.data());
  glNormalPointer(GL_FLOAT, 0, m.normals.data());
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(m.positions_mm.size()));
}

void drawItem(const RenderMesh& mesh, const Mat4d& world_from_mesh) {
  glPushMatrix();
  glMultMatrixd(world_from_mesh.data());
  drawMesh(mesh);
  glPopMatrix();
}

}  // namespace

Mat4d identityMat4() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

std::shared_ptr<const RenderMesh> makeRenderMesh(const std::vector<Vec3f>& vertices,
                                                 const std::vector<std::array<unsigned, 3>>& triangles,
                                                 double scale_to_mm, double crease_deg) {
  auto out = std::make_shared<RenderMesh>();
  // Face normals (area-weighted, unnormalised) and the faces around each vertex.
  std::vector<std::array<unsigned, 3>> tris;
  std::vector<Vec3d> face_n;
  tris.reserve(triangles.size());
  for (const auto& t : triangles) {
    if (t[0] >= vertices.size() || t[1] >= vertices.size() || t[2] >= vertices.size()) continue;
    auto P = [&](unsigned i) {
      return Vec3d{vertices[i][0] * scale_to_mm, vertices[i][1] * scale_to_mm, vertices[i][2] * scale_to_mm};
    };
    const Vec3d n = cross3(sub(P(t[1]), P(t[0])), sub(P(t[2]), P(t[0])));
    if (!(norm(n) > 1e-12) || !std::isfinite(norm(n))) continue;
    tris.push_back(t);
    face_n.push_back(n);
  }
  std::vector<std::vector<unsigned>> faces_of(vertices.size());
  for (unsigned f = 0; f < tris.size(); ++f)
    for (unsigned k = 0; k < 3; ++k) faces_of[tris[f][k]].push_back(f);

  const double cos_crease = std::cos(crease_deg * kPi / 180.0);
  out->positions_mm.reserve(tris.size() * 3);
  out->normals.reserve(tris.size() * 3);
  bool first = true;
  for (unsigned f = 0; f < tris.size(); ++f) {
    const Vec3d nf = normalized(face_n[f]);
    for (unsigned k = 0; k < 3; ++k) {
      const unsigned vi = tris[f][k];
      Vec3d sum{0, 0, 0};
      for (unsigned g : faces_of[vi])
        if (dot(normalized(face_n[g]), nf) >= cos_crease) sum = add(sum, face_n[g]);
      const Vec3d n = normalized(sum);
      const Vec3f p{float(vertices[vi][0] * scale_to_mm), float(vertices[vi][1] * scale_to_mm),
                    float(vertices[vi][2] * scale_to_mm)};
      out->positions_mm.push_back(p);
      out->normals.push_back({float(n[0]), float(n[1]), float(n[2])});
      for (int a = 0; a < 3; ++a) {
        out->min_mm[a] = first ? p[a] : std::min(out->min_mm[a], p[a]);
        out->max_mm[a] = first ? p[a] : std::max(out->max_mm[a], p[a]);
      }
      first = false;
    }
  }
  return out;
}

std::shared_ptr<const RenderMesh> makeBoxMesh(const Vec3d& size_mm) {
  std::vector<Vec3f> v;
  for (int i = 0; i < 8; ++i)
    v.push_back({float((i & 1 ? 0.5 : -0.5) * size_mm[0]), float((i & 2 ? 0.5 : -0.5) * size_mm[1]),
                 float((i & 4 ? 0.5 : -0.5) * size_mm[2])});
  const std::vector<std::array<unsigned, 3>> t = {
      {0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},  // -z, +z
      {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},  // -y, +y
      {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}}; // -x, +x
  return makeRenderMesh(v, t);
}

std::shared_ptr<const RenderMesh> makeSphereMesh(double radius_mm, int segments) {
  segments = std::max(segments, 6);
  const int rings = segments / 2;
  std::vector<Vec3f> v;
  std::vector<std::array<unsigned, 3>> t;
  for (int r = 0; r <= rings; ++r) {
    const double phi = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double th = 2 * kPi * s / segments;
      v.push_back({float(radius_mm * std::sin(phi) * std::cos(th)),
                   float(radius_mm * std::sin(phi) * std::sin(th)), float(radius_mm * std::cos(phi))});
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const unsigned a = r * segments + s, b = r * segments + (s + 1) % segments;
      const unsigned c = a + segments, d = b + segments;
      if (r > 0) t.push_back({a, c, b});
      if (r < rings - 1) t.push_back({b, c, d});
    }
  return makeRenderMesh(v, t, 1.0, 80.0);
}

void RenderScene::bounds(Vec3d* min_mm, Vec3d* max_mm) const {
  bool any = false;
  Vec3d lo{0, 0, 0}, hi{0, 0, 0};
  auto grow = [&](const Vec3d& p) {
    if (!finite(p)) return;
    for (int a = 0; a < 3; ++a) {
      lo[a] = any ? std::min(lo[a], p[a]) : p[a];
      hi[a] = any ? std::max(hi[a], p[a]) : p[a];
    }
    any = true;
  };
  for (const auto& item : items) {
    if (!item.mesh || item.mesh->positions_mm.empty()) continue;
    const auto& m = *item.mesh;
    for (int i = 0; i < 8; ++i)
      grow(transformPoint(item.world_from_mesh, {i & 1 ? m.max_mm[0] : m.min_mm[0],
                                                 i & 2 ? m.max_mm[1] : m.min_mm[1],
                                                 i & 4 ? m.max_mm[2] : m.min_mm[2]}));
  }
  for (const auto& mk : markers) {
    grow(mk.from_mm);
    if (mk.kind == Marker::Kind::Arrow) grow(mk.to_mm);
  }
  if (!any) lo = {-50, -50, 0}, hi = {50, 50, 50};
  *min_mm = lo;
  *max_mm = hi;
}

bool parseCameraPreset(const std::string& name, CameraPreset* out) {
  if (name == "top") *out = CameraPreset::Top;
  else if (name == "oblique") *out = CameraPreset::Oblique;
  else if (name == "side") *out = CameraPreset::Side;
  else return false;
  return true;
}

Camera Camera::framing(CameraPreset preset, const Vec3d& min_mm, const Vec3d& max_mm, double aspect) {
  std::vector<Vec3d> corners;
  for (int i = 0; i < 8; ++i)
    corners.push_back({i & 1 ? max_mm[0] : min_mm[0], i & 2 ? max_mm[1] : min_mm[1], i & 4 ? max_mm[2] : min_mm[2]});
  return framing(preset, corners, aspect);
}

Camera Camera::framing(CameraPreset preset, const std::vector<Vec3d>& points_mm, double aspect) {
  Camera cam;
  Vec3d dir{0, 0, 1};  // from the target towards the eye
  switch (preset) {
    case CameraPreset::Top: dir = {0, 0, 1}; cam.up = {0, 1, 0}; break;
    case CameraPreset::Oblique: dir = normalized({0.55, -0.8, 0.75}); cam.up = {0, 0, 1}; break;
    case CameraPreset::Side: dir = normalized({0, -1, 0.2}); cam.up = {0, 0, 1}; break;
  }
  const Vec3d fwd = scale(dir, -1);
  const Vec3d right = normalized(cross3(fwd, cam.up));
  const Vec3d up = cross3(right, fwd);
  const double ty = std::tan(cam.fov_y_deg * kPi / 360.0) / 1.06;  // 6 % margin
  const double tx = ty * (aspect > 0 ? aspect : 1.0);
  // In camera axes (r, u, w = depth) a point is inside the frustum of an eye at (er, eu, ew)
  // when |r - er| <= tx (w - ew) and |u - eu| <= ty (w - ew): linear in the eye, so the
  // extreme points along the four side planes give the nearest eye that sees them all.
  double A = -1e300, B = 1e300, C = -1e300, D = 1e300, wsum = 0;
  int n = 0;
  for (const auto& p : points_mm) {
    if (!finite(p)) continue;
    const double r = dot(p, right), u = dot(p, up), w = dot(p, fwd);
    A = std::max(A, r - tx * w), B = std::min(B, r + tx * w);
    C = std::max(C, u - ty * w), D = std::min(D, u + ty * w);
    wsum += w, ++n;
  }
  if (n == 0) return framing(preset, Vec3d{-50, -50, 0}, Vec3d{50, 50, 50}, aspect);
  const double er = 0.5 * (A + B), eu = 0.5 * (C + D);
  const double wmean = wsum / n;
  // A single point (or a degenerate set) still gets a sensible 10 mm wide view.
  const double ew = std::min({0.5 * (B - A) / tx, 0.5 * (D - C) / ty, wmean - 10.0 / ty});
  cam.eye_mm = add(add(scale(right, er), scale(up, eu)), scale(fwd, ew));
  cam.target_mm = add(cam.eye_mm, scale(fwd, wmean - ew));
  return cam;
}

// --- Drawing steps of Renderer::render ----------------------------------------------------

namespace {

// The key light, fixed in the world high above front-left; it also casts the table shadows.
const Vec3d kKeyLightDir = normalized({-0.35, -0.45, 1.0});
const GLfloat kMaterialSpecular[] = {0.4f, 0.4f, 0.4f, 1.f};
const GLfloat kNoSpecular[] = {0, 0, 0, 1};

// The meshes markers are drawn with, scaled and placed per marker.
struct MarkerMeshes {
  std::shared_ptr<const RenderMesh> cylinder = unitCylinder(false), cone = unitCylinder(true),
                                    sphere = makeSphereMesh(1.0, 16);
};

bool usableCamera(const Camera& camera) {
  return finite(camera.eye_mm) && finite(camera.target_mm) && finite(camera.up) &&
         !(norm(sub(camera.eye_mm, camera.target_mm)) < 1e-6) && camera.fov_y_deg > 1 && camera.fov_y_deg < 170;
}

// The scene's extent and the checkered table around it, for the table and the clipping planes.
struct Extent {
  Vec3d lo, hi;                      // the scene's bounds
  double cell, tx0, tx1, ty0, ty1;   // table squares and the table's sides
  double tz;                         // the table's height
};

Extent sceneExtent(const RenderScene& scene) {
  Extent e;
  scene.bounds(&e.lo, &e.hi);
  const Vec3d &lo = e.lo, &hi = e.hi;
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 10.0});
  const double margin = 0.5 * span + 60.0;
  e.cell = scene.checker_mm > 0 ? scene.checker_mm : 20.0;
  e.tx0 = std::floor((lo[0] - margin) / e.cell) * e.cell, e.tx1 = std::ceil((hi[0] + margin) / e.cell) * e.cell;
  e.ty0 = std::floor((lo[1] - margin) / e.cell) * e.cell, e.ty1 = std::ceil((hi[1] + margin) / e.cell) * e.cell;
  e.tz = scene.table_z_mm;
  return e;
}

// Loads the projection (near and far planes from the distance to the scene, table included)
// and the view; returns the view matrix.
Mat4d loadCamera(const Camera& camera, const Extent& e, double aspect) {
  const Vec3d fwd = normalized(sub(camera.target_mm, camera.eye_mm));
  double dmin = 1e30, dmax = 0;
  for (int i = 0; i < 8; ++i) {
    const Vec3d c{i & 1 ? std::max(e.hi[0], e.tx1) : std::min(e.lo[0], e.tx0),
                  i & 2 ? std::max(e.hi[1], e.ty1) : std::min(e.lo[1], e.ty0),
                  i & 4 ? e.hi[2] : std::min(e.lo[2], e.tz)};
    const double d = dot(sub(c, camera.eye_mm), fwd);
    dmin = std::min(dmin, d);
    dmax = std::max(dmax, d);
  }
  const double zfar = std::max(dmax * 1.05, 10.0);
  const double znear = std::max(dmin * 0.9, zfar / 2000.0);
  const double fy = std::tan(camera.fov_y_deg * kPi / 360.0) * znear, fx = fy * aspect;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(-fx, fx, -fy, fy, znear, zfar);

  // A look-at, written out since GLU would pull in libGL.
  const Vec3d s = normalized(cross3(fwd, camera.up));
  const Vec3d u = cross3(s, fwd);
  const Mat4d view = {s[0], u[0], -fwd[0], 0, s[1], u[1], -fwd[1], 0, s[2], u[2], -fwd[2], 0,
                      -dot(s, camera.eye_mm), -dot(u, camera.eye_mm), dot(fwd, camera.eye_mm), 1};
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view.data());
  return view;
}

// Two directional lights: the key light, and a fill light riding with the camera from its
// upper right, so that faces turned to the viewer are never black. Then the material and
// the depth test.
void setLightsAndMaterial(const Mat4d& view) {
  const GLfloat key_pos[] = {float(kKeyLightDir[0]), float(kKeyLightDir[1]), float(kKeyLightDir[2]), 0.f};
  const GLfloat fill_pos[] = {0.35f, 0.45f, 1.0f, 0.f};  // eye coordinates
  const GLfloat key_diffuse[] = {0.62f, 0.62f, 0.60f, 1.f}, fill_diffuse[] = {0.42f, 0.43f, 0.46f, 1.f};
  const GLfloat key_spec[] = {0.35f, 0.35f, 0.35f, 1.f}, fill_spec[] = {0.1f, 0.1f, 0.1f, 1.f};
  const GLfloat ambient[] = {0.2f, 0.2f, 0.22f, 1.f};
  glEnable(GL_LIGHTING);
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // meshes of either winding shade correctly
  glEnable(GL_LIGHT1);
  glLoadIdentity();  // the fill light's position is given in eye coordinates
  glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
  glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  glLightfv(GL_LIGHT1, GL_SPECULAR, fill_spec);
  glLoadMatrixd(view.data());
  glEnable(GL_LIGHT0);
  glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, key_spec);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, kMaterialSpecular);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 32.f);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_NORMALIZE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_CULL_FACE);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
}

// The table's checker squares; stencil 1 marks where shadows may fall.
void drawTable(const Extent& e) {
  glEnable(GL_STENCIL_TEST);
  glStencilFunc(GL_ALWAYS, 1, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, kNoSpecular);
  glNormal3f(0, 0, 1);
  glDisableClientState(GL_NORMAL_ARRAY);
  glBegin(GL_QUADS);
  for (double x = e.tx0; x < e.tx1 - 1e-9; x += e.cell)
    for (double y = e.ty0; y < e.ty1 - 1e-9; y += e.cell) {
      const bool dark = (long(std::floor(x / e.cell + 0.5)) + long(std::floor(y / e.cell + 0.5))) & 1;
      if (dark) glColor3f(0.70f, 0.69f, 0.66f);
      else glColor3f(0.79f, 0.78f, 0.75f);
      glVertex3d(x, y, e.tz);
      glVertex3d(x + e.cell, y, e.tz);
      glVertex3d(x + e.cell, y + e.cell, e.tz);
      glVertex3d(x, y + e.cell, e.tz);
    }
  glEnd();
  glEnableClientState(GL_NORMAL_ARRAY);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, kMaterialSpecular);
}

// Planar shadows: every item flattened onto the table along the key light, darkening each
// table pixel at most once (stencil reset to 0 where drawn). Ends the stencil test.
void drawShadows(const RenderScene& scene, double tz) {
  const double lx = kKeyLightDir[0] / kKeyLightDir[2], ly = kKeyLightDir[1] / kKeyLightDir[2];
  const Mat4d flatten = {1, 0, 0, 0, 0, 1, 0, 0, -lx, -ly, 0, 0, lx * tz, ly * tz, tz + 0.05, 1};
  glStencilFunc(GL_EQUAL, 1, 0xff);
  glStencilOp(GL_KEEP, GL_KEEP, GL_ZERO);
  glDisable(GL_LIGHTING);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glColor4f(0.1f, 0.1f, 0.12f, 0.35f);
  glPushMatrix();
  glMultMatrixd(flatten.data());
  for (const auto& item : scene.items)
    if (item.mesh && item.casts_shadow) drawItem(*item.mesh, item.world_from_mesh);
  glPopMatrix();
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glEnable(GL_LIGHTING);
  glDisable(GL_STENCIL_TEST);
}

// Opaque items, then see-through ones far to near without depth writes.
void drawItems(const RenderScene& scene, const Camera& camera) {
  const Vec3d fwd = normalized(sub(camera.target_mm, camera.eye_mm));
  std::vector<std::pair<double, const SceneItem*>> translucent;
  for (const auto& item : scene.items) {
    if (!item.mesh) continue;
    if (item.opacity < 1.0f) {
      const auto& m = *item.mesh;
      const Vec3d mid = transformPoint(item.world_from_mesh, {0.5 * (m.min_mm[0] + m.max_mm[0]),
                                                              0.5 * (m.min_mm[1] + m.max_mm[1]),
                                                              0.5 * (m.min_mm[2] + m.max_mm[2])});
      translucent.push_back({dot(sub(mid, camera.eye_mm), fwd), &item});
      continue;
    }
    glColor3f(item.colour[0], item.colour[1], item.colour[2]);
    drawItem(*item.mesh, item.world_from_mesh);
  }
  if (translucent.empty()) return;
  std::sort(translucent.begin(), translucent.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  // Each see-through item blends only its nearest surface: a depth-only pass first.
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  for (const auto& [depth, item] : translucent) {
    glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
    drawItem(*item->mesh, item->world_from_mesh);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_EQUAL);
    glColor4f(item->colour[0], item->colour[1], item->colour[2], std::max(item->opacity, 0.0f));
    drawItem(*item->mesh, item->world_from_mesh);
    glDepthFunc(GL_LEQUAL);
  }
  glDisable(GL_BLEND);
}

// Every drawable marker once, at the given opacity: points as spheres, arrows as a shaft and a cone.
void drawMarkerPass(const std::vector<Marker>& markers, const MarkerMeshes& meshes, float alpha) {
  for (const auto& mk : markers) {
    if (!finite(mk.from_mm) || !(mk.size_mm > 0)) continue;
    glColor4f(mk.colour[0], mk.colour[1], mk.colour[2], alpha);
    if (mk.kind == Marker::Kind::Point) {
      Mat4d m = identityMat4();
      m[0] = m[5] = m[10] = mk.size_mm;
      m[12] = mk.from_mm[0], m[13] = mk.from_mm[1], m[14] = mk.from_mm[2];
      drawItem(*meshes.sphere, m);
      continue;
    }
    if (!finite(mk.to_mm)) continue;
    const Vec3d d = sub(mk.to_mm, mk.from_mm);
    const double len = norm(d);
    if (len < 1e-6) continue;
    const Vec3d dir = scale(d, 1.0 / len);
    const double r = 0.5 * mk.size_mm, head = std::min(len * 0.45, 4.0 * r);
    drawItem(*meshes.cylinder, alongAxis(mk.from_mm, dir, r, len - head));
    drawItem(*meshes.cone, alongAxis(add(mk.from_mm, scale(dir, len - head)), dir, 2.2 * r, head));
  }
}

// Markers: a faint pass where they are hidden (x-ray), then the normal depth-tested pass.
void drawMarkers(const std::vector<Marker>& markers, const MarkerMeshes& meshes) {
  const GLfloat glow[] = {0.25f, 0.25f, 0.25f, 1.f}, no_glow[] = {0, 0, 0, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, glow);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glDepthFunc(GL_GREATER);
  drawMarkerPass(markers, meshes, 0.45f);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_BLEND);
  drawMarkerPass(markers, meshes, 1.f);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, no_glow);
}

// OSMesa's buffer is RGBA with the first row at the bottom: flip and drop alpha.
io::Image rgbFromOsmesaBuffer(const std::vector<unsigned char>& buffer, int width, int height) {
  io::Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(std::size_t(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    const unsigned char* src = buffer.data() + std::size_t(height - 1 - y) * width * 4;
    std::uint8_t* dst = image.rgb.data() + std::size_t(y) * width * 3;
    for (int x = 0; x < width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return image;
}

}  // namespace

// --- Renderer ---------------------------------------------------------------------------

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // RGBA, bottom-up, what OSMesa renders into
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;
  MarkerMeshes marker_meshes;
  ~Impl() {
    if (ctx) {
      if (fbo) {
        glDeleteFramebuffers(1, &fbo);
        glDeleteRenderbuffers(1, &colour_rb);
        glDeleteRenderbuffers(1, &depth_rb);
      }
      OSMesaDestroyContext(ctx);
    }
  }
};

Renderer::Renderer(int width, int height, int samples)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    failure_ = "bad image size " + std::to_string(width) + "x" + std::to_string(height) +
               " (each side 1..16384 pixels)";
    return;
  }
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 8,
                         OSMESA_PROFILE, OSMESA_COMPAT_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 2, 0};
  impl_->ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!impl_->ctx) impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!impl_->ctx) {
    failure_ = "OSMesa context creation failed";
    return;
  }
  impl_->buffer.assign(std::size_t(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    failure_ = "OSMesaMakeCurrent failed for " + std::to_string(width) + "x" + std::to_string(height);
    return;
  }
  GLint max_w = 0, max_h = 0;
  OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
  OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
  if ((max_w > 0 && width > max_w) || (max_h > 0 && height > max_h)) {
    failure_ = "image size " + std::to_string(width) + "x" + std::to_string(height) +
               " exceeds OSMesa's maximum " + std::to_string(max_w) + "x" + std::to_string(max_h);
    return;
  }
  // Multisampling for clean edges; without it (unsupported), render straight into the buffer.
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples = std::min(samples, int(max_samples));
  if (samples > 1) {
    glGenFramebuffers(1, &impl_->fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
    glGenRenderbuffers(1, &impl_->colour_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, impl_->colour_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, impl_->colour_rb);
    glGenRenderbuffers(1, &impl_->depth_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, impl_->depth_rb);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width, height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, impl_->depth_rb);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glDeleteFramebuffers(1, &impl_->fbo);
      glDeleteRenderbuffers(1, &impl_->colour_rb);
      glDeleteRenderbuffers(1, &impl_->depth_rb);
      impl_->fbo = 0;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  if (glGetError() != GL_NO_ERROR) {
    // A leftover error from the multisample set-up is not fatal; clear it.
    while (glGetError() != GL_NO_ERROR) {}
  }
}

Renderer::~Renderer() = default;

RenderResult Renderer::render(const RenderScene& scene, const Camera& camera) {
  RenderResult res;
  if (!ok()) {
    res.failure = failure_;
    return res;
  }
  if (!usableCamera(camera)) {
    res.failure = "bad camera (eye equals target, non-finite values or fov outside 1..170 deg)";
    return res;
  }
  if (!OSMesaMakeCurrent(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    res.failure = "OSMesaMakeCurrent failed";
    return res;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
  glViewport(0, 0, width_, height_);
  glClearColor(scene.background[0], scene.background[1], scene.background[2], 1.f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

  const Extent extent = sceneExtent(scene);
  setLightsAndMaterial(loadCamera(camera, extent, double(width_) / height_));
  if (scene.table) {
    drawTable(extent);
    drawShadows(scene, extent.tz);
  }
  drawItems(scene, camera);
  if (!scene.markers.empty()) drawMarkers(scene.markers, impl_->marker_meshes);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);

  if (impl_->fbo) {  // resolve the multisampled frame into the OSMesa buffer
    glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  glFinish();
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    res.failure = "OpenGL error " + std::to_string(err) + " while rendering";
    return res;
  }
  res.image = rgbFromOsmesaBuffer(impl_->buffer, width_, height_);
  res.ok = true;
  return res;
}

}  // namespace gripsim::render
