// `import gripsim` (README "Python"): the selection, the trials and the campaign data from
// Python, thin over the C++ API. Tables come from the same column descriptions as the command
// line's files (ranking_tables.hpp, trial_fields.hpp, campaign_store.hpp); errors are Python
// exceptions. Here the arguments' conversions and the calls; the bindings, with their
// docstrings, in gripsim_bindings.cpp (gripsim_module.hpp between them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <climits>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gripsim/campaign/campaign_store.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/learned_weights.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/campaign/select.hpp"
#include "gripsim/campaign/campaign.hpp"
#include "gripsim/format.hpp"
#include "gripsim/physics/trial_frontend.hpp"
#include "gripsim/physics/trial_samples.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/ranking_tables.hpp"
#include "gripsim/render/snapshot.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

#include "gripsim_module.hpp"

namespace gripsim::python {

bool exists(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

std::string pythonTerms(std::string message);

// FileNotFoundError(ENOENT, "<path>: <problem>", path): the command line's message.
[[noreturn]] void fileNotFound(const InputError& e, const std::string& path) {
  PyErr_SetObject(PyExc_FileNotFoundError, py::make_tuple(ENOENT, pythonTerms(e.what()), path).ptr());
  throw py::error_already_set();
}

// The source as a string when it is a str or os.PathLike, else nullopt.
std::optional<std::string> pathText(const py::handle& source) {
  if (py::isinstance<py::str>(source)) return source.cast<std::string>();
  if (py::hasattr(source, "__fspath__")) return py::str(source.attr("__fspath__")()).cast<std::string>();
  return std::nullopt;
}

// The Python type's name of an argument, for TypeError messages.
std::string typeName(const py::handle& v) { return py::str(py::type::of(v).attr("__name__")); }

[[noreturn]] void wrongType(const std::string& name, const std::string& expected, const py::handle& v) {
  throw py::type_error(name + ": expected " + expected + ", got " + typeName(v));
}

bool isBool(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return true;
  const std::string t = typeName(v);
  return t == "bool_" || t == "bool";  // NumPy's numpy.bool_ (numpy.bool in NumPy 2)
}

// A real number from any Python real: int, float, a NumPy scalar, a 0-d array. Strings, bools,
// None and complex numbers are a TypeError naming the keyword.
double number(const py::handle& v, const std::string& name) {
  if (v.is_none() || isBool(v) || py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) ||
      PyComplex_Check(v.ptr()) || typeName(v).rfind("complex", 0) == 0)
    wrongType(name, "a number", v);
  PyObject* f = PyNumber_Float(v.ptr());
  if (!f) {
    PyErr_Clear();
    wrongType(name, "a number", v);
  }
  const double x = PyFloat_AsDouble(f);
  Py_DECREF(f);
  return x;
}

std::optional<double> optionalNumber(const py::handle& v, const std::string& name) {
  if (v.is_none()) return std::nullopt;
  return number(v, name);
}

// An integer from int or a NumPy integer (anything with __index__); floats and bools are a TypeError.
long long integer(const py::handle& v, const std::string& name) {
  if (v.is_none() || isBool(v)) wrongType(name, "an integer", v);
  PyObject* i = PyNumber_Index(v.ptr());
  if (!i) {
    PyErr_Clear();
    wrongType(name, "an integer", v);
  }
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(i, &overflow);
  Py_DECREF(i);
  if (overflow) throw InputError(name, "out of range");
  return x;
}

bool flag(const py::handle& v, const std::string& name) {
  if (!isBool(v)) wrongType(name, "True or False", v);
  return PyObject_IsTrue(v.ptr()) == 1;
}

std::string text(const py::handle& v, const std::string& name) {
  if (!py::isinstance<py::str>(v)) wrongType(name, "a string", v);
  return v.cast<std::string>();
}

std::optional<std::string> optionalText(const py::handle& v, const std::string& name) {
  if (v.is_none()) return std::nullopt;
  return text(v, name);
}

// A file path: a str or an os.PathLike.
std::string pathArg(const py::handle& v, const std::string& name) {
  if (const auto t = pathText(v)) return *t;
  wrongType(name, "a file path (str or os.PathLike)", v);
}

// The command line's flags in a message, in Python's terms: `--mesh-unit m` is mesh_unit="m".
std::string pythonTerms(std::string m) {
  static const std::vector<std::pair<std::string, std::string>> terms = {
      {"pass --mesh-unit m", "pass mesh_unit=\"m\""},
      {"--mesh-unit and --up", "mesh_unit and up"},
      {"--mm-per-px and --size-mm", "mm_per_px and size_mm"},
      {"--mm-per-px or --size-mm", "mm_per_px= or size_mm="},
      {"--mm-per-px", "mm_per_px"},
      {"--size-mm", "size_mm"},
      {"--mesh-unit", "mesh_unit"},
      {"--up", "up"}};
  for (const auto& [cli, py] : terms)
    for (std::size_t at = m.find(cli); at != std::string::npos; at = m.find(cli, at + py.size()))
      m.replace(at, cli.size(), py);
  return m;
}

double optionalPositive(const std::optional<double>& v) { return v ? *v : 0.0; }

// A mesh file's unit and up axis, as --mesh-unit and --up take them (mm and z when not given).
io::MeshUnits meshUnits(const std::optional<std::string>& unit, const std::optional<std::string>& up) {
  io::MeshUnits m;
  if (unit) {
    m.mm_per_unit = io::meshUnitMm(*unit);
    if (m.mm_per_unit <= 0) throw InputError("mesh_unit", "unknown unit '" + *unit + "' (mm, cm, m, in)");
  }
  if (up) {
    if (*up != "x" && *up != "y" && *up != "z") throw InputError("up", "unknown axis '" + *up + "' (x, y, z)");
    m.up = (*up)[0];
  }
  return m;
}

Shape load(const py::handle& source, std::optional<double> mm_per_px, std::optional<double> size_mm,
           std::optional<std::string> mesh_unit, std::optional<std::string> up,
           const std::string& source_name) {
  if (const auto text = pathText(source)) {
    Shape s;
    io::LoadNotes notes;
    try {
      s.contour = io::loadShape(*text, {optionalPositive(mm_per_px), optionalPositive(size_mm)},
                                meshUnits(mesh_unit, up), &notes);
    } catch (const InputError& e) {
      if (!io::isBuiltinShape(*text) && !exists(*text)) fileNotFound(e, *text);
      throw;
    }
    for (const auto& line : notes.lines) s.notes.push_back(pythonTerms(line));
    return s;
  }
  if (source.is_none() || isBool(source) || py::isinstance<py::int_>(source) || py::isinstance<py::float_>(source) ||
      py::isinstance<py::dict>(source) || py::isinstance<py::bytes>(source) ||
      (!py::isinstance<py::sequence>(source) && !py::hasattr(source, "__array__") &&
       !py::hasattr(source, "__array_interface__")))
    wrongType(source_name, "a Shape, a shape name, a file path or an (N, 2) array of vertices in mm", source);
  if (mm_per_px || size_mm || mesh_unit || up)
    throw InputError("array", "mm_per_px, size_mm, mesh_unit and up describe files; the vertices are in mm");
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(source);
  if (!array) {
    PyErr_Clear();
    wrongType(source_name, "a Shape, a shape name, a file path or an (N, 2) array of vertices in mm", source);
  }
  if (array.ndim() != 2 || array.shape(1) != 2)
    throw InputError("array", "expected an (N, 2) array of vertices in mm, got shape " +
                                  std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(
                                      array.shape(), array.shape() + array.ndim()))))));
  std::vector<Vec2> v;
  v.reserve(static_cast<std::size_t>(array.shape(0)));
  const auto a = array.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v.emplace_back(a(i, 0), a(i, 1));
  Shape s;
  s.contour = makeContour(std::move(v), "array");
  s.contour.name = "array";
  return s;
}


