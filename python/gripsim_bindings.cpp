// The Python module's bindings (gripsim_module.hpp): the Shape and RankResult types and every
// function of `import gripsim`, with their docstrings and defaults.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <variant>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/io/weights_file.hpp"
#include "gripsim/learned_weights.hpp"
#include "gripsim/campaign/select.hpp"
#include "gripsim/physics/engine.hpp"
#include "gripsim/render/snapshot.hpp"
#include "gripsim_module.hpp"

using namespace pybind11::literals;

namespace gripsim::python {
namespace {

py::dict counts(const Ranking& r) {
  const GraspCounts& gc = r.grasp_counts;
  const ConfigurationCounts& cc = r.config_counts;
  return py::dict("regions"_a = r.regions.size(), "triplets_tried"_a = gc.triplets_tried,
                  "triplets_not_spanning"_a = gc.not_spanning, "triplets_cones_disjoint"_a = gc.cones_disjoint,
                  "triplets_contact_off_region"_a = gc.contact_off_region, "pairs_tried"_a = gc.pairs_tried,
                  "grasps"_a = r.grasps.size(), "three_finger_grasps"_a = gc.three_finger,
                  "two_finger_grasps"_a = gc.two_finger, "configurations"_a = r.configs.size(),
                  "configuration_attempts"_a = cc.attempted, "dropped_spread_over_limit"_a = cc.spread_too_wide,
                  "dropped_contact_behind_finger"_a = cc.contact_behind, "dropped_out_of_reach"_a = cc.out_of_reach,
                  "dropped_contacts_same_side"_a = cc.same_side, "dropped_parallel_finger_lines"_a = cc.parallel);
}

// The configuration columns of a ranking: learned_score last when learned weights ranked it.
std::vector<RankingColumn> configColumns(const Ranking& r) {
  std::vector<RankingColumn> columns = configurationColumns();
  if (rankedByLearnedWeights(r)) columns.push_back(learnedScoreColumn());
  return columns;
}

// The best configuration as a dict {column: value} of the configurations table, or None.
py::object best(const Result& res) {
  const Ranking& r = *res.ranking;
  if (r.config_order.empty()) return py::none();
  py::dict row;
  for (const RankingColumn& c : configColumns(r)) {
    const CellValue v = c.get(r, r.config_order.front());
    if (const auto* n = std::get_if<long long>(&v)) row[py::str(c.name)] = py::int_(*n);
    else if (const auto* x = std::get_if<double>(&v)) row[py::str(c.name)] = py::float_(*x);
    else row[py::str(c.name)] = py::str(std::get<std::string>(v));
  }
  return std::move(row);
}

py::array vertices(const Contour& c) {
  py::array_t<double> v({static_cast<py::ssize_t>(c.vertices.size()), py::ssize_t{2}});
  auto w = v.mutable_unchecked<2>();
  for (std::size_t i = 0; i < c.vertices.size(); ++i) {
    w(i, 0) = c.vertices[i].x();
    w(i, 1) = c.vertices[i].y();
  }
  return std::move(v);
}

void bindShape(py::module_& m) {
  py::class_<Shape>(m, "Shape", "An object outline seen from above: a simple counter-clockwise polygon in mm.")
      .def_property_readonly("name", [](const Shape& s) { return s.contour.name; }, "shape name or file it came from")
      .def_property_readonly("vertices", [](const Shape& s) { return vertices(s.contour); },
                             "(N, 2) float array of the vertices, mm, counter-clockwise")
      .def_property_readonly("area_mm2", [](const Shape& s) { return s.contour.area_mm2; }, "enclosed area, mm2")
      .def_property_readonly("perimeter_mm", [](const Shape& s) { return s.contour.perimeter_mm; }, "perimeter, mm")
      .def_property_readonly("centroid_mm", [](const Shape& s) { return py::make_tuple(s.contour.centroid_mm.x(), s.contour.centroid_mm.y()); },
                             "area centroid (x, y), mm")
      .def_property_readonly("major_axis_deg", [](const Shape& s) { return s.contour.major_axis_rad * kDeg; },
                             "direction of the major principal inertia axis, degrees")
      .def_property_readonly("semi_axes_mm", [](const Shape& s) { return py::make_tuple(s.contour.semi_major_mm, s.contour.semi_minor_mm); },
                             "(major, minor) semi-axes of the ellipse with the same second moments, mm")
      .def_property_readonly("notes", [](const Shape& s) { return s.notes; }, "the loader's remarks (several objects, holes ...)")
      .def_property_readonly("height_mm",
                             [](const Shape& s) { return s.contour.height_mm > 0 ? py::object(py::float_(s.contour.height_mm)) : py::object(py::none()); },
                             "the object's own height, mm: a mesh's extent along its up axis (the prism simulate() "
                             "stands on the table); None for outlines, contour files and images")
      .def("__repr__", [](const Shape& s) {
        return "<gripsim.Shape '" + s.contour.name + "': " + std::to_string(s.contour.vertices.size()) + " vertices, area " +
               std::to_string(static_cast<long>(std::lround(s.contour.area_mm2))) + " mm2>";
      });
}

void bindResult(py::module_& m) {
  py::class_<Result>(m, "RankResult",
                     "A ranking: every feasible Barrett configuration of a shape, scored by the thesis's criteria.")
      .def_property_readonly("configurations",
                             [](const Result& r) { return table(*r.ranking, configColumns(*r.ranking), r.ranking->config_order); },
                             "structured array, one row per configuration, best first: the columns and units of "
                             "configurations.csv (config_id, rank, grasp_id, two_finger, thumb, quality, c1..g2, "
                             "grasp_rank, grasp_quality, regions, contacts mm, force/deviation deg, extensions mm, "
                             "spread_deg, palm_x_mm, palm_y_mm, palm_yaw_deg, focus mm, then by finger the region's end "
                             "points region_f1_a_x_mm ..., curvature_f1 ... and normal_f1_deg ..., enough to "
                             "recompute s3, s4 and g1; learned_score last when ranked by weights=)")
      .def_property_readonly("grasps", [](const Result& r) { return table(*r.ranking, graspColumns(), r.ranking->grasp_order); },
                             "structured array, one row per grasp, best first: the columns and units of grasps.csv")
      .def_property_readonly("best", &best, "the best configuration as a dict {column: value} (the columns of configurations), or None "
                             "when no configuration is feasible")
      .def_property_readonly("counts", [](const Result& r) { return counts(*r.ranking); },
                             "regions, grasps, configurations and why placements were dropped (summary.json's counts)")
      .def_property_readonly("notes", [](const Result& r) { return r.notes; }, "the loader's remarks")
      .def_property_readonly("shape", [](const Result& r) { return Shape{r.ranking->contour, r.notes}; }, "the ranked Shape")
      .def("to_pandas",
           [](const Result& r, const std::string& which) {
             if (which == "configurations") return toPandas(table(*r.ranking, configColumns(*r.ranking), r.ranking->config_order));
             if (which == "grasps") return toPandas(table(*r.ranking, graspColumns(), r.ranking->grasp_order));
             throw InputError("table", "unknown table '" + which + "' (configurations, grasps)");
           },
           "table"_a = "configurations",
           "The configurations (or table=\"grasps\") as a pandas DataFrame; ImportError without pandas.")
      .def("__len__", [](const Result& r) { return r.ranking->configs.size(); })
      .def("__repr__", [](const Result& r) {
        return "<gripsim.RankResult '" + r.ranking->contour.name + "': " + std::to_string(r.ranking->grasps.size()) +
               " grasps, " + std::to_string(r.ranking->configs.size()) + " configurations>";
      });
}

// gripsim.shapes() and gripsim.load().
void defineLoad(py::module_& m) {
  m.def("shapes", [] {
    py::dict d;
    for (const auto& n : io::builtinShapeNames()) d[py::str(n)] = io::builtinShapeDescription(n);
    return d;
  }, "The built-in shapes: {name: description}, as `gripsim shapes` lists them.");

  m.def("load",
        [](const py::object& source, const py::object& mm_per_px, const py::object& size_mm,
           const py::object& mesh_unit, const py::object& up) {
          return load(source, optionalNumber(mm_per_px, "mm_per_px"), optionalNumber(size_mm, "size_mm"),
                      optionalText(mesh_unit, "mesh_unit"), optionalText(up, "up"));
        },
        "source"_a, "mm_per_px"_a = py::none(), "size_mm"_a = py::none(), "mesh_unit"_a = py::none(),
        "up"_a = py::none(),
        R"(Load an outline.

source     a built-in shape name (gripsim.shapes()), a contour file (x y in mm per line),
           a silhouette image, a mesh seen from above (STL, OBJ, PLY, glTF), or an (N, 2)
           array of vertices in mm
mm_per_px  image scale, mm per pixel (images only)
size_mm    image scale: the object's longest side, mm (images only)
mesh_unit  the mesh's length unit: "mm" (default), "cm", "m" or "in" (gripsim --mesh-unit)
up         the mesh's up axis: "z" (default), "y" or "x" (gripsim --up)

Returns a Shape (area_mm2, centroid_mm, major_axis_deg, semi_axes_mm, vertices).
Raises ValueError for a bad outline (NaN, self-intersecting, too few vertices) with the
command line's message, FileNotFoundError for a missing file, TypeError for a wrong type.)");
}

// gripsim.rank(), its defaults the thesis's selection parameters.
void defineRank(py::module_& m) {
  const SelectionParams d;
  m.def("rank",
        [](const py::object& shape, const py::object& mu, const py::object& pos_error_mm, const py::object& weight,
           const py::object& eta_mm, const py::object& generation_mu, const py::object& min_region_mm,
           const py::object& weights) {
          const SelectionParams p = selectionParams(number(mu, "mu"), number(pos_error_mm, "pos_error_mm"),
                                                    number(weight, "weight"), number(eta_mm, "eta_mm"),
                                                    number(generation_mu, "generation_mu"),
                                                    number(min_region_mm, "min_region_mm"));
          // The weights first, as gripsim rank --weights: a bad file is reported before the shape's work.
          std::optional<LearnedWeights> learned;
          if (py::isinstance<py::dict>(weights)) {
            const std::string json_text = py::module_::import("json").attr("dumps")(weights).cast<std::string>();
            learned = io::parseWeights(json_text, "weights");
          } else if (!weights.is_none()) {
            const std::string path = pathArg(weights, "weights");
            try {
              learned = io::readWeightsFile(path);
            } catch (const InputError& e) {
              if (!exists(path)) fileNotFound(e, path);
              throw;
            }
          }
          Result res = rankAny(shape, p);
          if (learned) {
            auto ranked = std::make_shared<Ranking>(*res.ranking);
            rankByLearnedWeights(*ranked, *learned);
            res.ranking = std::move(ranked);
          }
          return res;
        },
        "shape"_a, "mu"_a = d.criteria.mu, "pos_error_mm"_a = d.criteria.pos_error_mm, "weight"_a = d.criteria.weight,
        "eta_mm"_a = d.criteria.eta_mm, "generation_mu"_a = d.grasps.generation_mu,
        "min_region_mm"_a = d.regions.min_region_mm, "weights"_a = py::none(),
        R"(Rank every feasible Barrett configuration of a shape (gripsim rank).

shape          a Shape, or anything gripsim.load() takes
mu             friction coefficient threshold of the criteria (thesis 0.4)
pos_error_mm   positioning error threshold lambda, mm (thesis 2)
weight         object weight index W: 0.5 light, 1 medium, 2 heavy
eta_mm         optimal maximum finger extension, mm (thesis 101.5)
generation_mu  friction of the grasp-generation cones
min_region_mm  shortest grasping region, mm
weights        learned weights (gripsim rank --weights): the path of a weights.json that
               gripsim report wrote, or its content as a dict; the configurations are then
               ranked by learned_score (rank 1 highest; quality stays the thesis's sum)

Every number may be a Python or NumPy scalar. Returns a RankResult: .configurations and
.grasps (structured arrays with the columns and units of configurations.csv and grasps.csv,
best first), .best (a dict of the best configuration), .counts, .notes, .to_pandas().
A wrong type is a TypeError, a bad value a ValueError, both naming the keyword. The GIL is
released while ranking.)");
}

// The engines as the docstrings name them: "bullet" (default) or "mujoco".
std::string engineDocText() {
  std::string s;
  const auto& rows = physics::engineRegistry();
  for (std::size_t i = 0; i < rows.size(); ++i)
    s += std::string(i == 0 ? "" : i + 1 == rows.size() ? " or " : ", ") + '"' + rows[i].name + '"' +
         (i == 0 ? " (default)" : "");
  return s;
}

const char* simulateDoc() {
  static const std::string doc = R"(One physics trial of a ranked configuration (gripsim simulate --json): the Barrett hand
closes on the extruded object, lifts, holds and shakes it, then loads it in the grasp plane.

shape          a RankResult (its configuration ids), or a Shape or anything gripsim.load()
               takes, ranked with the thesis's selection parameters (as gripsim rank)
config         "best" or a configuration id (config_id of the configurations table)
seed           seed of every random draw of the trial
engine         the physics engine, )" + engineDocText() + R"( (as --engine, or
               physics={"engine": ...}; given both ways, they must agree)
physics        {setting: value} overrides, keyed like a campaign file's physics: block
               (object_height_mm, base_mass_kg, time_step_s, solver_iterations, hold_s,
               clean_tilt_deg, disturbance, engine ...); its object_height_mm and base_mass_kg
               are the defaults of a shape without its own
object_height_mm   the prism's height, mm (default: a mesh's own height, else 50)
mass_kg        the object's mass at weight index 1, kg (default: density_kg_m3 x the prism's
               volume, else base_mass_kg, 0.3); the trial's mass is it x weight
density_kg_m3  the object's density, kg/m3
samples        K: the verdict as a probability instead, K trials each slightly perturbed (palm
               0.5 mm and yaw 0.5 deg added, mu and mass x (1 +- 5 %)), returning the dict of
               simulate --samples K --json: outcomes, p_clean, p_clean_lo, p_clean_hi,
               p_held_or_clean (with _lo, _hi, Wilson 95 %), perturbation, trials
**conditions   the trial's conditions (as simulate's flags), each a number:
)" + conditionsDoc("  ") + R"(
Returns a dict with the keys of simulate --json: outcome (clean, held, dropped, unstable),
status, success (clean by default), failure_reason, slip_time_s, shove_mm, in_hand_shift_mm,
peak_pad_force_n, jam, resisted_force_n, resisted_torque_nmm,
wrench_force_n, wrench_torque_nmm, grip_force_n, wrench_force_ratio, wrench_note,
drop_time_s, com displacements mm, rotation_out_of_plane_deg, finger_slide_mm,
contact_force_n, contact_error_mm (three per finger, None where a finger never touched), ...,
engine, conditions and physics. The GIL is released during the trial: threads run trials in parallel
with the same results as one thread.)";
  return doc.c_str();
}

