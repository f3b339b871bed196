// The campaign file (scenes/campaigns/README.md): YAML read with yaml-cpp, every problem reported
// as "<file>:<line>: key '<key>': <problem>" through InputError.
#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include <yaml-cpp/yaml.h>

#include "campaign_util.hpp"
#include "gripsim/error.hpp"
#include "gripsim/format.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/trial_fields.hpp"

namespace gripsim::campaign {
namespace {

bool fileExists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string joinPath(const std::string& dir, const std::string& rel) {
  if (rel.empty() || rel[0] == '/' || dir.empty() || dir == ".") return rel;
  return dir + "/" + rel;
}

// A located reader over one YAML document.
class Reader {
public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
    throw InputError(where(at), key.empty() ? what : "key '" + key + "': " + what);
  }
  std::string where(const YAML::Node& at) const {
    const YAML::Mark m = at.Mark();
    return m.is_null() ? file_ : file_ + ":" + std::to_string(m.line + 1);
  }

  // Calls fn(key, key node, value node) for each entry of a map, refusing unknown and
  // repeated keys.
  void forEach(const YAML::Node& map, const std::string& section, const std::set<std::string>& allowed,
               const std::function<void(const std::string&, const YAML::Node&, const YAML::Node&)>& fn) const {
    if (!map.IsMap()) fail(map, section, "expected a mapping of keys");
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, section, "keys must be plain names");
      const std::string k = it->first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(it->first, k, "unknown key" + std::string(section.empty() ? "" : " in '" + section + "'") +
                               " (allowed: " + list + ")");
      }
      if (!seen.insert(k).second) fail(it->first, k, "given twice");
      fn(k, it->first, it->second);
    }
  }

  double number(const YAML::Node& key, const std::string& k, const YAML::Node& v,
                const char* expected = "expected a number") const {
    double x = 0;
    if (!scalarNumber(v, &x)) fail(key, k, expected);
    return x;
  }
  static bool scalarNumber(const YAML::Node& v, double* x) {
    if (!v.IsScalar() || v.Tag() == "!") return false;  // "!" marks a quoted string
    const std::string& s = v.Scalar();
    if (s.empty()) return false;
    char* end = nullptr;
    *x = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(*x);
  }
  long integer(const YAML::Node& key, const std::string& k, const YAML::Node& v, long lo,
               long hi = 1000000) const {
    const double x = number(key, k, v, "expected an integer");
    if (x != std::floor(x) || std::abs(x) > 1e15) fail(key, k, "expected an integer");
    if (x < lo) fail(key, k, "must be at least " + std::to_string(lo));
    if (x > hi) fail(key, k, "must be at most " + std::to_string(hi));
    return static_cast<long>(x);
  }
  std::uint64_t seed(const YAML::Node& key, const std::string& k, const YAML::Node& v) const {
    if (!v.IsScalar()) fail(key, k, "expected a non-negative integer");
    const std::string& s = v.Scalar();
    std::uint64_t x = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
    if (ec != std::errc() || p != s.data() + s.size()) fail(key, k, "expected a non-negative integer");
    return x;
  }
  std::string text(const YAML::Node& key, const std::string& k, const YAML::Node& v) const {
    if (!v.IsScalar() || v.Scalar().empty()) fail(key, k, "expected a non-empty string");
    return v.Scalar();
  }
  physics::EngineKind engine(const YAML::Node& key, const std::string& k, const YAML::Node& v) const {
    const std::optional<physics::EngineKind> e = v.IsScalar() ? physics::parseEngine(v.Scalar()) : std::nullopt;
    if (!e)
      fail(key, k, "expected " + physics::engineChoices() + (v.IsScalar() ? ", got '" + v.Scalar() + "'" : ""));
    return *e;
  }
  bool boolean(const YAML::Node& key, const std::string& k, const YAML::Node& v) const {
    if (v.IsScalar()) {
      const std::string& s = v.Scalar();
      if (s == "true" || s == "yes") return true;
      if (s == "false" || s == "no") return false;
    }
    fail(key, k, "expected true or false");
  }

private:
  std::string file_;
};