// A structured array: one field per column, one row per id, written straight into its
// buffer (texts are ASCII lists of ids: fixed-width little-endian UCS4, "<U").
py::array table(const Ranking& r, const std::vector<RankingColumn>& columns, const std::vector<int>& ids) {
  const std::size_t n = ids.size();
  std::vector<std::vector<std::string>> texts(columns.size());
  std::vector<std::size_t> sizes(columns.size(), 8), offsets(columns.size(), 0);  // packed fields
  std::vector<std::pair<std::string, std::string>> fields;
  std::string key;
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const RankingColumn& c = columns[k];
    if (k) offsets[k] = offsets[k - 1] + sizes[k - 1];
    if (c.type != ColumnType::Text) {
      fields.emplace_back(c.name, c.type == ColumnType::Integer ? "<i8" : "<f8");
    } else {
      std::size_t width = 1;
      for (int id : ids) {
        texts[k].push_back(std::get<std::string>(c.get(r, id)));
        width = std::max(width, texts[k].back().size());
      }
      sizes[k] = 4 * width;
      fields.emplace_back(c.name, "<U" + std::to_string(width));
    }
    key += fields.back().first + ":" + fields.back().second + ",";
  }
  // Building a 50-field dtype costs more than filling the array: each layout is built once
  // (never freed: NumPy may be gone when static destructors run).
  static std::map<std::string, py::dtype*> layouts;
  py::dtype*& cached = layouts[key];
  if (!cached) cached = new py::dtype(py::dtype::from_args(py::cast(fields)));
  const py::dtype& dtype = *cached;
  const std::size_t stride = offsets.back() + sizes.back();
  GRIPSIM_DEMAND(static_cast<std::size_t>(dtype.itemsize()) == stride);
  py::array out(dtype, std::vector<py::ssize_t>{static_cast<py::ssize_t>(n)});
  char* base = static_cast<char*>(out.mutable_data());
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const RankingColumn& c = columns[k];
    const std::size_t size = sizes[k];
    for (std::size_t row = 0; row < n; ++row) {
      char* cell = base + row * stride + offsets[k];
      if (c.type == ColumnType::Text) {
        std::fill(cell, cell + size, 0);
        for (std::size_t i = 0; i < texts[k][row].size(); ++i) {
          const auto code = static_cast<std::uint32_t>(static_cast<unsigned char>(texts[k][row][i]));
          std::memcpy(cell + 4 * i, &code, 4);
        }
      } else if (c.type == ColumnType::Integer) {
        const long long v = std::get<long long>(c.get(r, ids[row]));
        std::memcpy(cell, &v, sizeof v);
      } else {
        const double v = std::get<double>(c.get(r, ids[row]));
        std::memcpy(cell, &v, sizeof v);
      }
    }
  }
  return out;
}

