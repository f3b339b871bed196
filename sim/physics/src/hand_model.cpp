// The Barrett hand (DESIGN 5, issue 4 "Hand model"): models/barrett/barrett.urdf parsed with
// urdfdom, its meshes loaded with assimp, built into a fixed-base btMultiBody behind a
// motorised x, y, z, yaw mount.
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

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "gripsim/error.hpp"
#include "gripsim/physics/scene.hpp"

namespace gripsim::physics {
namespace {

btTransform toBt(const urdf::Pose& p) {
  return btTransform(btQuaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                     btVector3(p.position.x, p.position.y, p.position.z));
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

// Loads every mesh of a file (OBJ, STL, ... through assimp) as one triangle soup, scaled by the
// URDF's scale (the committed meshes are in mm with scale 0.001). No GenNormals: it splits
// shared vertices (toolchain.md).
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
  const btTransform origin = toBt(in.origin);
  const btMatrix3x3 principal(axes(0, 0), axes(0, 1), axes(0, 2), axes(1, 0), axes(1, 1), axes(1, 2),
                              axes(2, 0), axes(2, 1), axes(2, 2));
  out.inertial_origin = btTransform(origin.getBasis() * principal, origin.getOrigin());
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
        link.visual_origin = toBt(l.visual->origin);
      }
    if (l.collision)
      if (const urdf::Mesh* m = meshOf(l.collision->geometry)) {
        link.collision = meshes.load(l.name, *m);
        link.collision_origin = toBt(l.collision->origin);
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
      joint.origin = toBt(j->parent_to_joint_origin_transform);
      btVector3 axis(j->axis.x, j->axis.y, j->axis.z);
      if (joint.type != HandModel::Joint::Type::Fixed) {
        if (!(axis.length() > 1e-9)) throw InputError(urdf_path, "joint " + j->name + " has a zero axis");
        axis.normalize();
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

// ---------------------------------------------------------------------------------------------

namespace {

constexpr int kMountLinks = 3;             // x, y, z carriages; the palm is multibody link 3
constexpr double kCarriageMassKg = 0.05;   // small, so the mount adds little inertia
constexpr double kCarriageInertia = 1e-5;  // kg m^2
constexpr double kMountForceN = 400;       // per translation axis: holds hand and object
constexpr double kMountTorqueNm = 40;      // yaw
constexpr double kMountTimeConstantS = 0.01;    // mount position servo
constexpr double kJointTimeConstantS = 0.005;   // spread and distal position servos
constexpr double kDistalHoldFactor = 2;         // a closing distal servo's torque, in closing torques
constexpr double kColliderMargin_m = 0.001;     // toolchain.md: the default 0.04 m wrecks small parts

const char* const kSpreadNames[2] = {"f1_spread", "f2_spread"};
const char* const kProximalNames[3] = {"f1_proximal", "f2_proximal", "f3_proximal"};
const char* const kDistalNames[3] = {"f1_distal", "f2_distal", "f3_distal"};

// The planner and the physics must see one hand: the description's knuckles, spread axes,
// link length and distal coupling must be BarrettGeometry's (DESIGN 3). Empty when they are.
std::string disagreement(const HandModel& model, const BarrettGeometry& g) {
  auto jointTransform = [&](const std::string& name, double q) {
    const HandModel::Joint& j = model.joints[model.jointIndex(name)];
    const btTransform motion(j.type == HandModel::Joint::Type::Prismatic ? btQuaternion::getIdentity() : btQuaternion(j.axis, q),
                             j.type == HandModel::Joint::Type::Prismatic ? j.axis * q : btVector3(0, 0, 0));
    return j.type == HandModel::Joint::Type::Fixed ? j.origin : j.origin * motion;
  };
  // The chain from the palm to a finger's base link (fixed and spread joints).
  auto palmToLink = [&](std::string link, double spread) {
    btTransform t = btTransform::getIdentity();
    while (link != model.links[0].name) {
      const auto it = std::find_if(model.joints.begin(), model.joints.end(), [&](const auto& j) { return j.child == link; });
      const auto& jt = *it;
      const double q = jt.mimic_of.empty() ? spread : jt.mimic_multiplier * spread + jt.mimic_offset_rad;
      t = jointTransform(jt.name, q) * t;
      link = jt.parent;
    }
    return t;
  };
  std::ostringstream why;
  for (double spread : {0.0, kPi / 3}) {
    for (int f = 0; f < 3; ++f) {
      const std::string prox = kProximalNames[f];
      const HandModel::Joint& pj = model.joints[model.jointIndex(prox)];
      const btTransform knuckle = palmToLink(pj.parent, spread) * pj.origin;
      const FingerLine line = fingerLine(g, f, spread);
      const double error_mm = std::hypot(knuckle.getOrigin().x() * 1e3 - line.knuckle_mm.x(),
                                         knuckle.getOrigin().y() * 1e3 - line.knuckle_mm.y());
      if (error_mm > 0.1) {
        why << prox << " sits " << error_mm << " mm from BarrettGeometry's knuckle";
        return why.str();
      }
    }
  }
  for (int f = 0; f < 3; ++f) {
    const HandModel::Joint& d = model.joints[model.jointIndex(kDistalNames[f])];
    if (std::abs(d.origin.getOrigin().length() * 1e3 - g.proximal_mm) > 0.1)
      return std::string(kDistalNames[f]) + " is not proximal_mm from its knuckle";
    if (std::abs(d.mimic_multiplier - g.distal_coupling) > 1e-6 || std::abs(d.mimic_offset_rad - g.distal_offset_rad) > 1e-6)
      return std::string(kDistalNames[f]) + "'s mimic is not BarrettGeometry's distal coupling";
  }
  return {};
}

btQuaternion rotationOf(const btMatrix3x3& m) {
  btQuaternion q;
  m.getRotation(q);
  return q;
}

}  // namespace

struct HandInstance::Impl {
  btMultiBodyDynamicsWorld& world;
  const HandModel& model;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;  // motors and limits
  std::vector<int> link_finger;                                       // per multibody link
  std::vector<HandInstance::Segment> link_segment;                    // per multibody link

  std::array<btMultiBodyJointMotor*, 4> mount{};                       // x, y, z, yaw
  std::array<double, 4> mount_target{}, mount_velocity{};
  std::array<int, 2> spread_joint{};                                   // model joint indices
  std::array<int, 3> proximal_joint{}, distal_joint{};
  std::array<btMultiBodyJointMotor*, 2> spread_motor{};
  std::array<btMultiBodyJointMotor*, 3> proximal_motor{}, distal_motor{};
  double spread_target = 0;
  bool closing = false;
  double close_velocity = 0;
  std::array<double, 3> close_torque{};
  std::array<bool, 3> broken_away{};
  std::array<double, 3> open_rad{};  // proximal angle an open finger holds (placePalm's pre-shape)

  Impl(btMultiBodyDynamicsWorld& w, const HandModel& m) : world(w), model(m) {}
  // Building the instance, in this order.
  void findJoints(const BarrettGeometry& geometry);
  void buildBody();
  void addLinkColliders();
  void addCarriageColliders();
  void addMotorsAndLimits();
  static int mbLinkOfModelLink(int i) { return kMountLinks + i; }
  static int mbLinkOfJoint(int j) { return kMountLinks + j + 1; }
  const HandModel::Joint& joint(int j) const { return model.joints[j]; }
  // q the joint should have given its mimic source (the URDF relation).
  double mimicTarget(int j) const {
    const auto& jt = joint(j);
    const int src = model.jointIndex(jt.mimic_of);
    return jt.mimic_multiplier * body->getJointPos(mbLinkOfJoint(src)) + jt.mimic_offset_rad;
  }
  btMultiBodyJointMotor* addMotor(int mb_link) {
    auto motor = std::make_unique<btMultiBodyJointMotor>(body.get(), mb_link, 0, 0.0, 0.0);
    btMultiBodyJointMotor* raw = motor.get();
    world.addMultiBodyConstraint(raw);
    constraints.push_back(std::move(motor));
    return raw;
  }
  void refreshTransforms() {
    btAlignedObjectArray<btQuaternion> rot;
    btAlignedObjectArray<btVector3> pos;
    body->forwardKinematics(rot, pos);
    body->updateCollisionObjectWorldTransforms(rot, pos);
  }
  // Link frame (URDF) of model link i in the world.
  btTransform modelLinkWorld(int i) const {
    const int mb = mbLinkOfModelLink(i);
    const btTransform com(body->localFrameToWorld(mb, btMatrix3x3::getIdentity()),
                          body->localPosToWorld(mb, btVector3(0, 0, 0)));
    return com * model.links[i].inertial_origin.inverse();
  }
};

// The hand's joints by name, checked against the planner's hand (DESIGN 3).
void HandInstance::Impl::findJoints(const BarrettGeometry& geometry) {
  auto need = [&](const char* name) {
    const int j = model.jointIndex(name);
    if (j < 0) throw InputError(model.urdf_path, std::string("the hand has no joint ") + name);
    if (model.joints[j].type != HandModel::Joint::Type::Revolute)
      throw InputError(model.urdf_path, std::string("joint ") + name + " must be revolute");
    return j;
  };
  for (int f = 0; f < 2; ++f) spread_joint[f] = need(kSpreadNames[f]);
  for (int f = 0; f < 3; ++f) {
    proximal_joint[f] = need(kProximalNames[f]);
    distal_joint[f] = need(kDistalNames[f]);
  }
  for (int f = 0; f < 3; ++f)
    if (model.joints[distal_joint[f]].mimic_of != kProximalNames[f])
      throw InputError(model.urdf_path, std::string("joint ") + kDistalNames[f] + " must mimic " + kProximalNames[f]);
  if (model.joints[spread_joint[1]].mimic_of != kSpreadNames[0])
    throw InputError(model.urdf_path, "joint f2_spread must mimic f1_spread");
  if (const std::string why = disagreement(model, geometry); !why.empty())
    throw InputError(model.urdf_path, "disagrees with gripsim::BarrettGeometry: " + why);
}

// The mount's x, y, z carriages, then the palm on the yaw joint, then the URDF tree, in the world.
void HandInstance::Impl::buildBody() {
  const int n_links = kMountLinks + static_cast<int>(model.links.size());
  body = std::make_unique<btMultiBody>(n_links, 0.0, btVector3(0, 0, 0), true, false);
  btMultiBody& mb = *body;
  const btVector3 carriage_inertia(kCarriageInertia, kCarriageInertia, kCarriageInertia);
  const btVector3 zero(0, 0, 0);
  const btQuaternion identity = btQuaternion::getIdentity();
  mb.setupPrismatic(0, kCarriageMassKg, carriage_inertia, -1, identity, btVector3(1, 0, 0), zero, zero, true);
  mb.setupPrismatic(1, kCarriageMassKg, carriage_inertia, 0, identity, btVector3(0, 1, 0), zero, zero, true);
  mb.setupPrismatic(2, kCarriageMassKg, carriage_inertia, 1, identity, btVector3(0, 0, 1), zero, zero, true);

  // Bullet's link frames are centre-of-mass frames along the principal axes; a link's joint
  // axis, pivot offsets and zero rotation are re-expressed from the URDF link frames.
  auto inertiaOf = [&](int i) {
    const auto& I = model.links[i].inertia_diag_kgm2;
    return btVector3(I[0], I[1], I[2]);
  };
  {
    const btTransform& Ip = model.links[0].inertial_origin;
    const btMatrix3x3 Rt = Ip.getBasis().transpose();
    mb.setupRevolute(3, model.links[0].mass_kg, inertiaOf(0), 2, rotationOf(Ip.getBasis()).inverse(),
                     Rt * btVector3(0, 0, 1), zero, Rt * Ip.getOrigin(), true);
  }
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const HandModel::Joint& jt = model.joints[j];
    const int child = static_cast<int>(j) + 1;
    const int parent = model.linkIndex(jt.parent);
    const btTransform& Ip = model.links[parent].inertial_origin;
    const btTransform& Ic = model.links[child].inertial_origin;
    const btMatrix3x3 zero_rot = Ip.getBasis().transpose() * jt.origin.getBasis() * Ic.getBasis();
    const btQuaternion rot_parent_to_this = rotationOf(zero_rot).inverse();
    const btVector3 parent_com_to_pivot = Ip.inverse() * jt.origin.getOrigin();
    const btVector3 pivot_to_com = Ic.getBasis().transpose() * Ic.getOrigin();
    const btVector3 axis = Ic.getBasis().transpose() * jt.axis;
    const int i = mbLinkOfModelLink(child), p = mbLinkOfModelLink(parent);
    const double m = model.links[child].mass_kg;
    switch (jt.type) {
      case HandModel::Joint::Type::Revolute:
      case HandModel::Joint::Type::Continuous:
        mb.setupRevolute(i, m, inertiaOf(child), p, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com, true);
        break;
      case HandModel::Joint::Type::Prismatic:
        mb.setupPrismatic(i, m, inertiaOf(child), p, rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com, true);
        break;
      case HandModel::Joint::Type::Fixed:
        mb.setupFixed(i, m, inertiaOf(child), p, rot_parent_to_this, parent_com_to_pivot, pivot_to_com);
        break;
    }
  }
  mb.finalizeMultiDof();
  mb.setBaseWorldTransform(btTransform::getIdentity());
  mb.setHasSelfCollision(false);  // fingers never touch the palm or each other in a planar grip
  world.addMultiBody(&mb);
}

// One convex hull per link, its vertices moved into the link's centre-of-mass frame, and which
// finger each multibody link belongs to (name prefix f1_, f2_, f3_) for the trial's contacts.
void HandInstance::Impl::addLinkColliders() {
  btMultiBody& mb = *body;
  link_finger.assign(mb.getNumLinks(), -1);
  link_segment.assign(mb.getNumLinks(), HandInstance::Segment::Other);
  for (std::size_t i = 1; i < model.links.size(); ++i) {
    const std::string& name = model.links[i].name;
    if (name.size() > 3 && name[0] == 'f' && name[2] == '_' && name[1] >= '1' && name[1] <= '3')
      link_finger[mbLinkOfModelLink(static_cast<int>(i))] = name[1] - '1';
  }
  for (int f = 0; f < 3; ++f) {
    link_segment[mbLinkOfJoint(proximal_joint[f])] = HandInstance::Segment::Proximal;
    link_segment[mbLinkOfJoint(distal_joint[f])] = HandInstance::Segment::Distal;
  }
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const HandModel::Link& link = model.links[i];
    if (!link.collision) continue;
    const btTransform com_from_mesh = link.inertial_origin.inverse() * link.collision_origin;
    auto shape = std::make_unique<btConvexHullShape>();
    for (const auto& v : link.collision->vertices_m)
      shape->addPoint(com_from_mesh * btVector3(v[0], v[1], v[2]), false);
    shape->setMargin(kColliderMargin_m);
    shape->recalcLocalAabb();  // after setMargin (toolchain.md inertia trap)
    const int mb_link = mbLinkOfModelLink(static_cast<int>(i));
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, mb_link);
    col->setCollisionShape(shape.get());
    setHandLink(*col);  // the scene's combine rules give its contacts the object's friction
    col->setRestitution(0.0);
    col->setActivationState(DISABLE_DEACTIVATION);
    world.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::AllFilter);
    mb.getLink(mb_link).m_collider = col.get();
    shapes.push_back(std::move(shape));
    colliders.push_back(std::move(col));
  }
}

