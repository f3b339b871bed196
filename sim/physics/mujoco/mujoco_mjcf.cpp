// The MuJoCo adapter's scene description (mujoco_mjcf.hpp): the MJCF text of a trial's scene,
// and the contact model it states.
#include "mujoco_mjcf.hpp"

#include <cstddef>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gripsim/physics/object_model.hpp"
#include "gripsim/units.hpp"

namespace gripsim::physics {
namespace {

// ---- MuJoCo's contact model, fixed once from physical reasoning (not tuned to agree with
// Bullet; the first two were measured on a grasp-and-lift trial: docs/libraries.md §MuJoCo):
// * The friction cone is elliptic: the Coulomb cone itself. MuJoCo's default pyramid is soft,
//   and under a steady tangential load that trial's grasp crept 12 mm in 2 s.
// * impratio 10: the friction rows of a contact ten times stiffer than its normal row, so
//   that static friction holds (that trial: 0.8 mm) instead of creeping like a viscous film.
constexpr double kImpRatio = 10;
// * The noslip post-solver on the friction rows: Coulomb friction sticks below mu N, but
//   MuJoCo's regularised friction still slides at a speed proportional to the load with
//   impratio 10 (on the brick's grip about 0.5 mm/s under 20 N; the Coulomb ramp through the
//   hand at mu 1.5 slid its 2 mm at 0.67 of mu N). MuJoCo's noslip pass removes that creep;
//   three sweeps gave the slip loads of thirty (1.00-1.04 of mu N at mu 0.3-1.5).
constexpr int kNoslipIterations = 10;
// * Contacts and joint limits reach their reference critically damped with a 10 ms time
//   constant (five 2 ms steps; MuJoCo itself keeps it at two steps or more), and their
//   impedance rises from 0.95 to 0.99 over the first millimetre of penetration. MuJoCo's soft
//   contact sinks in by about (1 - d) d tau^2 F / m_eff: for a 10 N pad force on a 0.3 kg
//   object that is 0.2 mm, a rubber pad's compression, where the defaults (0.02 s, 0.9-0.95)
//   give about 4 mm, enough to change where a pad meets a side.
constexpr double kSolrefTimeS = 0.01, kSolrefDampingRatio = 1;
constexpr double kSolimpMin = 0.95, kSolimpMax = 0.99, kSolimpWidthM = 0.001;
// * Multi-point convex collision (multiccd): a pad meets a flat side along a line across its
//   22 mm width, and a proximal link's flat pad a side over an area. MuJoCo's convex collider
//   otherwise returns one point per pair, at an arbitrary place on that line (up to 11 mm off
//   the finger's plane): the grip then rocks about the single points, and the brick's grip
//   slid at 0.83 of mu N where the line contact's several points (as Bullet's manifolds have)
//   take mu N (test_mujoco_engine HandContactsTakeTheTrialsMuExactly).
// * Armature: the BH8 drives every finger joint through a worm gear, whose rotor inertia,
//   reflected through the reduction, is of the order of a finger's own (0.65e-3 kg m^2 about
//   its knuckle). It also keeps the contact effective masses of the gram-scale distal links
//   from making their contacts soft (above); that trial found no grasp held without it.
constexpr double kFingerArmatureKgm2 = 5e-4;
// * Collision margins as the Bullet scene's: every hull there carries kCollisionMarginM outside
//   it (engine.hpp: the hand links', and the object pieces' sides, whose top and bottom are
//   pulled in by it, ObjectModel::margin_m); a MuJoCo pair margin of the two margins' sum makes
//   the same surfaces touch. The table's box has its margin inside.

// Numbers in the MJCF at full precision.
class Xml {
public:
  Xml() { out_.precision(17); }
  template <typename T>
  Xml& operator<<(const T& v) {
    out_ << v;
    return *this;
  }
  Xml& vec(const Vec3& v) {
    out_ << double(v.x()) << ' ' << double(v.y()) << ' ' << double(v.z());
    return *this;
  }
  // MuJoCo's quaternions are w x y z.
  Xml& quat(const Quat& q) {
    out_ << double(q.w) << ' ' << double(q.x) << ' ' << double(q.y) << ' ' << double(q.z);
    return *this;
  }
  Xml& pose(const Transform& t) {
    out_ << " pos='";
    vec(t.translation);
    out_ << "' quat='";
    quat(t.quat());
    out_ << "'";
    return *this;
  }
  std::string str() const { return out_.str(); }

private:
  std::ostringstream out_;
};

// What every part of the MJCF reads.
struct Scene {
  const EngineSetup& s;
  const ObjectModel& obj;
  const HandModel& hand;
  const Transform& body_from_contour;
};

// The compiler, the solver's options, the room for contacts and the defaults.
void writeOptions(Xml& x, const Scene& sc) {
  const EngineSetup& s = sc.s;
  x << "<mujoco model='gripsim'>\n<compiler angle='radian' inertiafromgeom='false'/>\n"
    << "<option timestep='" << s.time_step_s << "' iterations='" << s.solver_iterations << "' gravity='0 0 "
    << -s.gravity_mps2 << "' integrator='Euler' solver='Newton' cone='elliptic' impratio='" << kImpRatio
    << "' noslip_iterations='" << kNoslipIterations << "'><flag multiccd='enable'/></option>\n";
  // Room for the contacts and constraint rows a trial can make: a piece or link on the table up
  // to four points, the hand on the object a few dozen (the duck and the rabbit, the shapes of
  // most pieces, used at most 53 and 88 contacts, 264 rows). MuJoCo keeps a rows x rows matrix
  // (efc_AR) in every mjData: room for all pairs' worst case cost 80-130 MB and 40-60 ms a trial.
  // Running out would be reported as a divergence (unstable), not dropped silently.
  const std::size_t n_pieces = sc.obj.pieces_mm.size(), n_links = sc.hand.links.size();
  const std::size_t ncon = 4 * (n_pieces + n_links) + 48;
  x << "<size nconmax='" << ncon << "' njmax='" << 4 * ncon << "'/>\n";
  x << "<default><geom contype='0' conaffinity='0'/><joint solreflimit='" << kSolrefTimeS << ' '
    << kSolrefDampingRatio << "' solimplimit='" << kSolimpMin << ' ' << kSolimpMax << ' ' << kSolimpWidthM
    << "'/></default>\n";
}

// Meshes: each hand collision mesh once, and one prism per convex piece, in the object's body
// frame, its top and bottom pulled in by the margin as in ObjectBody. MuJoCo collides with
// their convex hulls. Returns each hand mesh's index.
std::map<const TriangleMesh*, int> writeAssets(Xml& x, const Scene& sc) {
  const ObjectModel& obj = sc.obj;
  x << "<asset>\n";
  std::map<const TriangleMesh*, int> mesh_id;
  for (const auto& link : sc.hand.links)
    if (link.collision && !mesh_id.count(link.collision.get())) {
      const int id = static_cast<int>(mesh_id.size());
      mesh_id[link.collision.get()] = id;
      x << "<mesh name='hand" << id << "' vertex='";
      for (const auto& v : link.collision->vertices_m) x << v[0] << ' ' << v[1] << ' ' << v[2] << ' ';
      x << "'/>\n";
    }
  const double m_mm = obj.margin_m / kMmToM;
  for (std::size_t k = 0; k < obj.pieces_mm.size(); ++k) {
    x << "<mesh name='piece" << k << "' vertex='";
    for (double z : {m_mm, obj.height_mm - m_mm})
      for (const auto& v : obj.pieces_mm[k]) {
        x.vec(sc.body_from_contour * Vec3(Real(v.x() * kMmToM), Real(v.y() * kMmToM), Real(z * kMmToM)));
        x << ' ';
      }
    x << "'/>\n";
  }
  x << "</asset>\n";
  return mesh_id;
}

// The object: body frame at the centre of mass along the principal axes, exactly ObjectBody's.
void writeObject(Xml& x, const Scene& sc) {
  const auto& mp = sc.obj.mass;
  x << "<body name='object'";
  x.pose(sc.body_from_contour.inverse());
  x << ">\n<freejoint name='object'/>\n<inertial pos='0 0 0' mass='" << mp.mass_kg << "' diaginertia='"
    << mp.principal_kgmm2.x() * 1e-6 << ' ' << mp.principal_kgmm2.y() * 1e-6 << ' ' << mp.principal_kgmm2.z() * 1e-6
    << "'/>\n";
  for (std::size_t k = 0; k < sc.obj.pieces_mm.size(); ++k)
    x << "<geom name='piece" << k << "' type='mesh' mesh='piece" << k << "'/>\n";
  x << "</body>\n";
}

// The mount (x, y, z carriages, then the palm on the yaw joint) and the URDF tree below it.
void writeHand(Xml& x, const Scene& sc, const std::map<const TriangleMesh*, int>& mesh_id) {
  const HandModel& hand = sc.hand;
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  for (int k = 0; k < 3; ++k)
    x << "<body name='carriage" << k << "'><joint name='mount_" << "xyz"[k] << "' type='slide' axis='" << axes[k]
      << "' limited='false'/><inertial pos='0 0 0' mass='" << kCarriageMassKg << "' diaginertia='"
      << kCarriageInertiaKgm2 << ' ' << kCarriageInertiaKgm2 << ' ' << kCarriageInertiaKgm2 << "'/>\n";
  std::vector<std::vector<int>> children(hand.links.size());
  for (std::size_t j = 0; j < hand.joints.size(); ++j)
    children[static_cast<std::size_t>(hand.linkIndex(hand.joints[j].parent))].push_back(static_cast<int>(j));
  std::function<void(int, int)> link = [&](int i, int via_joint) {
    const HandModel::Link& l = hand.links[static_cast<std::size_t>(i)];
    x << "<body name='link" << i << "'";
    if (via_joint >= 0) x.pose(hand.joints[static_cast<std::size_t>(via_joint)].origin);
    x << ">\n";
    if (via_joint < 0) {
      x << "<joint name='mount_yaw' type='hinge' axis='0 0 1' limited='false'/>\n";
    } else {
      const HandModel::Joint& jt = hand.joints[static_cast<std::size_t>(via_joint)];
      using T = HandModel::Joint::Type;
      if (jt.type != T::Fixed) {
        x << "<joint name='j" << via_joint << "' type='" << (jt.type == T::Prismatic ? "slide" : "hinge") << "' axis='";
        x.vec(jt.axis);
        x << "' armature='" << kFingerArmatureKgm2 << "'";
        if (jt.type == T::Continuous) x << " limited='false'";
        else x << " limited='true' range='" << jt.lower_rad << ' ' << jt.upper_rad << "'";
        x << "/>\n";
      }
    }
    x << "<inertial";
    x.pose(l.inertial_origin);
    x << " mass='" << l.mass_kg << "' diaginertia='" << l.inertia_diag_kgm2[0] << ' ' << l.inertia_diag_kgm2[1] << ' '
      << l.inertia_diag_kgm2[2] << "'/>\n";
    if (l.collision) {
      x << "<geom name='link" << i << "' type='mesh' mesh='hand" << mesh_id.at(l.collision.get()) << "'";
      x.pose(l.collision_origin);
      x << "/>\n";
    }
    for (int j : children[static_cast<std::size_t>(i)]) link(j + 1, j);  // joints[j] has child links[j + 1]
    x << "</body>\n";
  };
  link(0, -1);
  x << "</body></body></body>\n";
}

// Every contact is an explicit pair with its own friction, margin and softness: no geom
// collides by contype/conaffinity, so MuJoCo's combine rules (the larger friction, the larger
// margin) never apply. Hand-object: the trial's mu exactly, with the soft pads' torsional
// friction (condim 4; condim 3 without torsion, frictionless at mu 0); object-table and
// hand-table: the table's friction, no torsion.
void writeContacts(Xml& x, const Scene& sc) {
  const EngineSetup& s = sc.s;
  const ObjectModel& obj = sc.obj;
  auto pair = [&](const std::string& g1, const std::string& g2, int condim, double mu, double torsion,
                  double margin) {
    x << "<pair geom1='" << g1 << "' geom2='" << g2 << "' condim='" << condim << "' friction='" << mu << ' ' << mu
      << ' ' << torsion << " 0 0' margin='" << margin << "' solref='" << kSolrefTimeS << ' ' << kSolrefDampingRatio
      << "' solimp='" << kSolimpMin << ' ' << kSolimpMax << ' ' << kSolimpWidthM << "'/>\n";
  };
  const double pad_torsion = s.pad_torsion_m;
  const std::size_t n_pieces = obj.pieces_mm.size();
  for (std::size_t i = 0; i < sc.hand.links.size(); ++i) {
    if (!sc.hand.links[i].collision) continue;
    const std::string g = "link" + std::to_string(i);
    for (std::size_t k = 0; k < n_pieces; ++k)
      pair(g, "piece" + std::to_string(k), s.mu > 0 ? (pad_torsion > 0 ? 4 : 3) : 1, s.mu, pad_torsion,
           kCollisionMarginM + obj.margin_m);
    pair(g, "table", 3, kTableFriction, 0, kCollisionMarginM);
  }
  for (std::size_t k = 0; k < n_pieces; ++k)
    pair("piece" + std::to_string(k), "table", 3, kTableFriction, 0, obj.margin_m);
}

}  // namespace

std::string sceneMjcf(const EngineSetup& s, const HandModel& hand, const Transform& body_from_contour) {
  const Scene sc{s, *s.object, hand, body_from_contour};
  Xml x;
  writeOptions(x, sc);
  const auto mesh_id = writeAssets(x, sc);
  x << "<worldbody>\n";
  // The table top is the plane z = 0 (a plane's size only draws it: half sizes and the grid's
  // spacing): MuJoCo's plane-convex collider gives a piece resting on it several support
  // points, a box would give one.
  x << "<geom name='table' type='plane' size='" << kTableHalfSizeM[0] << ' ' << kTableHalfSizeM[1] << " 0.05'/>\n";
  writeObject(x, sc);
  writeHand(x, sc, mesh_id);
  x << "</worldbody>\n<contact>\n";
  writeContacts(x, sc);
  x << "</contact>\n</mujoco>\n";
  return x.str();
}

}  // namespace gripsim::physics