// A condition axis: a number, a list of numbers, or a seeded distribution.
struct Axis : ConditionDistribution {
  YAML::Node key;
  std::string name;
};

Axis readAxis(const Reader& r, const std::string& k, const YAML::Node& key, const YAML::Node& v,
              double default_value) {
  Axis ax;
  ax.key = key;
  ax.name = k;
  ax.values = {default_value};
  const char* expected = "expected a number, a list of numbers or {uniform|normal|choice: [...]}";
  double x = 0;
  if (Reader::scalarNumber(v, &x)) {
    ax.values = {x};
  } else if (v.IsSequence()) {
    ax.values.clear();
    for (const auto& e : v) {
      if (!Reader::scalarNumber(e, &x)) r.fail(key, k, "expected a number or a list of numbers");
      ax.values.push_back(x);
    }
    if (ax.values.empty()) r.fail(key, k, "the list is empty");
  } else if (v.IsMap()) {
    bool have = false;
    r.forEach(v, k, {"uniform", "normal", "choice", "min", "max"},
              [&](const std::string& dk, const YAML::Node& dkey, const YAML::Node& dv) {
                if (dk == "min" || dk == "max") {
                  (dk == "min" ? ax.lo : ax.hi) = r.number(dkey, dk, dv);
                  return;
                }
                if (have) r.fail(dkey, dk, "give one distribution per axis");
                have = true;
                std::vector<double> p;
                bool bad = !dv.IsSequence();
                if (dv.IsSequence())
                  for (const auto& e : dv) {
                    bad = bad || !Reader::scalarNumber(e, &x);
                    p.push_back(x);
                  }
                if (dk == "choice") {
                  if (p.empty() || bad) r.fail(dkey, dk, "expected a non-empty list of numbers");
                  ax.kind = Axis::Choice;
                  ax.values = p;
                } else {
                  if (p.size() != 2 || bad)
                    r.fail(dkey, dk, dk == "uniform" ? "expected [low, high]" : "expected [mean, sd]");
                  ax.kind = dk == "uniform" ? Axis::Uniform : Axis::Normal;
                  ax.a = p[0];
                  ax.b = p[1];
                  if (dk == "uniform" && !(p[0] <= p[1])) r.fail(dkey, dk, "low must not exceed high");
                  if (dk == "normal" && !(p[1] >= 0)) r.fail(dkey, dk, "the sd must not be negative");
                }
              });
    if (!have) r.fail(key, k, "a distribution needs one of uniform, normal, choice");
    if (ax.kind != Axis::Normal && (std::isfinite(ax.lo) || std::isfinite(ax.hi)))
      r.fail(key, k, "min and max only clamp a normal distribution");
  } else {
    r.fail(key, k, expected);
  }
  return ax;
}

ConfigSelection readSelection(const Reader& r, const YAML::Node& key, const YAML::Node& v,
                              ConfigSelection sel) {
  if (v.IsScalar() && v.Scalar() == "all") {
    sel.all = true;
    return sel;
  }
  if (!v.IsMap()) r.fail(key, "configurations", "expected 'all' or {top: K, sample: S}");
  r.forEach(v, "configurations", {"all", "top", "sample"},
            [&](const std::string& k, const YAML::Node& kk, const YAML::Node& vv) {
              if (k == "all") sel.all = r.boolean(kk, k, vv);
              if (k == "top") sel.top = static_cast<int>(r.integer(kk, k, vv, 0));
              if (k == "sample") sel.sample = static_cast<int>(r.integer(kk, k, vv, 0));
            });
  if (!sel.all && sel.top == 0 && sel.sample == 0) r.fail(key, "configurations", "selects no configuration");
  return sel;
}

