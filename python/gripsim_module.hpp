// The Python module's vocabulary, shared by its two sources: gripsim_module.cpp converts
// Python arguments and calls the libraries; gripsim_bindings.cpp binds the types and
// functions with their docstrings. Private to python/.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gripsim/campaign/campaign.hpp"
#include "gripsim/campaign/select.hpp"
#include "gripsim/contour.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/ranking.hpp"
#include "gripsim/ranking_tables.hpp"
#include "gripsim/units.hpp"

namespace py = pybind11;

namespace gripsim::python {

inline constexpr double kDeg = 180.0 / kPi;

// A loaded outline with the loader's notes.
struct Shape {
  Contour contour;
  std::vector<std::string> notes;
};

// A ranking; shared so that simulate() and snapshot() can use it without copying.
struct Result {
  std::shared_ptr<const Ranking> ranking;
  std::vector<std::string> notes;
};

bool exists(const std::string& path);
// FileNotFoundError(ENOENT, "<path>: <problem>", path): the command line's message.
[[noreturn]] void fileNotFound(const InputError& e, const std::string& path);
// The source as a string when it is a str or os.PathLike, else nullopt.
std::optional<std::string> pathText(const py::handle& source);
// The Python type's name of an argument, for TypeError messages.
std::string typeName(const py::handle& v);
[[noreturn]] void wrongType(const std::string& name, const std::string& expected, const py::handle& v);
bool isBool(const py::handle& v);
// A real number from any Python real: int, float, a NumPy scalar, a 0-d array. Strings, bools,
// None and complex numbers are a TypeError naming the keyword.
double number(const py::handle& v, const std::string& name);
std::optional<double> optionalNumber(const py::handle& v, const std::string& name);
// An integer from int or a NumPy integer (anything with __index__); floats and bools are a TypeError.
long long integer(const py::handle& v, const std::string& name);
bool flag(const py::handle& v, const std::string& name);
std::string text(const py::handle& v, const std::string& name);
std::optional<std::string> optionalText(const py::handle& v, const std::string& name);
// A file path: a str or an os.PathLike.
std::string pathArg(const py::handle& v, const std::string& name);
// The command line's flags in a message, in Python's terms: `--mesh-unit m` is mesh_unit="m".
std::string pythonTerms(std::string m);
double optionalPositive(const std::optional<double>& v);
// A mesh file's unit and up axis, as --mesh-unit and --up take them (mm and z when not given).
io::MeshUnits meshUnits(const std::optional<std::string>& unit, const std::optional<std::string>& up);
Shape load(const py::handle& source, std::optional<double> mm_per_px, std::optional<double> size_mm,
           std::optional<std::string> mesh_unit, std::optional<std::string> up,
           const std::string& source_name = "source");
// A structured array: one field per column, one row per id, written straight into its
// buffer (texts are ASCII lists of ids: fixed-width little-endian UCS4, "<U").
py::array table(const Ranking& r, const std::vector<RankingColumn>& columns, const std::vector<int>& ids);
py::object toPandas(const py::array& records);
SelectionParams selectionParams(double mu, double pos_error_mm, double weight, double eta_mm, double generation_mu,
                                double min_region_mm);
Result rankShape(const Shape& shape, const SelectionParams& params);
// A Shape (not copied), or anything load() takes (loaded with the default scale), ranked.
Result rankAny(const py::handle& shape, const SelectionParams& params);
// A ranking result, or a shape ranked with the thesis's selection parameters (as the command
// line's simulate does without --select-*), so that configuration ids match rank().
Result asResult(const py::handle& shape);
int configId(const Ranking& ranking, const py::handle& config);
physics::EngineKind engineArg(const std::string& source, const std::string& name);
// The trial's conditions from the keywords of `function` (one per row of physics::conditionFields,
// its default when not given), range-checked; TypeError for a keyword that is no condition.
physics::TrialConditions conditions(const char* function, const py::kwargs& given, std::uint64_t seed);
// select()'s variation model from its condition keywords (distributionArg each).
campaign::VariationModel variationModel(const char* function, const py::kwargs& given);
// A docstring's lines of the condition keywords: name, help, range, default.
std::string conditionsDoc(const char* indent);
// Physics settings from a dict keyed like the campaign file's `physics:` (physicsFields), the
// engine by its name; `engine` (the engine= keyword) when given, which must agree with the dict's.
physics::PhysicsSettings physicsSettings(const py::handle& physics_arg, const std::optional<std::string>& engine);
// nlohmann::json to Python objects: null None, integers int, numbers float (the same double).
py::object toPython(const nlohmann::json& j);
std::uint64_t seedArg(const py::handle& v);
// The object size keywords (object_height_mm=, mass_kg=, density_kg_m3=; None: not given).
physics::ObjectSize objectSize(const py::handle& height_mm, const py::handle& mass_kg, const py::handle& density_kg_m3);
// The shape's own prism into the settings, errors named by the keywords.
void applyObject(const Contour& contour, const physics::ObjectSize& size, physics::PhysicsSettings& p);
py::dict simulate(const py::handle& shape, const py::handle& config, const physics::TrialConditions& conditions,
                  const std::optional<std::string>& engine, const py::handle& physics_overrides,
                  const physics::ObjectSize& object, std::optional<long long> samples);
// A condition of the variation model as select's command line writes it: a number, a (lo, hi)
// pair (uniform), or the text of a distribution ("normal:0.8,0.1", "choice:0.3,0.8").
campaign::ConditionDistribution distributionArg(const py::handle& v, const std::string& name);
py::dict select(const py::handle& shape, const campaign::VariationModel& model, const py::handle& candidates,
                const py::handle& budget, const py::handle& seed, const py::handle& jobs,
                const std::optional<std::string>& engine, const py::handle& physics_overrides,
                const physics::ObjectSize& size);
py::dict snapshot(const py::handle& shape, const py::handle& config, const std::optional<std::vector<std::string>>& moments,
                  const std::string& camera, int width, int height, int samples, bool overlay_contacts,
                  bool overlay_planned, const physics::TrialConditions& conditions,
                  const std::optional<std::string>& engine, const py::handle& physics_overrides,
                  const physics::ObjectSize& object);
py::array readCampaign(const std::string& db);

}  // namespace gripsim::python
