// The Barrett hand's description (docs/design.md §Hand): models/barrett/barrett.urdf
// parsed with urdfdom, its meshes loaded with assimp, its joints checked against the planner's
// hand. Engine-neutral: each engine builds its own hand from it (bullet/, mujoco/).
#include "gripsim/physics/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <urdf_parser/urdf_parser.h>


#include "gripsim/error.hpp"

namespace gripsim::physics {
namespace {

Transform transformOf(const urdf::Pose& p) {
  return Transform(Quat{Real(p.rotation.x), Real(p.rotation.y), Real(p.rotation.z), Real(p.rotation.w)},
                   Vec3(Real(p.position.x), Real(p.position.y), Real(p.position.z)));
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// Loads every mesh of a file (OBJ, STL, ... through assimp) as one triangle soup, scaled by the
// URDF's scale (the committed meshes are in mm with scale 0.001). No GenNormals: it splits
// shared vertices (docs/libraries.md §assimp).
class MeshCache {
public:
  MeshCache(std::string urdf_path) : urdf_path_(std::move(urdf_path)) {}

  std::shared_ptr<const TriangleMesh> load(const std::string& link, const urdf::Mesh& mesh) {
    std::string file = mesh.filename;
    if (file.rfind("file://", 0) == 0) file = file.substr(7);
    if (file.rfind("package://", 0) == 0)
      throw InputError(urdf_path_, "link " + link + ": package:// mesh paths are not supported: " + file);
    if (file.empty() || file[0] != '/') file = directoryOf(urdf_path_) + "/" + file;
    std::ostringstream key;
    key << file << ' ' << mesh.scale.x << ' ' << mesh.scale.y << ' ' << mesh.scale.z;
    if (auto it = cache_.find(key.str()); it != cache_.end()) return it->second;

    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!scene || !scene->mRootNode || scene->mNumMeshes == 0)
      throw InputError(urdf_path_, "link " + link + ": cannot load mesh " + file + ": " +
                                       (scene ? "no meshes in it" : importer.GetErrorString()));
    auto out = std::make_shared<TriangleMesh>();
    std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* node, const aiMatrix4x4& parent) {
      const aiMatrix4x4 m = parent * node->mTransformation;
      for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const aiMesh* am = scene->mMeshes[node->mMeshes[k]];
        const auto first = static_cast<unsigned>(out->vertices_m.size());
        for (unsigned v = 0; v < am->mNumVertices; ++v) {
          const aiVector3D p = m * am->mVertices[v];
          out->vertices_m.push_back({static_cast<float>(p.x * mesh.scale.x), static_cast<float>(p.y * mesh.scale.y),
                                     static_cast<float>(p.z * mesh.scale.z)});
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f)
          if (am->mFaces[f].mNumIndices == 3)
            out->triangles.push_back({first + am->mFaces[f].mIndices[0], first + am->mFaces[f].mIndices[1],
                                      first + am->mFaces[f].mIndices[2]});
      }
      for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], m);
    };
    walk(scene->mRootNode, aiMatrix4x4());
    for (const auto& v : out->vertices_m)
      if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
        throw InputError(urdf_path_, "link " + link + ": mesh " + file + " has a non-finite vertex");
    if (out->vertices_m.size() < 4)
      throw InputError(urdf_path_, "link " + link + ": mesh " + file + " has fewer than 4 vertices");
    cache_[key.str()] = out;
    return out;
  }

private:
  std::string urdf_path_;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> cache_;
};

// Principal moments and axes of the URDF inertia tensor (given about the inertial origin).
void setInertial(HandModel::Link& out, const urdf::Inertial& in, const std::string& urdf_path) {
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!(in.mass > 0) || !std::isfinite(in.mass) || !inertia.allFinite())
    throw InputError(urdf_path, "link " + out.name + ": mass must be positive and finite");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  Eigen::Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
  const Eigen::Vector3d moments = eig.eigenvalues();
  if (moments.minCoeff() <= 0)
    throw InputError(urdf_path, "link " + out.name + ": inertia tensor is not positive definite");
  out.mass_kg = in.mass;
  out.inertia_diag_kgm2 = {moments[0], moments[1], moments[2]};
  const Transform origin = transformOf(in.origin);
  const Rotation principal(axes.cast<Real>());
  out.inertial_origin = Transform(origin.rotation * principal, origin.translation);
}

}  // namespace

double HandModel::totalMassKg() const {
  double m = 0;
  for (const auto& l : links) m += l.mass_kg;
  return m;
}

int HandModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  return -1;
}