bool hasGlob(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

// Expands one shape entry (built-in name, file or glob) into campaign shapes.
void addShapes(const Reader& r, const YAML::Node& at, const std::string& key, const std::string& spec,
               bool builtin_only, const std::string& base_dir, const CampaignShape& proto,
               std::vector<CampaignShape>* out) {
  auto add = [&](const std::string& name, const std::string& source) {
    CampaignShape s = proto;
    s.name = name;
    s.source = source;
    for (const auto& o : *out)
      if (o.name == name) r.fail(at, key, "shape '" + name + "' is listed twice");
    out->push_back(s);
  };
  if (builtin_only || io::isBuiltinShape(spec)) {
    if (spec == "all" && builtin_only) {
      for (const auto& n : io::builtinShapeNames()) add(n, n);
      return;
    }
    if (!io::isBuiltinShape(spec))
      r.fail(at, key, "'" + spec + "' is not a built-in shape (gripsim shapes lists them)");
    add(spec, spec);
    return;
  }
  if (hasGlob(spec)) {
    glob_t g{};
    const std::string pattern = joinPath(base_dir, spec);
    const int rc = ::glob(pattern.c_str(), GLOB_ERR, nullptr, &g);
    std::vector<std::string> matches;
    if (rc == 0)
      for (size_t i = 0; i < g.gl_pathc; ++i) matches.emplace_back(g.gl_pathv[i]);
    globfree(&g);
    std::sort(matches.begin(), matches.end());
    matches.erase(std::remove_if(matches.begin(), matches.end(), [](const std::string& m) { return !fileExists(m); }),
                  matches.end());
    if (matches.empty()) r.fail(at, key, "no file matches '" + spec + "'");
    const std::string prefix = (spec[0] == '/' || base_dir.empty() || base_dir == ".") ? "" : base_dir + "/";
    for (const auto& m : matches) add(m.substr(prefix.size()), m);
    return;
  }
  const std::string path = joinPath(base_dir, spec);
  if (!fileExists(path)) r.fail(at, key, "'" + spec + "' is neither a built-in shape nor a file (looked for " + path + ")");
  add(spec, path);
}

// The physics keys: every row of the settings table (physics_settings.hpp).
std::set<std::string> physicsKeys() {
  std::set<std::string> keys;
  for (const auto& f : physics::physicsFields()) keys.insert(f.name);
  return keys;
}

// An integer key refuses a value below its range where it is written; validate() the rest.
long lowestInteger(const physics::Field<physics::PhysicsSettings>& f) {
  if (!f.range || !std::isfinite(f.range->lo)) return std::numeric_limits<long>::min();
  return static_cast<long>(f.range->lo_open ? std::floor(f.range->lo) + 1 : std::ceil(f.range->lo));
}

// *engine_given: whether `engine:` is among the keys.
void readPhysics(const Reader& r, const YAML::Node& key, const YAML::Node& v, const std::string& base_dir,
                 Campaign* c, bool* engine_given) {
  physics::PhysicsSettings& p = c->physics;
  r.forEach(v, "physics", physicsKeys(), [&](const std::string& k, const YAML::Node& kk, const YAML::Node& vv) {
    const auto& f = *physics::findPhysicsField(k);
    if (k == "engine") {  // also the campaign's engines
      p.engine = r.engine(kk, k, vv);
      c->engines = {p.engine};
      *engine_given = true;
      return;
    }
    switch (f.type) {
      case physics::FieldType::Real: f.set(p, r.number(kk, k, vv)); break;
      case physics::FieldType::Integer: f.set(p, static_cast<long long>(r.integer(kk, k, vv, lowestInteger(f)))); break;
      case physics::FieldType::Boolean: f.set(p, r.boolean(kk, k, vv) ? 1LL : 0LL); break;
      case physics::FieldType::Unsigned:
      case physics::FieldType::Text: {
        GRIPSIM_DEMAND(f.path);  // the one text key, hand_urdf: resolved here, kept as written for the canonical text
        c->hand_urdf_as_written = r.text(kk, k, vv);
        const std::string resolved = joinPath(base_dir, c->hand_urdf_as_written);
        if (!fileExists(resolved)) r.fail(kk, k, "file not found: " + resolved);
        f.set(p, resolved);
        break;
      }
    }
  });
  const std::string problem = p.validate();
  if (!problem.empty()) r.fail(key, "physics", problem);
}

// A top-level section kept for later: shapes inherit the default configurations, whatever
// the order of the file.
struct Section {
  YAML::Node key, value;
  bool given = false;  // a default Node is a defined null
};

// `engines: [bullet, mujoco]`: every trial once per engine, in enum order whatever the list's.
// physics_engine: `physics: engine:` was given too (the two exclude each other).
void readEngines(const Reader& r, const Section& s, bool physics_engine, Campaign* c) {
  if (!s.given) return;
  if (physics_engine)
    r.fail(s.key, "engines", "give either 'engines' or 'physics: engine', not both");
  if (!s.value.IsSequence() || s.value.size() == 0)
    r.fail(s.key, "engines", "expected a non-empty list of engines (" + physics::engineChoices() + ")");
  std::set<physics::EngineKind> engines;
  for (const auto& e : s.value) {
    const physics::EngineKind kind = r.engine(e, "engines", e);
    if (!engines.insert(kind).second)
      r.fail(e, "engines", std::string(physics::engineName(kind)) + " is listed twice");
  }
  c->engines.assign(engines.begin(), engines.end());
  c->physics.engine = c->engines.front();
}

InputError yamlError(const YAML::Exception& e, const std::string& file) {
  return InputError(e.mark.is_null() ? file : file + ":" + std::to_string(e.mark.line + 1), e.msg);
}

// The campaign's default name: the file's stem.
std::string fileStem(const std::string& file) {
  const std::string base = file.substr(file.find_last_of('/') + 1);
  return base.substr(0, base.find_last_of('.'));
}

void readSelectionParams(const Reader& r, const YAML::Node& key, const YAML::Node& v, const std::string& base_dir,
                         Campaign* c) {
  SelectionParams* p = &c->selection;
  r.forEach(v, "selection", {"mu", "pos_error_mm", "weight", "eta_mm", "generation_mu", "min_region_mm", "weights"},
            [&](const std::string& k, const YAML::Node& kk, const YAML::Node& vv) {
              if (k == "weights") {
                // A bad weights file is named with its own key by its reader.
                c->weights_as_written = r.text(kk, k, vv);
                c->weights = io::readWeightsFile(joinPath(base_dir, c->weights_as_written));
                return;
              }
              const double x = r.number(kk, k, vv);
              if (k == "mu") p->criteria.mu = x;
              if (k == "pos_error_mm") p->criteria.pos_error_mm = x;
              if (k == "weight") p->criteria.weight = x;
              if (k == "eta_mm") p->criteria.eta_mm = x;
              if (k == "generation_mu") p->grasps.generation_mu = x;
              if (k == "min_region_mm") p->regions.min_region_mm = x;
            });
  // Out of range: the message points at the key's own line.
  if (const ParamProblem problem = p->validate(); !problem.empty()) {
    const YAML::Node at = v[problem.field];
    r.fail(at ? at : key, at ? problem.field : "selection", at ? problem.problem : problem.text());
  }
}

// A mapping entry of 'shapes': {builtin|file: ..., mm_per_px|size_mm: ..., mesh_unit: ..., up: ...,
// height_mm: ..., mass_kg: ... | density_kg_m3: ..., configurations: ...}.
void readShapeEntry(const Reader& r, const YAML::Node& e, const ConfigSelection& default_sel,
                    const std::string& base_dir, std::vector<CampaignShape>* out) {
  CampaignShape proto;
  proto.configs = default_sel;
  std::string spec, spec_key;
  YAML::Node spec_at;
  r.forEach(e, "shapes",
            {"builtin", "file", "mm_per_px", "size_mm", "mesh_unit", "up", "height_mm", "mass_kg", "density_kg_m3",
             "configurations"},
            [&](const std::string& k, const YAML::Node& key, const YAML::Node& v) {
              if (k == "builtin" || k == "file") {
                if (!spec_key.empty()) r.fail(key, k, "give either 'builtin' or 'file', not both");
                spec = r.text(key, k, v), spec_key = k, spec_at = key;
              }
              if (k == "mm_per_px" || k == "size_mm") {
                const double x = r.number(key, k, v);
                if (!(x > 0)) r.fail(key, k, "must be positive");
                (k == "mm_per_px" ? proto.scale.mm_per_px : proto.scale.size_mm) = x;
              }
              if (k == "mesh_unit") {
                proto.mesh.mm_per_unit = io::meshUnitMm(r.text(key, k, v));
                if (proto.mesh.mm_per_unit == 0) r.fail(key, k, "expected mm, cm, m or in");
              }
              if (k == "up") {
                const std::string axis = r.text(key, k, v);
                if (axis != "x" && axis != "y" && axis != "z") r.fail(key, k, "expected x, y or z");
                proto.mesh.up = axis[0];
              }
              if (k == "height_mm" || k == "mass_kg" || k == "density_kg_m3") {
                const double x = r.number(key, k, v);
                if (!(x > 0)) r.fail(key, k, "must be positive");
                (k == "height_mm" ? proto.object.height_mm : k == "mass_kg" ? proto.object.mass_kg
                                                                         : proto.object.density_kg_m3) = x;
                physics::ObjectSize alone;  // its own range; the pair's conflict below
                (k == "height_mm" ? alone.height_mm : k == "mass_kg" ? alone.mass_kg : alone.density_kg_m3) = x;
                if (const ParamProblem p = alone.validate(); !p.empty()) r.fail(key, k, p.problem);
              }
              if (k == "configurations") proto.configs = readSelection(r, key, v, default_sel);
            });
  if (proto.object.mass_kg > 0 && proto.object.density_kg_m3 > 0)
    r.fail(e, "density_kg_m3", "give either mass_kg or density_kg_m3, not both");
  if (spec_key.empty()) r.fail(e, "shapes", "an entry needs 'builtin' or 'file'");
  if (proto.scale.mm_per_px > 0 && proto.scale.size_mm > 0)
    r.fail(e, "size_mm", "give either mm_per_px or size_mm, not both");
  addShapes(r, spec_at, spec_key, spec, spec_key == "builtin", base_dir, proto, out);
}

void readShapes(const Reader& r, const Section& s, const ConfigSelection& default_sel, const std::string& base_dir,
                std::vector<CampaignShape>* out) {
  if (!s.value.IsSequence() || s.value.size() == 0)
    r.fail(s.key, "shapes", "expected a non-empty list of built-in names, files or globs");
  for (const auto& e : s.value) {
    if (e.IsScalar()) {
      CampaignShape proto;
      proto.configs = default_sel;
      addShapes(r, e, "shapes", e.Scalar(), false, base_dir, proto, out);
    } else {
      readShapeEntry(r, e, default_sel, base_dir, out);
    }
  }
}

// The condition axes, in grid order (the first outermost): the rows of the trial's condition
// table (physics::conditionFields: name, range, default).
const std::vector<physics::Field<ConditionSet>>& axisFields() { return physics::conditionFields(); }

// The conditions section as written.
struct ConditionSpec {
  std::vector<Axis> axes;
  long samples = 0;       // draws per grid point; 0: not given
  YAML::Node samples_key;
};

ConditionSpec readConditionSpec(const Reader& r, const Section& s, int* repeats) {
  ConditionSpec spec;
  const ConditionSet defaults;
  const auto& fields = axisFields();
  std::set<std::string> keys = {"samples", "repeats"};
  for (const auto& f : fields) {
    Axis a;
    a.values = {std::get<double>(f.get(defaults))};
    a.name = f.name;
    spec.axes.push_back(a);
    keys.insert(f.name);
  }
  if (!s.given) return spec;
  r.forEach(s.value, "conditions", keys,
            [&](const std::string& k, const YAML::Node& key, const YAML::Node& v) {
              if (k == "repeats") *repeats = static_cast<int>(r.integer(key, k, v, 1));
              else if (k == "samples") spec.samples = r.integer(key, k, v, 1), spec.samples_key = key;
              else {
                Axis& a = spec.axes[static_cast<std::size_t>(physics::findField(fields, k) - fields.data())];
                a = readAxis(r, k, key, v, a.values[0]);
              }
            });
  return spec;
}

std::size_t gridSize(const Axis& a) { return a.kind == Axis::List ? a.values.size() : std::size_t{1}; }

// Draws per grid point, checked against the distributions; refuses absurd sizes before
// expanding them (a million condition sets, ten million runs).
long checkedSamples(const Reader& r, const Section& s, const ConditionSpec& spec, int repeats) {
  const bool any_dist =
      std::any_of(spec.axes.begin(), spec.axes.end(), [](const Axis& a) { return a.kind != Axis::List; });
  if (any_dist && spec.samples == 0)
    r.fail(s.key, "samples", "required when a condition is a distribution (draws per grid point)");
  if (!any_dist && spec.samples > 0)
    r.fail(spec.samples_key, "samples", "only meaningful when a condition is a distribution");
  const long samples = spec.samples == 0 ? 1 : spec.samples;
  double sets = static_cast<double>(samples);
  for (const auto& a : spec.axes) sets *= static_cast<double>(gridSize(a));
  if (sets > 1e6) r.fail(s.key, "conditions", "more than a million condition sets");
  if (sets * repeats > 1e7) r.fail(s.key, "repeats", "more than ten million runs per configuration");
  return samples;
}

// Every combination of the list axes (the first axis outermost), `samples` draws of the
// distribution axes each; draw `index` counts the sets in that order.
std::vector<ConditionSet> expandConditions(const std::vector<Axis>& axes, long samples, std::uint64_t seed) {
  const auto& fields = axisFields();
  std::vector<ConditionSet> out;
  std::vector<std::size_t> at(axes.size(), 0);  // the grid point, an odometer with its last digit fastest
  std::uint64_t index = 0;
  for (bool more = true; more;) {
    for (long s = 0; s < samples; ++s, ++index) {
      ConditionSet cs;
      for (std::size_t a = 0; a < axes.size(); ++a)
        fields[a].set(cs, axes[a].kind == Axis::List ? axes[a].values[at[a]]
                                                     : axes[a].draw(seed, index, static_cast<int>(a)));
      out.push_back(cs);
    }
    more = false;
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++at[a] < gridSize(axes[a])) {
        more = true;
        break;
      }
      at[a] = 0;
    }
  }
  return out;
}