// gripsim.simulate().
void defineSimulate(py::module_& m) {
  m.def("simulate",
        [](const py::object& shape, const py::object& config, const py::object& seed, const py::object& engine,
           const py::object& physics, const py::object& object_height_mm, const py::object& mass_kg,
           const py::object& density_kg_m3, const py::object& samples, const py::kwargs& given) {
          return simulate(shape, config, conditions("simulate", given, seedArg(seed)), optionalText(engine, "engine"),
                          physics, objectSize(object_height_mm, mass_kg, density_kg_m3),
                          samples.is_none() ? std::optional<long long>() : integer(samples, "samples"));
        },
        "shape"_a, "config"_a = "best", "seed"_a = 1, "engine"_a = py::none(), "physics"_a = py::none(),
        "object_height_mm"_a = py::none(), "mass_kg"_a = py::none(), "density_kg_m3"_a = py::none(),
        "samples"_a = py::none(), simulateDoc());
}

// gripsim.select().
void defineSelect(py::module_& m) {
  static const std::string doc = R"(The grip that holds, chosen in physics (gripsim select --json): the ranking's best
`candidates` configurations tried under the variation model by successive halving, up to
`budget` trials, and the one with the highest estimated probability of a clean grip.

shape          as simulate() takes it
candidates     the best N of the ranking (default 10)
budget         trials at most (default 100)
seed           every draw; the same seed gives the same choice on any number of threads
jobs           threads (default: every core)
engine, physics  as simulate()
object_height_mm, mass_kg, density_kg_m3
               the object's size as simulate() takes it (default: a mesh's own height)
