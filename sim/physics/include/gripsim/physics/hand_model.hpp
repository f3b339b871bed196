// The Barrett hand's description: models/barrett/barrett.urdf parsed with urdfdom (Debian's
// Bullet and MuJoCo have no importer that keeps its mimic joints) and its assimp-loaded link
// meshes. Engine-neutral; each engine builds its hand from it.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "gripsim/barrett.hpp"
#include "gripsim/physics/rigid.hpp"

namespace gripsim::physics {

// A triangle mesh in link coordinates, metres (converted from the mesh file's mm).
struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices_m;
  std::vector<std::array<unsigned, 3>> triangles;
};

// The parsed, immutable hand description (docs/design.md §Models and trial state): shared by
// every trial.
struct HandModel {
  struct Link {
    std::string name;
    double mass_kg = 0;
    std::array<double, 3> inertia_diag_kgm2{};  // principal moments about the link's centre of mass
    Transform inertial_origin;                  // centre-of-mass (principal axes) frame in the link frame
    std::shared_ptr<const TriangleMesh> visual;    // for rendering
    std::shared_ptr<const TriangleMesh> collision; // convex pieces' source (hull of it)
    Transform visual_origin, collision_origin;
  };
  struct Joint {
    enum class Type { Revolute, Continuous, Prismatic, Fixed };
    Type type = Type::Revolute;
    std::string name, parent, child;
    Transform origin;                    // child frame in the parent frame at q = 0
    Vec3 axis = Vec3::Zero();            // in the child frame
    double lower_rad = 0, upper_rad = 0, effort_nm = 0, velocity_radps = 0;  // m, N, m/s if prismatic
    std::string mimic_of;                // URDF mimic: q = multiplier * q(mimic_of) + offset
    double mimic_multiplier = 1, mimic_offset_rad = 0;
  };
  std::string urdf_path;
  std::vector<Link> links;               // links[0] is the palm (the URDF root)
  std::vector<Joint> joints;             // in tree order; joints[i] has child links[i + 1]
  double totalMassKg() const;
  int linkIndex(const std::string& name) const;   // index in links, or -1
  int jointIndex(const std::string& name) const;  // index in joints, or -1
};

// Throws InputError(urdf_path, ...) on a missing or malformed description or mesh.
HandModel loadHandModel(const std::string& urdf_path);
// models/barrett/barrett.urdf of this source tree (GRIPSIM_MODELS_DIR overrides).
std::string defaultHandUrdf();

// The joints every engine's hand is driven by (models/barrett/README.md): model joint indices.
inline constexpr const char* kSpreadJointNames[2] = {"f1_spread", "f2_spread"};
inline constexpr const char* kProximalJointNames[3] = {"f1_proximal", "f2_proximal", "f3_proximal"};
inline constexpr const char* kDistalJointNames[3] = {"f1_distal", "f2_distal", "f3_distal"};
struct BarrettJoints {
  std::array<int, 2> spread{};
  std::array<int, 3> proximal{}, distal{};
};
// Finds them and checks the description against the planner's hand (docs/design.md §Barrett
// geometry): revolute, the distal joints mimic their proximal ones and f2_spread mimics
// f1_spread, knuckles, link lengths and distal coupling as `geometry`'s. Throws
// InputError(model.urdf_path, ...).
BarrettJoints findBarrettJoints(const HandModel& model, const BarrettGeometry& geometry);
// Every link's frame in the palm frame (links order), the joints where Engine::placePalm puts
// them: f1_spread at spread_rad, the proximal joints at proximal_rad, every mimic joint (f2_spread,
// the distal joints) by its URDF relation, any other joint at 0.
std::vector<Transform> linkFramesInPalm(const HandModel& model, double spread_rad,
                                        const std::array<double, 3>& proximal_rad);
// Every joint's angle in that placement (joints order; rad, m if prismatic).
std::vector<double> jointAngles(const HandModel& model, double spread_rad, const std::array<double, 3>& proximal_rad);
// Finger (0..2) a link belongs to by its name's prefix f1_, f2_, f3_, or -1 (the palm).
int fingerOfLinkName(const std::string& name);

}  // namespace gripsim::physics