// The trial's ranges (physics::conditionFields), checked on the values the trials will get (drawn
// ones included), so that a campaign is refused when it is read, not trial by trial.
void checkConditionValues(const Reader& r, const std::vector<Axis>& axes, const std::vector<ConditionSet>& sets) {
  const auto& fields = axisFields();
  for (const auto& cs : sets)
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const auto& f = fields[a];
      const double v = std::get<double>(f.get(cs));
      if (f.range->contains(v)) continue;
      std::ostringstream m;
      m << (axes[a].kind == Axis::List ? "value " : "drew ") << v << ", which is not in " << f.range->text()
        << (f.unit.empty() ? "" : " ") << f.unit;
      if (axes[a].kind == Axis::Normal) m << (v < f.range->lo ? " (clamp with 'min')" : " (clamp with 'max')");
      r.fail(axes[a].key, f.name, m.str());
    }
}

// Conditions: the grid of the list axes, times `samples` draws of the distribution axes.
void readConditions(const Reader& r, const Section& s, Campaign* c) {
  const ConditionSpec spec = readConditionSpec(r, s, &c->repeats);
  const long samples = checkedSamples(r, s, spec, c->repeats);
  c->conditions = expandConditions(spec.axes, samples, c->seed);
  checkConditionValues(r, spec.axes, c->conditions);
}

}  // namespace

