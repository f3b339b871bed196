// The MuJoCo adapter's compiled scene (mujoco_model.hpp).
#include "mujoco_model.hpp"

#include <cctype>
#include <cstring>
#include <list>
#include <mutex>
#include <utility>

#include "gripsim/error.hpp"
#include "gripsim/physics/object_model.hpp"
#include "mujoco_mjcf.hpp"

namespace gripsim::physics {

MujocoModel compileMjcf(const std::string& xml, const HandModel& hand) {
  const std::string& source = hand.urdf_path;
  static std::mutex parser;  // the XML parser is not known to be reentrant
  std::lock_guard<std::mutex> lock(parser);
  const std::unique_ptr<mjVFS> vfs(new mjVFS);  // about 2 MB: off the stack, not zeroed
  mj_defaultVFS(vfs.get());
  const char* name = "gripsim.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw InputError(source, "MuJoCo: cannot hold the scene's model in memory");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) {
    std::string why;
    for (const char* c = error; *c;) {
      if (std::strncmp(c, "link", 4) == 0 && std::isdigit(static_cast<unsigned char>(c[4]))) {
        char* end = nullptr;
        const unsigned long i = std::strtoul(c + 4, &end, 10);
        if (i < hand.links.size()) {
          why += "link " + hand.links[i].name;
          c = end;
          continue;
        }
      }
      if (*c != '\n') why += *c;
      else if (c[1]) why += "; ";
      ++c;
    }
    throw InputError(source, "MuJoCo rejected the scene: " + why);
  }
  return MujocoModel(m);
}

namespace {

// A model is 30-100 KB (32 KB for a two-piece outline): 64 objects' models are a few MB, more
// than a campaign's threads work on at a time, and a round over many objects (a benchmark's,
// a fidelity study's) still finds its models.
constexpr std::size_t kCachedObjects = 64;

// The scene's text with the trial's own values standing in: mu and the pads' torsion as 1 or
// 0 (a zero changes the pairs' condim), the object's mass and inertia as 1. The object's
// frame and everything else is the trial's.
std::string objectKey(const EngineSetup& s, const HandModel& hand, const Transform& body_from_contour) {
  ObjectModel object = *s.object;
  object.mass.mass_kg = 1;
  object.mass.principal_kgmm2 = Eigen::Vector3d(1e6, 1e6, 1e6);
  EngineSetup key = s;
  key.object = &object;
  key.mu = s.mu > 0 ? 1 : 0;
  key.pad_torsion_m = s.pad_torsion_m > 0 ? 1 : 0;
  return sceneMjcf(key, hand, body_from_contour);
}

// Whether pair p is between the object and a hand link (the table is the world body's, 0).
// MuJoCo orders a pair's two geoms itself.
bool handObjectPair(const mjModel* m, int p, int object) {
  const int b1 = m->geom_bodyid[m->pair_geom1[p]], b2 = m->geom_bodyid[m->pair_geom2[p]];
  return (b1 == object && b2 != object && b2 != 0) || (b2 == object && b1 != object && b1 != 0);
}

// The trial's values in a copy of its object's model, as sceneMjcf writes them: the object's
// mass and principal inertia, mu and the torsion on every hand-object pair.
void setTrialValues(mjModel* m, const EngineSetup& s) {
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  GRIPSIM_DEMAND(object >= 0);
  const auto& mp = s.object->mass;
  m->body_mass[object] = mp.mass_kg;
  for (int k = 0; k < 3; ++k) m->body_inertia[3 * object + k] = mp.principal_kgmm2[k] * 1e-6;
  for (int p = 0; p < m->npair; ++p)
    if (handObjectPair(m, p, object)) {
      m->pair_friction[5 * p] = m->pair_friction[5 * p + 1] = s.mu;
      m->pair_friction[5 * p + 2] = s.pad_torsion_m;
    }
  mjData* d = mj_makeData(m);
  GRIPSIM_DEMAND(d != nullptr);
  mj_setConst(m, d);  // the masses' derived constants: subtree masses, invweights, meaninertia
  mj_deleteData(d);
}

struct Cache {
  std::mutex mutex;
  std::list<std::pair<std::string, std::shared_ptr<const mjModel>>> models;  // most recent first
};

std::shared_ptr<const mjModel> objectModel(const std::string& key, const HandModel& hand) {
  static Cache cache;
  {
    std::lock_guard<std::mutex> lock(cache.mutex);
    for (auto it = cache.models.begin(); it != cache.models.end(); ++it)
      if (it->first == key) {
        cache.models.splice(cache.models.begin(), cache.models, it);
        return it->second;
      }
  }
  std::shared_ptr<const mjModel> m(compileMjcf(key, hand).release(), MujocoModelDeleter());
  std::lock_guard<std::mutex> lock(cache.mutex);
  cache.models.emplace_front(key, m);
  if (cache.models.size() > kCachedObjects) cache.models.pop_back();
  return m;
}

}  // namespace

MujocoModel sceneModel(const EngineSetup& s, const HandModel& hand, const Transform& body_from_contour) {
  const std::shared_ptr<const mjModel> object = objectModel(objectKey(s, hand, body_from_contour), hand);
  MujocoModel m(mj_copyModel(nullptr, object.get()));
  GRIPSIM_DEMAND(m != nullptr);
  setTrialValues(m.get(), s);
  return m;
}

}  // namespace gripsim::physics