// The carriages get colliders that touch nothing (filter group and mask 0): Bullet solves a
// multibody constraint only inside the simulation island of its link's collider, and drops
// the motors of a link that has none.
void HandInstance::Impl::addCarriageColliders() {
  btMultiBody& mb = *body;
  auto dot = std::make_unique<btSphereShape>(kColliderMargin_m);
  for (int k = 0; k < kMountLinks; ++k) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(&mb, k);
    col->setCollisionShape(dot.get());
    col->setCollisionFlags(col->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
    col->setActivationState(DISABLE_DEACTIVATION);
    world.addCollisionObject(col.get(), 0, 0);
    mb.getLink(k).m_collider = col.get();
    colliders.push_back(std::move(col));
  }
  shapes.push_back(std::move(dot));
}

// Mount position servos, spread and distal position servos, proximal velocity motors, and the
// URDF joint limits.
void HandInstance::Impl::addMotorsAndLimits() {
  for (int k = 0; k < 4; ++k) mount[k] = addMotor(k);
  for (int f = 0; f < 2; ++f) spread_motor[f] = addMotor(mbLinkOfJoint(spread_joint[f]));
  for (int f = 0; f < 3; ++f) {
    proximal_motor[f] = addMotor(mbLinkOfJoint(proximal_joint[f]));
    distal_motor[f] = addMotor(mbLinkOfJoint(distal_joint[f]));
  }
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const auto& jt = model.joints[j];
    if (jt.type != HandModel::Joint::Type::Revolute && jt.type != HandModel::Joint::Type::Prismatic) continue;
    auto limit = std::make_unique<btMultiBodyJointLimitConstraint>(body.get(), mbLinkOfJoint(static_cast<int>(j)),
                                                                   jt.lower_rad, jt.upper_rad);
    world.addMultiBodyConstraint(limit.get());
    constraints.push_back(std::move(limit));
  }
}

