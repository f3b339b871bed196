// Generates models/barrett (docs/design.md §Hand, §Barrett geometry): a URDF of the BH8 with its
// spread, proximal and distal joints where BarrettGeometry puts them, and one convex mesh per
// link whose uniform-density mass properties become the URDF inertials.
#include "hand_description.hpp"

#include <Eigen/Geometry>  // cross()
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "gripsim/format.hpp"
#include "gripsim/io/files.hpp"
#include "gripsim/units.hpp"

namespace gripsim::hand {
namespace {


// Ten significant digits (the files are the source, so they need not round-trip); no "-0",
// round-off below 1e-15 shown as 0.
std::string num(double v) { return formatSignificant(std::abs(v) < 1e-15 ? 0.0 : v, 10); }

// A convex solid lofted along its link's x axis through rectangular sections.
struct Section {
  double x_mm, half_width_mm, z_low_mm, z_high_mm;
};
struct Solid {
  std::vector<Eigen::Vector3d> vertices_mm;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

Solid loft(const std::vector<Section>& sections) {
  Solid s;
  for (const Section& c : sections) {
    s.vertices_mm.emplace_back(c.x_mm, -c.half_width_mm, c.z_low_mm);
    s.vertices_mm.emplace_back(c.x_mm, c.half_width_mm, c.z_low_mm);
    s.vertices_mm.emplace_back(c.x_mm, c.half_width_mm, c.z_high_mm);
    s.vertices_mm.emplace_back(c.x_mm, -c.half_width_mm, c.z_high_mm);
  }
  const int last = 4 * (static_cast<int>(sections.size()) - 1);
  s.triangles.push_back({0, 3, 2});
  s.triangles.push_back({0, 2, 1});
  for (int a = 0; a < last; a += 4)
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      s.triangles.push_back({a + i, a + j, a + 4 + j});
      s.triangles.push_back({a + i, a + 4 + j, a + 4 + i});
    }
  s.triangles.push_back({last, last + 1, last + 2});
  s.triangles.push_back({last, last + 2, last + 3});
  return s;
}

// Side profiles (x along the link, z) are lines and circular arcs. Angle a on an arc is
// measured from -z towards +x: a = 0 is its lowest point, a = pi/2 its far end.
Vec2 outward(double a) { return {std::sin(a), -std::cos(a)}; }
struct Arc {
  Vec2 centre;
  double radius;
  Vec2 at(double a) const { return centre + radius * outward(a); }
  double angleOf(const Vec2& p) const { return std::atan2(p.x() - centre.x(), centre.y() - p.y()); }
  double halfChord(double x) const {
    return std::sqrt(std::max(0.0, radius * radius - (x - centre.x()) * (x - centre.x())));
  }
  double lowerZ(double x) const { return centre.y() - halfChord(x); }
  double upperZ(double x) const { return centre.y() + halfChord(x); }
};

// Loft stations sample arcs so that chords lie inside them by at most this much.
constexpr double kChordToleranceMm = 0.1;
double maxChordAngle(const Arc& arc) { return 2 * std::acos(1 - kChordToleranceMm / arc.radius); }
// A link's end face is one more chord, centred on its arc's far end: it spans this either side.
double endFaceHalfAngle(const Arc& arc) { return maxChordAngle(arc) / 2; }

// The x of points from a0 to a1 on the arc, in equal steps within the chord tolerance.
void addArcStations(std::vector<double>& xs, const Arc& arc, double a0, double a1) {
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) / maxChordAngle(arc))));
  for (int i = 0; i <= n; ++i) xs.push_back(arc.at(a0 + (a1 - a0) * i / n).x());
}

// A profile's sections at the stations xs (sorted, duplicates dropped).
template <typename SectionAt>
std::vector<Section> sections(std::vector<double> xs, SectionAt section_at) {
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return b - a < 1e-9; }), xs.end());
  std::vector<Section> out;
  for (double x : xs) out.push_back(section_at(x));
  return out;
}

// Where a line from p outside the arc touches it, on the side clockwise from p (x right, z
// up): the upper side for a p above and behind the arc.
Vec2 tangentPointClockwise(const Arc& arc, const Vec2& p) {
  const Vec2 to_p = p - arc.centre;
  return arc.centre + arc.radius * rotate(to_p.normalized(), -std::acos(arc.radius / to_p.norm()));
}