double ConditionDistribution::draw(std::uint64_t seed, std::uint64_t condition, int axis_index) const {
  const ConditionDistribution& ax = *this;
  std::uint64_t s = splitmix64(seed ^ splitmix64(condition * 16 + static_cast<std::uint64_t>(axis_index) + 0x5eed));
  auto u = [&s] { return (static_cast<double>(splitmix64(s++) >> 11) + 0.5) * 0x1.0p-53; };  // (0, 1)
  switch (ax.kind) {
    case ConditionDistribution::Uniform: return ax.a + (ax.b - ax.a) * u();
    case ConditionDistribution::Choice: return ax.values[splitmix64(s) % ax.values.size()];
    case ConditionDistribution::Normal: {
      const double u1 = u(), u2 = u();
      const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);  // Box-Muller
      return std::clamp(ax.a + ax.b * z, ax.lo, ax.hi);
    }
    case ConditionDistribution::List: break;
  }
  return ax.values.front();
}


std::string ConditionDistribution::text() const {
  auto n = [](double x) { return formatShortest(x); };
  switch (kind) {
    case Uniform: return "uniform " + n(a) + ".." + n(b);
    case Normal: {
      std::string t = "normal mean " + n(a) + " sd " + n(b);
      if (std::isfinite(lo) || std::isfinite(hi)) t += " in [" + n(lo) + ", " + n(hi) + "]";
      return t;
    }
    case Choice: {
      std::string t = "choice of";
      for (double v : values) t += " " + n(v);
      return t;
    }
    case List: break;
  }
  return n(values.empty() ? 0.0 : values.front());
}