py::object toPandas(const py::array& records) {
  py::module_ pd;
  try {
    pd = py::module_::import("pandas");
  } catch (py::error_already_set&) {
    throw py::import_error("to_pandas() needs pandas (Debian: apt-get install python3-pandas); the structured "
                           "arrays need nothing more than NumPy");
  }
  return pd.attr("DataFrame").attr("from_records")(records);
}

SelectionParams selectionParams(double mu, double pos_error_mm, double weight, double eta_mm, double generation_mu,
                                double min_region_mm) {
  SelectionParams p;
  p.criteria.mu = mu;
  p.criteria.pos_error_mm = pos_error_mm;
  p.criteria.weight = weight;
  p.criteria.eta_mm = eta_mm;
  p.grasps.generation_mu = generation_mu;
  p.regions.min_region_mm = min_region_mm;
  // A value out of range is named by the keyword it came from.
  if (const ParamProblem problem = p.validate(); !problem.empty()) throw InputError(problem.field, problem.problem);
  return p;
}

Result rankShape(const Shape& shape, const SelectionParams& params) {
  Result res;
  res.notes = shape.notes;
  {
    py::gil_scoped_release unlocked;
    res.ranking = std::make_shared<const Ranking>(rankContour(shape.contour, params));
  }
  return res;
}