HandInstance::HandInstance(btMultiBodyDynamicsWorld& world, const HandModel& model, const BarrettGeometry& geometry)
    : impl_(std::make_unique<Impl>(world, model)) {
  Impl& d = *impl_;
  d.findJoints(geometry);
  d.buildBody();
  d.addLinkColliders();
  d.addCarriageColliders();
  d.addMotorsAndLimits();
  placePalm(btVector3(0, 0, 0), 0.0, 0.0);
}

// Impl's members then free constraints, colliders, shapes and the body, in that order.
HandInstance::~HandInstance() {
  Impl& d = *impl_;
  for (auto& c : d.constraints) d.world.removeMultiBodyConstraint(c.get());
  for (auto& c : d.colliders) d.world.removeCollisionObject(c.get());
  d.world.removeMultiBody(d.body.get());
}

void HandInstance::setPalmTarget(const btVector3& centre_m, double yaw_rad) {
  setPalmTarget(centre_m, yaw_rad, btVector3(0, 0, 0));
}

void HandInstance::setPalmTarget(const btVector3& centre_m, double yaw_rad, const btVector3& velocity_mps) {
  Impl& d = *impl_;
  d.mount_target = {centre_m.x(), centre_m.y(), centre_m.z(), yaw_rad};
  d.mount_velocity = {velocity_mps.x(), velocity_mps.y(), velocity_mps.z(), 0.0};
}