**conditions   the variation model: each condition a number, a (lo, hi) pair (uniform) or a
               distribution's text as a campaign file writes it ("normal:0.8,0.1",
               "choice:0.3,0.8"):
)" + conditionsDoc("  ") + R"(
Returns the dict of select --json: status ("selected" or "no_candidate_holds"), config_id,
rank, quality, p_clean with p_clean_lo and p_clean_hi, trials, runner_up, candidates,
rounds, the variation model, and the chosen grip's pose (object_from_palm, 4x4 in m) and
joints (pre-shape and closing angles by URDF joint name). The GIL is released.)";
  m.def("select",
        [](const py::object& shape, const py::object& candidates, const py::object& budget, const py::object& seed,
           const py::object& jobs, const py::object& engine, const py::object& physics,
           const py::object& object_height_mm, const py::object& mass_kg, const py::object& density_kg_m3,
           const py::kwargs& given) {
          return select(shape, variationModel("select", given), candidates, budget, seed, jobs,
                        optionalText(engine, "engine"), physics, objectSize(object_height_mm, mass_kg, density_kg_m3));
        },
        "shape"_a, "candidates"_a = campaign::SelectOptions{}.candidates, "budget"_a = campaign::SelectOptions{}.budget,
        "seed"_a = 1, "jobs"_a = py::none(), "engine"_a = py::none(), "physics"_a = py::none(),
        "object_height_mm"_a = py::none(), "mass_kg"_a = py::none(), "density_kg_m3"_a = py::none(), doc.c_str());
}