// A Shape (not copied), or anything load() takes (loaded with the default scale), ranked.
Result rankAny(const py::handle& shape, const SelectionParams& params) {
  if (py::isinstance<Shape>(shape)) return rankShape(shape.cast<const Shape&>(), params);
  return rankShape(load(shape, std::nullopt, std::nullopt, std::nullopt, std::nullopt, "shape"), params);
}

// A ranking result, or a shape ranked with the thesis's selection parameters (as the command
// line's simulate does without --select-*), so that configuration ids match rank().
Result asResult(const py::handle& shape) {
  if (py::isinstance<Result>(shape)) return shape.cast<Result>();
  return rankAny(shape, SelectionParams{});
}

int configId(const Ranking& ranking, const py::handle& config) {
  if (ranking.config_order.empty()) throw InputError(ranking.contour.name, "no feasible configuration to simulate");
  if (py::isinstance<py::str>(config)) {
    const std::string name = config.cast<std::string>();
    if (name == "best") return ranking.config_order.front();
    throw InputError("config", "expected \"best\" or a configuration id, got '" + name + "'");
  }
  if (isBool(config) || !py::hasattr(config, "__index__"))
    wrongType("config", "\"best\" or a configuration id (int)", config);
  const long long id = integer(config, "config");
  if (id < 0 || id >= static_cast<long long>(ranking.configs.size()))
    throw InputError("config", "no configuration '" + std::to_string(id) + "' (ids 0.." +
                                   std::to_string(ranking.configs.size() - 1) + " or best)");
  return static_cast<int>(id);
}

physics::EngineKind engineArg(const std::string& source, const std::string& name) {
  const auto e = physics::parseEngine(name);
  if (!e) throw InputError(source, "unknown engine '" + name + "' (expected " + physics::engineChoices() + ")");
  return *e;
}

namespace {

// The condition of each keyword, a TypeError for a keyword that is none (as Python's own).
template <class Each>
void forEachCondition(const char* function, const py::kwargs& given, Each each) {
  const auto& fields = physics::conditionFields();
  for (const auto& [key, value] : given) {
    const std::string name = py::str(key);
    const auto* field = physics::findField(fields, name);
    if (!field) throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name + "'");
    each(static_cast<std::size_t>(field - fields.data()), name, value);
  }
}

}  // namespace

physics::TrialConditions conditions(const char* function, const py::kwargs& given, std::uint64_t seed) {
  physics::TrialConditions c;
  c.seed = seed;
  forEachCondition(function, given, [&](std::size_t i, const std::string& name, const py::handle& value) {
    physics::conditionFields()[i].set(c, number(value, name));
  });
  if (const ParamProblem p = physics::conditionsProblem(c); !p.empty()) throw InputError(p.field, p.problem);
  return c;
}

campaign::VariationModel variationModel(const char* function, const py::kwargs& given) {
  campaign::VariationModel model;
  forEachCondition(function, given, [&](std::size_t i, const std::string& name, const py::handle& value) {
    model.conditions[i] = distributionArg(value, name);
  });
  return model;
}

std::string conditionsDoc(const char* indent) {
  std::string doc;
  const physics::TrialConditions defaults;
  for (const auto& f : physics::conditionFields()) {
    std::string line = f.name;
    line.resize(std::max<std::size_t>(line.size() + 1, 15), ' ');
    doc += indent + line + f.help + ", " + f.range->text() + ", default " +
           formatShortest(std::get<double>(f.get(defaults))) + "\n";
  }
  return doc;
}