ConditionDistribution parseConditionDistribution(const std::string& text, const std::string& what) {
  auto number = [&](const std::string& t) {
    char* end = nullptr;
    const double x = std::strtod(t.c_str(), &end);
    if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(x))
      throw InputError(what, "expected VALUE, LO:HI, normal:MEAN,SD[,MIN,MAX] or choice:V1,V2,..., got '" + text + "'");
    return x;
  };
  auto list = [&](const std::string& t) {
    std::vector<double> out;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = t.find(',', start);
      out.push_back(number(t.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) return out;
      start = comma + 1;
    }
  };
  ConditionDistribution d;
  if (text.rfind("normal:", 0) == 0) {
    const std::vector<double> p = list(text.substr(7));
    if (p.size() != 2 && p.size() != 4) throw InputError(what, "normal:MEAN,SD or normal:MEAN,SD,MIN,MAX, got '" + text + "'");
    if (!(p[1] >= 0)) throw InputError(what, "the sd must not be negative");
    d.kind = ConditionDistribution::Normal;
    d.a = p[0], d.b = p[1];
    if (p.size() == 4) d.lo = p[2], d.hi = p[3];
    if (!(d.lo <= d.hi)) throw InputError(what, "MIN must not exceed MAX");
  } else if (text.rfind("choice:", 0) == 0) {
    d.kind = ConditionDistribution::Choice;
    d.values = list(text.substr(7));
  } else if (const std::size_t colon = text.find(':'); colon != std::string::npos) {
    d.kind = ConditionDistribution::Uniform;
    d.a = number(text.substr(0, colon));
    d.b = number(text.substr(colon + 1));
    if (!(d.a <= d.b)) throw InputError(what, "LO must not exceed HI, got '" + text + "'");
  } else {
    d.values = {number(text)};
  }
  return d;
}