void HandInstance::placePalm(const btVector3& centre_m, double yaw_rad, double spread_rad,
                             const std::array<double, 3>& proximal_rad) {
  Impl& d = *impl_;
  btMultiBody& mb = *d.body;
  setPalmTarget(centre_m, yaw_rad);
  for (int k = 0; k < 4; ++k) {
    mb.setJointPos(k, d.mount_target[k]);
    mb.setJointVel(k, 0);
  }
  d.spread_target = spread_rad;
  for (int i = kMountLinks; i < mb.getNumLinks(); ++i)
    if (mb.getLink(i).m_dofCount == 1) mb.setJointVel(i, 0);
  for (int f = 0; f < 2; ++f) {
    const int j = d.spread_joint[f];
    const auto& jt = d.joint(j);
    mb.setJointPos(Impl::mbLinkOfJoint(j), jt.mimic_of.empty() ? spread_rad
                                                                 : jt.mimic_multiplier * spread_rad + jt.mimic_offset_rad);
  }
  for (int f = 0; f < 3; ++f) {
    const auto& prox = d.joint(d.proximal_joint[f]);
    d.open_rad[f] = std::clamp(proximal_rad[f], prox.lower_rad, prox.upper_rad);
    mb.setJointPos(Impl::mbLinkOfJoint(d.proximal_joint[f]), d.open_rad[f]);
  }
  for (int f = 0; f < 3; ++f) mb.setJointPos(Impl::mbLinkOfJoint(d.distal_joint[f]), d.mimicTarget(d.distal_joint[f]));
  d.closing = false;
  d.broken_away = {};
  d.refreshTransforms();
}