int HandModel::jointIndex(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string defaultHandUrdf() {
  if (const char* dir = std::getenv("GRIPSIM_MODELS_DIR"); dir && *dir)
    return std::string(dir) + "/barrett/barrett.urdf";
  return std::string(GRIPSIM_MODELS_DIR) + "/barrett/barrett.urdf";
}

HandModel loadHandModel(const std::string& urdf_path) {
  std::ifstream in(urdf_path);
  if (!in) throw InputError(urdf_path, "cannot read the hand description");
  std::stringstream text;
  text << in.rdbuf();
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(text.str());
  } catch (const std::exception& e) {
    throw InputError(urdf_path, std::string("not a valid URDF: ") + e.what());
  }
  if (!urdf || !urdf->getRoot()) throw InputError(urdf_path, "not a valid URDF");

  HandModel model;
  model.urdf_path = urdf_path;
  MeshCache meshes(urdf_path);
  auto addLink = [&](const urdf::Link& l) {
    HandModel::Link link;
    link.name = l.name;
    if (!l.inertial) throw InputError(urdf_path, "link " + l.name + " has no <inertial>");
    setInertial(link, *l.inertial, urdf_path);
    auto meshOf = [&](const urdf::GeometrySharedPtr& g) -> const urdf::Mesh* {
      if (!g) return nullptr;
      if (g->type != urdf::Geometry::MESH)
        throw InputError(urdf_path, "link " + l.name + ": only <mesh> geometry is supported");
      return static_cast<const urdf::Mesh*>(g.get());
    };
    if (l.visual)
      if (const urdf::Mesh* m = meshOf(l.visual->geometry)) {
        link.visual = meshes.load(l.name, *m);
        link.visual_origin = transformOf(l.visual->origin);
      }
    if (l.collision)
      if (const urdf::Mesh* m = meshOf(l.collision->geometry)) {
        link.collision = meshes.load(l.name, *m);
        link.collision_origin = transformOf(l.collision->origin);
      }
    model.links.push_back(std::move(link));
  };

  // Depth first from the root, so that joints[i] has child links[i + 1] and parents come first.
  std::function<void(const urdf::Link&)> visit = [&](const urdf::Link& parent) {
    for (const auto& j : parent.child_joints) {
      HandModel::Joint joint;
      joint.name = j->name;
      joint.parent = j->parent_link_name;
      joint.child = j->child_link_name;
      switch (j->type) {
        case urdf::Joint::REVOLUTE: joint.type = HandModel::Joint::Type::Revolute; break;
        case urdf::Joint::CONTINUOUS: joint.type = HandModel::Joint::Type::Continuous; break;
        case urdf::Joint::PRISMATIC: joint.type = HandModel::Joint::Type::Prismatic; break;
        case urdf::Joint::FIXED: joint.type = HandModel::Joint::Type::Fixed; break;
        default: throw InputError(urdf_path, "joint " + j->name + ": only revolute, continuous, prismatic and fixed joints are supported");
      }
      joint.origin = transformOf(j->parent_to_joint_origin_transform);
      Vec3 axis(Real(j->axis.x), Real(j->axis.y), Real(j->axis.z));
      if (joint.type != HandModel::Joint::Type::Fixed) {
        if (!(length(axis) > 1e-9)) throw InputError(urdf_path, "joint " + j->name + " has a zero axis");
        axis = normalized(axis);
      }
      joint.axis = axis;
      if (j->limits) {
        joint.lower_rad = j->limits->lower;
        joint.upper_rad = j->limits->upper;
        joint.effort_nm = j->limits->effort;
        joint.velocity_radps = j->limits->velocity;
      }
      if (joint.type == HandModel::Joint::Type::Revolute || joint.type == HandModel::Joint::Type::Prismatic) {
        if (!j->limits || !(joint.lower_rad <= joint.upper_rad))
          throw InputError(urdf_path, "joint " + j->name + " needs <limit> with lower <= upper");
      }
      if (j->mimic) {
        joint.mimic_of = j->mimic->joint_name;
        joint.mimic_multiplier = j->mimic->multiplier;
        joint.mimic_offset_rad = j->mimic->offset;
      }
      model.joints.push_back(std::move(joint));
      const urdf::LinkConstSharedPtr child = urdf->getLink(j->child_link_name);
      if (!child) throw InputError(urdf_path, "joint " + j->name + " has no child link");
      addLink(*child);
      visit(*child);
    }
  };
  addLink(*urdf->getRoot());
  visit(*urdf->getRoot());
  for (const auto& j : model.joints)
    if (!j.mimic_of.empty() && model.jointIndex(j.mimic_of) < 0)
      throw InputError(urdf_path, "joint " + j.name + " mimics unknown joint " + j.mimic_of);
  return model;
}