Campaign parseCampaign(const std::string& yaml_text, const std::string& file, const std::string& base_dir) {
  Reader r(file);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw yamlError(e, file);
  }
  if (!root.IsMap()) throw InputError(file, "a campaign file is a YAML mapping (name, seed, shapes, ...)");

  Campaign c;
  c.file = file;
  c.name = fileStem(file);
  try {
    ConfigSelection default_sel;
    Section shapes, conditions, engines;
    bool physics_engine = false;
    r.forEach(root, "", {"name", "seed", "shapes", "configurations", "selection", "conditions", "physics", "engines"},
              [&](const std::string& k, const YAML::Node& key, const YAML::Node& v) {
                if (k == "name") c.name = r.text(key, k, v);
                if (k == "seed") c.seed = r.seed(key, k, v);
                if (k == "shapes") shapes = {key, v, true};
                if (k == "conditions") conditions = {key, v, true};
                if (k == "engines") engines = {key, v, true};
                if (k == "configurations") default_sel = readSelection(r, key, v, default_sel);
                if (k == "selection") readSelectionParams(r, key, v, base_dir, &c);
                if (k == "physics") readPhysics(r, key, v, base_dir, &c, &physics_engine);
              });
    readEngines(r, engines, physics_engine, &c);
    if (!shapes.given) throw InputError(file, "key 'shapes': missing (a list of built-in names, files or globs)");
    readShapes(r, shapes, default_sel, base_dir, &c.shapes);
    readConditions(r, conditions, &c);
  } catch (const YAML::Exception& e) {
    throw yamlError(e, file);
  }
  return c;
}