// The proximal link: pad and back flat between its joint axes, half rounds about them.
Solid proximalLink(const BarrettGeometry& g, const HandBodyParameters& b) {
  const double r = g.pad_thickness_mm;
  const Arc knuckle{{0, 0}, r}, distal_joint{{g.proximal_mm, 0}, r};
  std::vector<double> xs;
  addArcStations(xs, knuckle, -kPi / 2 + endFaceHalfAngle(knuckle), 0);
  addArcStations(xs, distal_joint, 0, kPi / 2 - endFaceHalfAngle(distal_joint));
  return loft(sections(xs, [&](double x) {
    const double half = x < 0 ? knuckle.halfChord(x) : x > g.proximal_mm ? distal_joint.halfChord(x) : r;
    return Section{x, b.proximal_width_mm / 2, -half, half};
  }));
}

// The distal link: the pad arc touches the pad surface at the pad middle (distal_mm), tangent
// to a straight heel towards the joint and to the tip round; the back is flat to the taper,
// then straight and tangent onto the tip round.
Solid distalLink(const BarrettGeometry& g, const HandBodyParameters& b) {
  const double R = b.distal_pad_radius_mm, r = b.distal_tip_radius_mm;
  const Arc pad{{g.distal_mm, -g.pad_thickness_mm + R}, R};
  // The tip round touches the pad arc from inside at a_tip and ends distal_tip_length beyond
  // the pad middle: (R - r) sin a_tip + r = distal_tip_length.
  const double a_tip = std::asin((b.distal_tip_length_mm - r) / (R - r));
  const Arc tip{pad.centre + (R - r) * outward(a_tip), r};
  const double heel = b.distal_heel_deg * kPi / 180;
  const Vec2 heel_start = pad.at(-heel), tip_start = pad.at(a_tip);
  const double taper_start = g.distal_mm - b.distal_tip_length_mm;
  const double tip_end = g.distal_mm + b.distal_tip_length_mm;
  const Vec2 back_end(taper_start, b.distal_back_mm);
  const Vec2 back_tip = tangentPointClockwise(tip, back_end);

  std::vector<double> xs{-b.distal_overhang_mm, taper_start};
  addArcStations(xs, pad, -heel, 0);  // a station at the pad middle: the hull touches it there
  addArcStations(xs, pad, 0, a_tip);
  addArcStations(xs, tip, a_tip, kPi / 2 - endFaceHalfAngle(tip));
  addArcStations(xs, tip, kPi / 2 + endFaceHalfAngle(tip), tip.angleOf(back_tip));
  return loft(sections(xs, [&](double x) {
    const double low = x < heel_start.x() ? heel_start.y() + std::tan(heel) * (heel_start.x() - x)
                       : x < tip_start.x() ? pad.lowerZ(x)
                                           : tip.lowerZ(x);
    const double high = x < taper_start   ? b.distal_back_mm
                        : x < back_tip.x() ? back_end.y() + (back_tip.y() - back_end.y()) * (x - taper_start) /
                                                                 (back_tip.x() - taper_start)
                                           : tip.upperZ(x);
    const double taper = std::max(0.0, (x - taper_start) / (tip_end - taper_start));
    return Section{x, (b.distal_width_mm + taper * (b.distal_tip_width_mm - b.distal_width_mm)) / 2, low, high};
  }));
}

std::string objText(const std::string& name, const Solid& s) {
  std::ostringstream o;
  o << "# gripsim-make-hand: " << name << " link mesh in mm (link frame), generated from\n"
    << "# gripsim::BarrettGeometry; regenerate with gripsim-make-hand, do not edit.\n"
    << "o " << name << "\n";
  for (const auto& v : s.vertices_mm) o << "v " << num(v.x()) << ' ' << num(v.y()) << ' ' << num(v.z()) << "\n";
  for (const auto& t : s.triangles) o << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << "\n";
  return o.str();
}

// Uniform-density mass properties of a closed, outward-wound mesh (signed tetrahedra from
// the origin): centre of mass (m) and inertia tensor about it (kg m^2).
struct MassProperties {
  Eigen::Vector3d com_m;
  Eigen::Matrix3d inertia_kgm2;
};
MassProperties massProperties(const Solid& s, double mass_kg) {
  double volume = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of r r^T dV
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d a = s.vertices_mm[t[0]] * kMmToM, b = s.vertices_mm[t[1]] * kMmToM,
                          c = s.vertices_mm[t[2]] * kMmToM;
    const double det = a.dot(b.cross(c));
    volume += det / 6;
    first += det / 24 * (a + b + c);
    const Eigen::Vector3d sum = a + b + c;
    second += det / 120 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  const double density = mass_kg / volume;
  MassProperties mp;
  mp.com_m = first / volume;
  const Eigen::Matrix3d about_com = density * second - mass_kg * mp.com_m * mp.com_m.transpose();
  mp.inertia_kgm2 = about_com.trace() * Eigen::Matrix3d::Identity() - about_com;
  return mp;
}