void HandInstance::setSpreadTarget(double spread_rad) { impl_->spread_target = spread_rad; }

void HandInstance::closeFingers(double velocity_radps, const std::array<double, 3>& torque_nm) {
  Impl& d = *impl_;
  d.closing = true;
  d.close_velocity = velocity_radps;
  for (int f = 0; f < 3; ++f)
    d.close_torque[f] = std::clamp(torque_nm[f], 0.0, d.joint(d.proximal_joint[f]).effort_nm);
}

void HandInstance::openFingers() {
  impl_->closing = false;
  impl_->broken_away = {};
}

void HandInstance::breakAway(int finger) { impl_->broken_away.at(finger) = impl_->closing; }

bool HandInstance::brokenAway(int finger) const { return impl_->broken_away.at(finger); }

void HandInstance::preStep(double dt_s) {
  Impl& d = *impl_;
  btMultiBody& mb = *d.body;
  const double kp_mount = std::min(1.0, dt_s / kMountTimeConstantS);
  const double kp_joint = std::min(1.0, dt_s / kJointTimeConstantS);
  for (int k = 0; k < 4; ++k) {
    d.mount[k]->setPositionTarget(d.mount_target[k], kp_mount);
    d.mount[k]->setVelocityTarget(d.mount_velocity[k], 1.0);
    d.mount[k]->setMaxAppliedImpulse((k < 3 ? kMountForceN : kMountTorqueNm) * dt_s);
  }
  for (int f = 0; f < 2; ++f) {
    const auto& jt = d.joint(d.spread_joint[f]);
    const double target = jt.mimic_of.empty() ? d.spread_target : jt.mimic_multiplier * d.spread_target + jt.mimic_offset_rad;
    d.spread_motor[f]->setPositionTarget(target, kp_joint);
    d.spread_motor[f]->setVelocityTarget(0.0, 1.0);
    d.spread_motor[f]->setMaxAppliedImpulse(jt.effort_nm * dt_s);
  }
  for (int f = 0; f < 3; ++f) {
    const auto& prox = d.joint(d.proximal_joint[f]);
    btMultiBodyJointMotor* motor = d.proximal_motor[f];
    if (d.closing) {
      // Torque-limited velocity motor: stalls at contact like the real hand's (toolchain.md).
      // The commanded speed tapers to zero at the upper limit (the real hand's motor stops
      // there) instead of pressing the soft limit constraint, which then gives about 1 deg.
      const double q = mb.getJointPos(Impl::mbLinkOfJoint(d.proximal_joint[f]));
      const double speed = std::min(d.close_velocity, std::max(0.0, prox.upper_rad - q) / kJointTimeConstantS);
      motor->setPositionTarget(0.0, 0.0);
      motor->setVelocityTarget(speed, 1.0);
      motor->setMaxAppliedImpulse(d.close_torque[f] * dt_s);
    } else {
      motor->setPositionTarget(d.open_rad[f], kp_joint);
      motor->setVelocityTarget(0.0, 1.0);
      motor->setMaxAppliedImpulse(prox.effort_nm * dt_s);
    }
    const int dj = d.distal_joint[f];
    const auto& dist = d.joint(dj);
    if (d.broken_away[f]) {
      // After the breakaway: a torque-limited velocity motor, tapering at the upper limit as
      // the proximal one does.
      const double q = mb.getJointPos(Impl::mbLinkOfJoint(dj));
      const double v = dist.mimic_multiplier * d.close_velocity;
      d.distal_motor[f]->setPositionTarget(0.0, 0.0);
      d.distal_motor[f]->setVelocityTarget(std::min(v, std::max(0.0, dist.upper_rad - q) / kJointTimeConstantS), 1.0);
      d.distal_motor[f]->setMaxAppliedImpulse(std::min(d.close_torque[f], dist.effort_nm) * dt_s);
      continue;
    }
    // Distal slaved to the proximal through its mimic relation, position plus feed-forward.
    // While closing it is driven by the finger's one motor through the non-backdrivable
    // drive, so it holds at most what the proximal joint holds, twice the closing torque
    // (the trial's ratchets): a servo at the URDF effort squeezed objects caught between the
    // two links with 170 N (the duck's best grip).
    const double prox_vel = mb.getJointVel(Impl::mbLinkOfJoint(d.proximal_joint[f]));
    const double hold_nm = d.closing ? std::min(kDistalHoldFactor * d.close_torque[f], dist.effort_nm) : dist.effort_nm;
    d.distal_motor[f]->setPositionTarget(d.mimicTarget(dj), kp_joint);
    d.distal_motor[f]->setVelocityTarget(dist.mimic_multiplier * prox_vel, 1.0);
    d.distal_motor[f]->setMaxAppliedImpulse(hold_nm * dt_s);
  }
}