Campaign loadCampaignFile(const std::string& path) {
  // Only regular files of a sane size: a device such as /dev/zero would be read for ever.
  constexpr std::uintmax_t kMaxBytes = 16u << 20;
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(path, "no such campaign file");
  if (std::filesystem::is_directory(status)) throw InputError(path, "is a directory, not a campaign file");
  if (!std::filesystem::is_regular_file(status)) throw InputError(path, "not a regular file");
  if (std::filesystem::file_size(path, ec) > kMaxBytes || ec)
    throw InputError(path, "campaign file larger than 16 MB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the campaign file");
  std::ostringstream ss;
  ss << in.rdbuf();
  const auto slash = path.find_last_of('/');
  return parseCampaign(ss.str(), path, slash == std::string::npos ? "." : path.substr(0, slash));
}

std::string Campaign::ranking() const {
  if (!weights) return "quality";
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a64(io::weightsJson(*weights))));
  return "learned_score weights=" + weights_as_written + " campaign=" + weights->campaign + " fnv1a64=" + hash;
}

std::string Campaign::canonical() const {
  std::ostringstream o;
  auto n = [](double x) { return formatShortest(x); };
  o << "gripsim-campaign 1\n";
  o << "name " << name << "\n";
  o << "seed " << seed << "\n";
  for (const auto& s : shapes) {
    o << "shape " << s.name << " mm_per_px=" << n(s.scale.mm_per_px) << " size_mm=" << n(s.scale.size_mm);
    // Only when given, so that campaigns written before these keys keep their identity.
    if (s.mesh.mm_per_unit > 0) o << " mm_per_mesh_unit=" << n(s.mesh.mm_per_unit);
    if (s.mesh.up != 'z') o << " up=" << s.mesh.up;
    if (s.object.height_mm > 0) o << " height_mm=" << n(s.object.height_mm);
    if (s.object.mass_kg > 0) o << " mass_kg=" << n(s.object.mass_kg);
    if (s.object.density_kg_m3 > 0) o << " density_kg_m3=" << n(s.object.density_kg_m3);
    o << " configurations=";
    if (s.configs.all) o << "all";
    else o << "top:" << s.configs.top << ",sample:" << s.configs.sample;
    o << "\n";
  }
  const auto& p = selection;
  o << "selection mu=" << n(p.criteria.mu) << " pos_error_mm=" << n(p.criteria.pos_error_mm)
    << " weight=" << n(p.criteria.weight) << " eta_mm=" << n(p.criteria.eta_mm)
    << " generation_mu=" << n(p.grasps.generation_mu) << " min_region_mm=" << n(p.regions.min_region_mm) << "\n";
  // Only when given, so that campaigns ranked by the sum keep their identity.
  if (weights) o << "ranking " << ranking() << "\n";
  o << "physics";
  for (const auto& f : physics::physicsFields()) {
    if (f.name == "engine") continue;  // the engines line's
    o << " " << f.name << "=";
    const CellValue v = f.get(physics);
    switch (f.type) {
      case physics::FieldType::Real: o << n(std::get<double>(v)); break;
      case physics::FieldType::Integer: o << std::get<long long>(v); break;
      case physics::FieldType::Boolean: o << (std::get<long long>(v) ? "true" : "false"); break;
      case physics::FieldType::Unsigned:
      case physics::FieldType::Text:
        GRIPSIM_DEMAND(f.path);  // the one text key, hand_urdf
        o << hand_urdf_as_written;  // as written: the resolved path depends on where it was loaded from
        break;
    }
  }
  o << "\n";
  // Only when not Bullet alone, so that campaigns written before engines keep their identity.
  if (engines != std::vector<physics::EngineKind>{physics::EngineKind::Bullet}) {
    o << "engines";
    for (const auto e : engines) o << " " << physics::engineName(e);
    o << "\n";
  }
  o << "repeats " << repeats << "\n";
  for (std::size_t i = 0; i < conditions.size(); ++i) {
    o << "condition " << i;
    for (const auto& f : physics::conditionFields()) o << " " << f.name << "=" << n(std::get<double>(f.get(conditions[i])));
    o << "\n";
  }
  return o.str();
}

}  // namespace gripsim::campaign