// Physics settings from a dict keyed like the campaign file's `physics:` (physicsFields), the
// engine by its name; `engine` (the engine= keyword) when given, which must agree with the dict's.
physics::PhysicsSettings physicsSettings(const py::handle& physics_arg, const std::optional<std::string>& engine) {
  std::optional<py::dict> overrides;
  if (!physics_arg.is_none()) {
    if (!py::isinstance<py::dict>(physics_arg)) wrongType("physics", "a dict {setting: value}", physics_arg);
    overrides = py::reinterpret_borrow<py::dict>(physics_arg);
  }
  physics::PhysicsSettings p;
  bool engine_in_dict = false;
  if (overrides) {
    for (const auto& [key, value] : *overrides) {
      if (!py::isinstance<py::str>(key)) wrongType("physics", "setting names (str) as keys", key);
      const std::string name = py::str(key);
      const std::string where = "physics['" + name + "']";
      const auto* f = physics::findPhysicsField(name);
      if (!f) throw InputError("physics", "unknown setting '" + name + "'");
      if (name == "engine") {
        p.engine = engineArg("physics", text(value, where));
        engine_in_dict = true;
        continue;
      }
      switch (f->type) {
        case physics::FieldType::Real: f->set(p, number(value, where)); break;
        case physics::FieldType::Boolean: f->set(p, flag(value, where) ? 1LL : 0LL); break;
        case physics::FieldType::Integer: {
          const long long v = integer(value, where);
          if (v < INT_MIN || v > INT_MAX) throw InputError(where, "out of range");
          f->set(p, v);
          break;
        }
        case physics::FieldType::Unsigned:
        case physics::FieldType::Text:
          GRIPSIM_DEMAND(f->path);  // the one text setting, hand_urdf
          f->set(p, pathArg(value, where));
          break;
      }
    }
  }
  if (engine) {
    const physics::EngineKind e = engineArg("engine", *engine);
    if (engine_in_dict && e != p.engine)
      throw InputError("engine", "'" + *engine + "' disagrees with physics' engine '" + physics::engineName(p.engine) +
                                     "': give it once");
    p.engine = e;
  }
  if (const std::string problem = p.validate(); !problem.empty()) throw InputError("physics", problem);
  return p;
}

// nlohmann::json to Python objects: null None, integers int, numbers float (the same double).
py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(toPython(e));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = toPython(v);
      return std::move(d);
    }
    default: return py::none();
  }
}

std::uint64_t seedArg(const py::handle& v) {
  const long long n = integer(v, "seed");
  if (n < 0) throw InputError("seed", "must be >= 0, got " + std::to_string(n));
  return static_cast<std::uint64_t>(n);
}

// The object size keywords (object_height_mm=, mass_kg=, density_kg_m3=; None: not given).
physics::ObjectSize objectSize(const py::handle& height_mm, const py::handle& mass_kg, const py::handle& density_kg_m3) {
  physics::ObjectSize o;
  o.height_mm = optionalNumber(height_mm, "object_height_mm").value_or(0);
  o.mass_kg = optionalNumber(mass_kg, "mass_kg").value_or(0);
  o.density_kg_m3 = optionalNumber(density_kg_m3, "density_kg_m3").value_or(0);
  // 0 would read as "not given": refused as any other value out of range.
  if (!height_mm.is_none() && !(o.height_mm > 0)) throw InputError("object_height_mm", "must be positive");
  if (!mass_kg.is_none() && !(o.mass_kg > 0)) throw InputError("mass_kg", "must be positive");
  if (!density_kg_m3.is_none() && !(o.density_kg_m3 > 0)) throw InputError("density_kg_m3", "must be positive");
  return o;
}

// The shape's own prism into the settings, errors named by the keywords.
void applyObject(const Contour& contour, const physics::ObjectSize& size, physics::PhysicsSettings& p) {
  try {
    physics::applyObjectSize(contour, size, p);
  } catch (const InputError& e) {
    throw InputError(e.source() == "height_mm" ? "object_height_mm" : e.source(), e.problem());
  }
  if (const std::string problem = p.validate(); !problem.empty()) throw InputError("physics", problem);
}