// gripsim.snapshot().
void defineSnapshot(py::module_& m) {
  static const std::string doc = R"(Rendered key moments of one trial (gripsim snapshot).

shape, config, seed, engine, physics, object_height_mm, mass_kg, density_kg_m3   as simulate()
moments     a list of before_closing, closed, lifted, end (default: all)
camera      "top", "oblique" or "side"
width, height   pixels, 16..8192
samples     multisampling per pixel, 1..16
**conditions   the trial's conditions, as simulate():
)" + conditionsDoc("  ") + R"(
Returns {moment: (height, width, 3) uint8 RGB array}, top row first.)";
  m.def("snapshot",
        [](const py::object& shape, const py::object& config, const py::object& moments, const py::object& camera,
           const py::object& width, const py::object& height, const py::object& samples,
           const py::object& overlay_contacts, const py::object& overlay_planned, const py::object& seed,
           const py::object& engine, const py::object& physics, const py::object& object_height_mm,
           const py::object& mass_kg, const py::object& density_kg_m3, const py::kwargs& given) {
          std::optional<std::vector<std::string>> names;
          if (!moments.is_none()) {
            if (py::isinstance<py::str>(moments) || !py::isinstance<py::iterable>(moments))
              wrongType("moments", "a list of moment names", moments);
            names.emplace();
            for (const auto& m : moments) names->push_back(text(m, "moments"));
          }
          const auto pixels = [](const py::object& v, const char* name) {
            const long long n = integer(v, name);
            return static_cast<int>(std::clamp<long long>(n, INT_MIN, INT_MAX));
          };
          return snapshot(shape, config, names, text(camera, "camera"), pixels(width, "width"),
                          pixels(height, "height"), pixels(samples, "samples"),
                          flag(overlay_contacts, "overlay_contacts"), flag(overlay_planned, "overlay_planned"),
                          conditions("snapshot", given, seedArg(seed)), optionalText(engine, "engine"), physics,
                          objectSize(object_height_mm, mass_kg, density_kg_m3));
        },
        "shape"_a, "config"_a = "best", "moments"_a = py::none(), "camera"_a = "oblique", "width"_a = 640,
        "height"_a = 480, "samples"_a = render::SnapshotOptions{}.samples, "overlay_contacts"_a = false,
        "overlay_planned"_a = false, "seed"_a = 1,
        "engine"_a = py::none(), "physics"_a = py::none(), "object_height_mm"_a = py::none(),
        "mass_kg"_a = py::none(), "density_kg_m3"_a = py::none(), doc.c_str());
}