namespace {

// The planner and the physics must see one hand: the description's knuckles, spread axes,
// link length and distal coupling must be BarrettGeometry's (docs/design.md §Barrett geometry).
// Empty when they are.
std::string disagreement(const HandModel& model, const BarrettGeometry& g) {
  std::ostringstream why;
  for (double spread : {0.0, kPi / 3}) {
    const std::vector<Transform> frames = linkFramesInPalm(model, spread, {});
    for (int f = 0; f < 3; ++f) {
      const std::string prox = kProximalJointNames[f];
      const HandModel::Joint& pj = model.joints[model.jointIndex(prox)];
      const Transform knuckle = frames[model.linkIndex(pj.parent)] * pj.origin;
      const FingerLine line = fingerLine(g, f, spread);
      const double error_mm = std::hypot(knuckle.translation.x() * 1e3 - line.knuckle_mm.x(),
                                         knuckle.translation.y() * 1e3 - line.knuckle_mm.y());
      if (error_mm > 0.1) {
        why << prox << " sits " << error_mm << " mm from BarrettGeometry's knuckle";
        return why.str();
      }
    }
  }
  for (int f = 0; f < 3; ++f) {
    const HandModel::Joint& d = model.joints[model.jointIndex(kDistalJointNames[f])];
    if (std::abs(length(d.origin.translation) * 1e3 - g.proximal_mm) > 0.1)
      return std::string(kDistalJointNames[f]) + " is not proximal_mm from its knuckle";
    if (std::abs(d.mimic_multiplier - g.distal_coupling) > 1e-6 || std::abs(d.mimic_offset_rad - g.distal_offset_rad) > 1e-6)
      return std::string(kDistalJointNames[f]) + "'s mimic is not BarrettGeometry's distal coupling";
  }
  return {};
}

}  // namespace

std::vector<double> jointAngles(const HandModel& model, double spread_rad, const std::array<double, 3>& proximal_rad) {
  std::vector<double> q(model.joints.size(), 0.0);
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const std::string& name = model.joints[j].name;
    if (name == kSpreadJointNames[0]) q[j] = spread_rad;
    for (int f = 0; f < 3; ++f)
      if (name == kProximalJointNames[f]) q[j] = proximal_rad[f];
  }
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const HandModel::Joint& jt = model.joints[j];
    if (!jt.mimic_of.empty()) q[j] = jt.mimic_multiplier * q[model.jointIndex(jt.mimic_of)] + jt.mimic_offset_rad;
  }
  return q;
}

std::vector<Transform> linkFramesInPalm(const HandModel& model, double spread_rad,
                                        const std::array<double, 3>& proximal_rad) {
  const std::vector<double> q = jointAngles(model, spread_rad, proximal_rad);
  std::vector<Transform> frames(model.links.size());
  for (std::size_t j = 0; j < model.joints.size(); ++j) {  // tree order: a parent comes first
    const HandModel::Joint& jt = model.joints[j];
    Transform motion;
    if (jt.type == HandModel::Joint::Type::Prismatic) motion.translation = jt.axis * Real(q[j]);
    else if (jt.type != HandModel::Joint::Type::Fixed) motion.rotation = Rotation(Quat::axisAngle(jt.axis, Real(q[j])));
    frames[j + 1] = frames[model.linkIndex(jt.parent)] * jt.origin * motion;
  }
  return frames;
}

// The hand's joints by name, checked against the planner's hand (docs/design.md §Barrett
// geometry).
BarrettJoints findBarrettJoints(const HandModel& model, const BarrettGeometry& geometry) {
  auto need = [&](const char* name) {
    const int j = model.jointIndex(name);
    if (j < 0) throw InputError(model.urdf_path, std::string("the hand has no joint ") + name);
    if (model.joints[j].type != HandModel::Joint::Type::Revolute)
      throw InputError(model.urdf_path, std::string("joint ") + name + " must be revolute");
    return j;
  };
  BarrettJoints out;
  for (int f = 0; f < 2; ++f) out.spread[f] = need(kSpreadJointNames[f]);
  for (int f = 0; f < 3; ++f) {
    out.proximal[f] = need(kProximalJointNames[f]);
    out.distal[f] = need(kDistalJointNames[f]);
  }
  for (int f = 0; f < 3; ++f)
    if (model.joints[out.distal[f]].mimic_of != kProximalJointNames[f])
      throw InputError(model.urdf_path,
                       std::string("joint ") + kDistalJointNames[f] + " must mimic " + kProximalJointNames[f]);
  if (model.joints[out.spread[1]].mimic_of != kSpreadJointNames[0])
    throw InputError(model.urdf_path, "joint f2_spread must mimic f1_spread");
  if (const std::string why = disagreement(model, geometry); !why.empty())
    throw InputError(model.urdf_path, "disagrees with gripsim::BarrettGeometry: " + why);
  return out;
}

int fingerOfLinkName(const std::string& name) {
  if (name.size() > 3 && name[0] == 'f' && name[2] == '_' && name[1] >= '1' && name[1] <= '3') return name[1] - '1';
  return -1;
}

}  // namespace gripsim::physics