py::dict simulate(const py::handle& shape, const py::handle& config, const physics::TrialConditions& c,
                  const std::optional<std::string>& engine, const py::handle& physics_overrides,
                  const physics::ObjectSize& object, std::optional<long long> samples) {
  if (samples && (*samples < 1 || *samples > 100000))
    throw InputError("samples", "must be 1..100000, got " + std::to_string(*samples));
  physics::PhysicsSettings p = physicsSettings(physics_overrides, engine);
  const Result res = asResult(shape);
  const Ranking& r = *res.ranking;
  const RankedConfiguration& rc = r.configs[configId(r, config)];
  applyObject(r.contour, object, p);
  nlohmann::json j;
  {
    py::gil_scoped_release unlocked;
    if (samples) {  // the verdict as a probability (simulate --samples)
      const physics::SamplePerturbation pert;
      const physics::SampledVerdict v = physics::runSampled(r.contour, rc.config, c, p, static_cast<int>(*samples), pert);
      j = physics::sampledJson(r.contour.name, rc, c, p, pert, v);
    } else {
      j = physics::trialJson(r.contour.name, rc, c, p, physics::runTrial(r.contour, rc.config, c, p));
    }
  }
  return toPython(j);
}

// A condition of the variation model as select's command line writes it: a number, a (lo, hi)
// pair (uniform), or the text of a distribution ("normal:0.8,0.1", "choice:0.3,0.8").
campaign::ConditionDistribution distributionArg(const py::handle& v, const std::string& name) {
  std::string text;
  if (py::isinstance<py::str>(v)) {
    text = v.cast<std::string>();
  } else if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
    const py::sequence seq = v.cast<py::sequence>();
    if (seq.size() != 2) throw InputError(name, "expected (lo, hi), got " + std::to_string(seq.size()) + " values");
    text = formatShortest(number(seq[0], name)) + ":" + formatShortest(number(seq[1], name));
  } else {
    text = formatShortest(number(v, name));
  }
  return campaign::parseConditionDistribution(text, name);
}

py::dict select(const py::handle& shape, const campaign::VariationModel& model, const py::handle& candidates,
                const py::handle& budget, const py::handle& seed, const py::handle& jobs,
                const std::optional<std::string>& engine, const py::handle& physics_overrides,
                const physics::ObjectSize& size) {
  campaign::SelectOptions options;
  options.candidates = static_cast<int>(integer(candidates, "candidates"));
  options.budget = static_cast<int>(integer(budget, "budget"));
  options.seed = seedArg(seed);
  options.jobs = jobs.is_none() ? 0 : static_cast<int>(integer(jobs, "jobs"));
  if (options.jobs < 0) throw InputError("jobs", "must be >= 1, got " + std::to_string(options.jobs));
  if (const std::string p = campaign::variationProblem(model, options.seed, options.budget); !p.empty())
    throw InputError(p.substr(0, p.find(':')), p.substr(p.find(':') + 2));
  physics::PhysicsSettings p = physicsSettings(physics_overrides, engine);
  p.disturbance = false;  // it never changes the outcome
  const Result res = asResult(shape);
  const Ranking& r = *res.ranking;
  if (r.config_order.empty()) throw InputError(r.contour.name, "no feasible configuration to select from");
  applyObject(r.contour, size, p);
  nlohmann::json j;
  {
    py::gil_scoped_release unlocked;
    const campaign::SelectResult sr = campaign::selectGrip(r, model, p, options);
    const auto& chosen = sr.candidates[static_cast<std::size_t>(sr.chosen)];
    const physics::GraspPose pose =
        physics::graspPose(r.contour, r.configs[static_cast<std::size_t>(chosen.config_id)].config, p);
    j = campaign::selectJson(r.contour.name, r, sr, model, options, p, pose);
  }
  return toPython(j);
}