// gripsim.read_campaign().
void defineReadCampaign(py::module_& m) {
  m.def("read_campaign", [](const py::object& db) { return readCampaign(pathArg(db, "db")); }, "db"_a,
        R"(Every trial of a campaign database as a structured array, the rows and columns of
gripsim export (ordered by shape, config_id, condition_index, repeat_index, engine; NaN where
the export's field is empty). pandas.DataFrame(gripsim.read_campaign(db)) gives a DataFrame.
Raises FileNotFoundError for a missing file, ValueError for a file that is not a campaign
database.)");
}

}  // namespace
}  // namespace gripsim::python

PYBIND11_MODULE(_gripsim, m) {
  using namespace gripsim;
  using namespace gripsim::python;
  m.doc() = "gripsim: rank planar three-finger Barrett-hand grips of an object outline (thesis criteria) and "
            "simulate them in Bullet. Lengths in mm, angles in degrees, forces in N, times in s.";
  m.attr("__version__") = GRIPSIM_VERSION;

  // Bad input is ValueError with the command line's message "<source>: <problem>".
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, pythonTerms(e.what()).c_str());
    }
  });

  bindShape(m);
  bindResult(m);

  defineLoad(m);
  defineRank(m);
  defineSimulate(m);
  defineSelect(m);
  defineSnapshot(m);
  defineReadCampaign(m);
}