std::string xyz(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

std::string linkXml(const std::string& name, const std::string& mesh, const Solid& s, double mass_kg) {
  const MassProperties mp = massProperties(s, mass_kg);
  const Eigen::Matrix3d& I = mp.inertia_kgm2;
  std::ostringstream o;
  o << "  <link name=\"" << name << "\">\n"
    << "    <inertial>\n"
    << "      <origin xyz=\"" << xyz(mp.com_m.x(), mp.com_m.y(), mp.com_m.z()) << "\" rpy=\"0 0 0\"/>\n"
    << "      <mass value=\"" << num(mass_kg) << "\"/>\n"
    << "      <inertia ixx=\"" << num(I(0, 0)) << "\" ixy=\"" << num(I(0, 1)) << "\" ixz=\"" << num(I(0, 2))
    << "\" iyy=\"" << num(I(1, 1)) << "\" iyz=\"" << num(I(1, 2)) << "\" izz=\"" << num(I(2, 2)) << "\"/>\n"
    << "    </inertial>\n";
  for (const char* tag : {"visual", "collision"})
    o << "    <" << tag << ">\n"
      << "      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n"
      << "      <geometry><mesh filename=\"meshes/" << mesh << ".obj\" scale=\"0.001 0.001 0.001\"/></geometry>\n"
      << "    </" << tag << ">\n";
  o << "  </link>\n";
  return o.str();
}

struct JointXml {
  std::string name, type, parent, child;
  std::array<double, 3> xyz_m{}, rpy_rad{}, axis{0, 0, 1};
  double lower = 0, upper = 0, effort = 0, velocity = 0;
  std::string mimic;
  double multiplier = 1, offset = 0;
};
std::string jointXml(const JointXml& j) {
  std::ostringstream o;
  o << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n"
    << "    <parent link=\"" << j.parent << "\"/>\n"
    << "    <child link=\"" << j.child << "\"/>\n"
    << "    <origin xyz=\"" << xyz(j.xyz_m[0], j.xyz_m[1], j.xyz_m[2]) << "\" rpy=\""
    << xyz(j.rpy_rad[0], j.rpy_rad[1], j.rpy_rad[2]) << "\"/>\n";
  if (j.type != "fixed") {
    o << "    <axis xyz=\"" << xyz(j.axis[0], j.axis[1], j.axis[2]) << "\"/>\n"
      << "    <limit lower=\"" << num(j.lower) << "\" upper=\"" << num(j.upper) << "\" effort=\"" << num(j.effort)
      << "\" velocity=\"" << num(j.velocity) << "\"/>\n";
  }
  if (!j.mimic.empty())
    o << "    <mimic joint=\"" << j.mimic << "\" multiplier=\"" << num(j.multiplier) << "\" offset=\""
      << num(j.offset) << "\"/>\n";
  o << "  </joint>\n";
  return o.str();
}

}  // namespace