py::dict snapshot(const py::handle& shape, const py::handle& config, const std::optional<std::vector<std::string>>& moments,
                  const std::string& camera, int width, int height, int samples, bool overlay_contacts,
                  bool overlay_planned, const physics::TrialConditions& c, const std::optional<std::string>& engine,
                  const py::handle& physics_overrides, const physics::ObjectSize& object) {
  render::SnapshotOptions snap;
  if (width < 16 || width > 8192) throw InputError("width", "must be 16..8192 pixels, got " + std::to_string(width));
  if (height < 16 || height > 8192) throw InputError("height", "must be 16..8192 pixels, got " + std::to_string(height));
  snap.width = width;
  snap.height = height;
  if (samples < 1 || samples > 16) throw InputError("samples", "must be 1..16, got " + std::to_string(samples));
  snap.samples = samples;
  if (!render::parseCameraPreset(camera, &snap.preset))
    throw InputError("camera", "unknown camera '" + camera + "' (top, oblique, side)");
  snap.overlay_contacts = overlay_contacts;
  snap.overlay_planned = overlay_planned;
  const auto& names = render::trialMomentNames();
  for (const auto& m : moments.value_or(std::vector<std::string>{})) {
    if (std::find(names.begin(), names.end(), m) == names.end())
      throw InputError("moments", "unknown moment '" + m + "' (before_closing, closed, lifted, end)");
    snap.moments.push_back(m);
  }
  physics::PhysicsSettings p = physicsSettings(physics_overrides, engine);
  const Result res = asResult(shape);
  const Ranking& r = *res.ranking;
  const RankedConfiguration& rc = r.configs[configId(r, config)];
  applyObject(r.contour, object, p);
  std::vector<render::Snapshot> shots;
  {
    py::gil_scoped_release unlocked;
    const physics::HandModel hand =
        physics::loadHandModel(p.hand_urdf.empty() ? physics::defaultHandUrdf() : p.hand_urdf);
    const render::SnapshotModels models = render::makeSnapshotModels(hand, r.contour, p.object_height_mm);
    render::TrialSnapshotter snapshotter(models, snap, rc.config);
    physics::runTrial(r.contour, rc.config, c, p, snapshotter.observer());
    shots = snapshotter.render();
  }
  py::dict out;
  for (auto& s : shots) {
    if (!s.ok) throw std::runtime_error("snapshot " + s.moment + " not rendered: " + s.failure);
    py::array_t<std::uint8_t> image({s.image.height, s.image.width, 3});
    std::copy(s.image.rgb.begin(), s.image.rgb.end(), image.mutable_data());
    out[py::str(s.moment)] = image;
  }
  return out;
}

py::array readCampaign(const std::string& db) {
  campaign::StoredTrials stored;
  try {
    py::gil_scoped_release unlocked;
    stored = campaign::readTrials(db);
  } catch (const InputError& e) {
    if (!exists(db)) fileNotFound(e, db);
    throw;
  }
  py::module_ np = py::module_::import("numpy");
  const auto fields = campaign::exportedFields();
  const auto n = static_cast<py::ssize_t>(stored.trials.size());
  py::list dtype, values;
  for (const auto& f : fields) {
    py::list col;
    for (const auto& t : stored.trials) {
      const CellValue v = f.get(t);
      switch (f.type) {
        case physics::FieldType::Integer: col.append(std::get<long long>(v)); break;
        case physics::FieldType::Unsigned: col.append(static_cast<std::uint64_t>(std::get<long long>(v))); break;
        case physics::FieldType::Boolean: col.append(std::get<long long>(v) != 0); break;
        case physics::FieldType::Real: col.append(std::get<double>(v)); break;
        case physics::FieldType::Text: col.append(std::get<std::string>(v)); break;
      }
    }
    const char* type = "U";
    switch (f.type) {
      case physics::FieldType::Integer: type = "<i8"; break;
      case physics::FieldType::Unsigned: type = "<u8"; break;
      case physics::FieldType::Boolean: type = "?"; break;
      case physics::FieldType::Real: type = "<f8"; break;
      case physics::FieldType::Text: type = "U"; break;
    }
    py::array a = np.attr("array")(col, "dtype"_a = type);
    dtype.append(py::make_tuple(f.name, a.attr("dtype")));
    values.append(a);
  }
  py::array out = np.attr("empty")(n, "dtype"_a = dtype);
  for (std::size_t k = 0; k < fields.size(); ++k) out[py::str(fields[k].name)] = values[k];
  return out;
}

}  // namespace gripsim::python