btMultiBody* HandInstance::body() const { return impl_->body.get(); }

btTransform HandInstance::palmTransform() const { return impl_->modelLinkWorld(0); }

btVector3 HandInstance::palmCentre() const { return palmTransform().getOrigin(); }

double HandInstance::proximalAngle(int finger) const {
  return impl_->body->getJointPos(Impl::mbLinkOfJoint(impl_->proximal_joint.at(finger)));
}

double HandInstance::distalAngle(int finger) const {
  return impl_->body->getJointPos(Impl::mbLinkOfJoint(impl_->distal_joint.at(finger)));
}

// hand_model.hpp: joints[i] has child links[i + 1].
btTransform HandInstance::distalTransform(int finger) const { return impl_->modelLinkWorld(impl_->distal_joint.at(finger) + 1); }

double HandInstance::spreadAngle() const {
  return impl_->body->getJointPos(Impl::mbLinkOfJoint(impl_->spread_joint[0]));
}

std::vector<std::pair<std::string, btTransform>> HandInstance::linkTransforms() const {
  std::vector<std::pair<std::string, btTransform>> out;
  for (std::size_t i = 0; i < impl_->model.links.size(); ++i)
    out.emplace_back(impl_->model.links[i].name, impl_->modelLinkWorld(static_cast<int>(i)));
  return out;
}

HandInstance::Segment HandInstance::segmentOfLink(int multibody_link) const {
  if (multibody_link < 0 || multibody_link >= static_cast<int>(impl_->link_segment.size())) return Segment::Other;
  return impl_->link_segment[static_cast<std::size_t>(multibody_link)];
}

int HandInstance::fingerOfLink(int multibody_link) const {
  if (multibody_link < 0 || multibody_link >= static_cast<int>(impl_->link_finger.size())) return -1;
  return impl_->link_finger[multibody_link];
}

}  // namespace gripsim::physics