std::vector<GeneratedFile> describeBarrettHand(const BarrettGeometry& g, const HandBodyParameters& b) {
  // Link frames (mm): palm at the palm centre on its face, +y towards the thumb, z up the back.
  // Finger bases and finger links: x outward along the finger, z as the palm's when open, so
  // positive joint angles about +y bend the finger down, towards the palm normal (-z).
  const double half = b.palm_width_mm / 2;
  const Solid palm = loft({{-half, half, 0, b.palm_height_mm}, {half, half, 0, b.palm_height_mm}});
  const double bw = b.base_width_mm / 2;
  const Solid spread_base = loft({{-bw, bw, -b.base_thickness_mm, 0}, {b.base_length_mm, bw, -b.base_thickness_mm, 0}});
  const Solid thumb_base = loft({{b.thumb_base_start_mm, bw, -b.base_thickness_mm, 0},
                                 {b.base_length_mm, bw, -b.base_thickness_mm, 0}});
  const Solid proximal = proximalLink(g, b);
  const Solid distal = distalLink(g, b);

  std::ostringstream urdf;
  urdf << "<?xml version=\"1.0\"?>\n"
       << "<!-- Barrett BH8 hand for gripsim. Generated by gripsim-make-hand from gripsim::BarrettGeometry\n"
       << "     (core/include/gripsim/barrett.hpp): regenerate, do not edit. URDF units (m, kg, rad);\n"
       << "     the meshes are in mm, hence their scale 0.001. Inertials: uniform density over each mesh. -->\n"
       << "<robot name=\"barrett_bh8\">\n";
  urdf << linkXml("palm", "palm", palm, b.palm_mass_kg);
  for (const char* f : {"f1", "f2"}) urdf << linkXml(std::string(f) + "_base", "spread_base", spread_base, b.spread_base_mass_kg);
  urdf << linkXml("f3_base", "thumb_base", thumb_base, b.thumb_base_mass_kg);
  for (const char* f : {"f1", "f2", "f3"}) {
    urdf << linkXml(std::string(f) + "_proximal_link", "proximal", proximal, b.proximal_mass_kg);
    urdf << linkXml(std::string(f) + "_distal_link", "distal", distal, b.distal_mass_kg);
  }

  // Spread: F1 at x < 0 and F2 at x > 0 point along -y at spread 0 and turn towards the thumb
  // side in mirror image (F1 clockwise seen from above, about -z; F2 about +z), so both joint
  // values equal the spread and F2 mimics F1 with multiplier +1.
  const double m = kMmToM;
  for (int f = 0; f < 2; ++f) {
    JointXml j;
    j.name = f == 0 ? "f1_spread" : "f2_spread";
    j.type = "revolute";
    j.parent = "palm";
    j.child = f == 0 ? "f1_base" : "f2_base";
    j.xyz_m = {(f == 0 ? -1 : 1) * g.spread_axis_offset_mm * m, 0, 0};
    j.rpy_rad = {0, 0, -kPi / 2};
    j.axis = {0, 0, f == 0 ? -1.0 : 1.0};
    j.lower = 0;
    j.upper = g.spread_max_rad;
    j.effort = b.spread_effort_nm;
    j.velocity = b.spread_velocity_radps;
    if (f == 1) j.mimic = "f1_spread";
    urdf << jointXml(j);
  }
  {
    JointXml j;  // the thumb has no spread joint: its base is fixed, pointing along +y
    j.name = "f3_base_joint";
    j.type = "fixed";
    j.parent = "palm";
    j.child = "f3_base";
    j.rpy_rad = {0, 0, kPi / 2};
    urdf << jointXml(j);
  }
  for (const char* f : {"f1", "f2", "f3"}) {
    const std::string p(f);
    JointXml prox;
    prox.name = p + "_proximal";
    prox.type = "revolute";
    prox.parent = p + "_base";
    prox.child = p + "_proximal_link";
    prox.xyz_m = {g.knuckle_offset_mm * m, 0, -b.knuckle_depth_mm * m};
    prox.axis = {0, 1, 0};
    prox.lower = 0;
    prox.upper = g.proximal_max_rad;
    prox.effort = b.finger_effort_nm;
    prox.velocity = b.finger_velocity_radps;
    urdf << jointXml(prox);
    JointXml dist = prox;
    dist.name = p + "_distal";
    dist.parent = p + "_proximal_link";
    dist.child = p + "_distal_link";
    dist.xyz_m = {g.proximal_mm * m, 0, 0};
    dist.lower = g.distal_offset_rad;
    dist.upper = g.distal_offset_rad + g.distal_coupling * g.proximal_max_rad;
    dist.velocity = g.distal_coupling * b.finger_velocity_radps;
    dist.mimic = prox.name;
    dist.multiplier = g.distal_coupling;
    dist.offset = g.distal_offset_rad;
    urdf << jointXml(dist);
  }
  urdf << "</robot>\n";

  return {{"barrett.urdf", urdf.str()},
          {"meshes/palm.obj", objText("palm", palm)},
          {"meshes/spread_base.obj", objText("spread_base", spread_base)},
          {"meshes/thumb_base.obj", objText("thumb_base", thumb_base)},
          {"meshes/proximal.obj", objText("proximal", proximal)},
          {"meshes/distal.obj", objText("distal", distal)}};
}

std::vector<std::string> writeBarrettHand(const std::string& dir, const BarrettGeometry& geometry,
                                          const HandBodyParameters& body) {
  namespace fs = std::filesystem;
  std::vector<std::string> written;
  for (const GeneratedFile& f : describeBarrettHand(geometry, body)) {
    const std::string path = (fs::path(dir) / f.relative_path).string();
    io::writeFileAtomic(path, f.contents);
    written.push_back(path);
  }
  return written;
}

}  // namespace gripsim::hand
