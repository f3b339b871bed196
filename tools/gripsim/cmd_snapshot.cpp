// gripsim snapshot: off-screen rendered PNGs of one physics trial's key moments, or (--top N)
// a contact sheet of the N best configurations of a shape with their trial outcomes.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>

#include "commands.hpp"
#include "gripsim/error.hpp"
#include "gripsim/io/raster.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/render/snapshot.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_frontend.hpp"
#include "options.hpp"
#include "snapshot_cli.hpp"

namespace gripsim::cli {

// A file-name-safe stem of the shape: its name, or a file's name without directory or extension.
std::string shapeStem(const std::string& shape) {
  std::string stem = std::filesystem::path(shape).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return stem.empty() ? "shape" : stem;
}

void writeRenderedMoments(render::TrialSnapshotter& snapshotter, const std::string& out_dir, const std::string& prefix,
                          int* written, int* failed, std::FILE* log) {
  for (const auto& s : snapshotter.render(out_dir, prefix)) {
    if (s.ok) {
      if (std::isfinite(s.object_z_mm))
        std::fprintf(log, "wrote %s (%s at %.2f s, object's lowest point %.0f mm above the table)\n", s.path.c_str(),
                     s.moment.c_str(), s.time_s, std::abs(s.object_z_mm) < 0.5 ? 0.0 : s.object_z_mm);  // no "-0"
      else
        std::fprintf(log, "wrote %s (%s at %.2f s)\n", s.path.c_str(), s.moment.c_str(), s.time_s);
      ++*written;
    } else {
      std::cerr << "gripsim: warning: snapshot " << s.moment << " not written: " << s.failure << "\n";
      ++*failed;
    }
  }
}

physics::TrialResult writeTrialSnapshots(const Ranking& ranking, int config_id, const physics::TrialConditions& conditions,
                                         physics::PhysicsSettings physics, const std::string& shape,
                                         const std::string& out_dir, std::FILE* log) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (!std::filesystem::is_directory(out_dir)) throw InputError(out_dir, "cannot create the output directory");
  physics.disturbance = false;  // every moment is taken before it
  const physics::HandModel hand =
      physics::loadHandModel(physics.hand_urdf.empty() ? physics::defaultHandUrdf() : physics.hand_urdf);
  const render::SnapshotModels models = render::makeSnapshotModels(hand, ranking.contour, physics.object_height_mm);
  const auto& rc = ranking.configs.at(static_cast<std::size_t>(config_id));
  render::TrialSnapshotter snapshotter(models, render::SnapshotOptions{}, rc.config);
  const physics::TrialResult result =
      physics::runTrial(ranking.contour, rc.config, conditions, physics, snapshotter.observer());
  int written = 0, failed = 0;
  writeRenderedMoments(snapshotter, out_dir, shapeStem(shape) + "_config" + std::to_string(config_id) + "_", &written,
                       &failed, log);
  if (failed > 0) std::cerr << "gripsim: " << written << " written, " << failed << " failed\n";
  return result;
}

namespace {

struct SnapshotCliOptions {
  ShapeOptions shape;
  std::string config = "best";
  std::string moments;                 // comma-separated; empty: all
  std::string camera = "oblique";
  std::string eye, target;             // "x,y,z" mm: a camera of one's own
  double fov_deg = 35;
  std::string size = "640x480";
  int samples = render::SnapshotOptions{}.samples;
  bool overlay_contacts = false, overlay_planned = false;
  std::string out = ".";
  int top = 0;                         // > 0: contact sheet of the top N configurations
  std::string sheet_moment = "lifted";
  std::uint64_t seed = 1;
  physics::TrialConditions trial;          // --mu, --weight, --pos-error-mm, --yaw-error-deg (as gripsim simulate)
  physics::ObjectSize object;              // --object-height-mm, --mass-kg, --density-kg-m3
  physics::PhysicsSettings physics;        // --time-step-ms, --solver-iterations, --engine
  std::string hand_urdf;
  std::vector<std::string> physics_items;  // --physics KEY=VALUE
};

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

render::Vec3d parseVec3(const std::string& text, const std::string& option) {
  const auto parts = splitList(text);
  render::Vec3d v{};
  if (parts.size() != 3) throw InputError(option, "expected x,y,z in mm, got '" + text + "'");
  for (int i = 0; i < 3; ++i) {
    try {
      std::size_t used = 0;
      v[i] = std::stod(parts[i], &used);
      if (used != parts[i].size() || !std::isfinite(v[i])) throw std::invalid_argument(parts[i]);
    } catch (const std::exception&) {
      throw InputError(option, "not a number: '" + parts[i] + "'");
    }
  }
  return v;
}

void checkMoment(const std::string& m, const std::string& option) {
  const auto& names = render::trialMomentNames();
  if (std::find(names.begin(), names.end(), m) == names.end())
    throw InputError(option, "unknown moment '" + m + "' (before_closing, closed, lifted, end)");
}

// The graded outcome and why it is not clean: "held: tilted 23 deg".
std::string outcome(const physics::TrialResult& r) {
  std::string s = physics::outcomeName(r.outcome);
  if (r.status == physics::TrialStatus::Unstable) return r.unstable_reason.empty() ? s : s + ": " + r.unstable_reason;
  return r.failure_reason.empty() ? s : s + ": " + r.failure_reason;
}

// The snapshot options from the flags, every flag checked (the trial's conditions and the
// camera's field of view included) before anything is ranked or simulated.
render::SnapshotOptions snapshotOptions(const SnapshotCliOptions& o) {
  render::SnapshotOptions snap;
  {
    static const std::regex size_re(R"((\d{1,5})x(\d{1,5}))");
    std::smatch m;
    if (!std::regex_match(o.size, m, size_re)) throw InputError("--size", "expected WIDTHxHEIGHT, got '" + o.size + "'");
    snap.width = std::stoi(m[1]);
    snap.height = std::stoi(m[2]);
    if (snap.width < 16 || snap.height < 16 || snap.width > 8192 || snap.height > 8192)
      throw InputError("--size", "each side must be 16..8192 pixels, got " + o.size);
  }
  if (o.samples < 1 || o.samples > 16) throw InputError("--samples", "must be 1..16");
  snap.samples = o.samples;
  if (!render::parseCameraPreset(o.camera, &snap.preset))
    throw InputError("--camera", "unknown camera '" + o.camera + "' (top, oblique, side)");
  snap.overlay_contacts = o.overlay_contacts;
  snap.overlay_planned = o.overlay_planned;
  for (const auto& m : splitList(o.moments)) {
    checkMoment(m, "--moments");
    snap.moments.push_back(m);
  }
  if (o.top < 0) throw InputError("--top", "must be positive");
  if (o.top > 0) checkMoment(o.sheet_moment, "--sheet-moment");
  if (const ParamProblem p = physics::conditionsProblem(o.trial); !p.empty())
    throw InputError(flagOf("", p.field), p.problem);
  if (!(o.fov_deg > 1 && o.fov_deg < 170)) throw InputError("--fov-deg", "must be between 1 and 170 degrees");
  return snap;
}

// The physics settings of the flags, without the disturbance phase (every moment is taken before it).
physics::PhysicsSettings snapshotPhysics(const SnapshotCliOptions& o) {
  physics::PhysicsSettings physics = o.physics;
  physics.hand_urdf = o.hand_urdf;
  applyPhysicsOptions(o.physics_items, physics);
  physics.disturbance = false;  // every moment is taken before it
  if (const std::string problem = physics.validate(); !problem.empty()) throw InputError("physics", problem);
  return physics;
}

// The configurations to run: one (an id or the best), or the top N by rank (then every moment
// is kept: the sheet picks one).
std::vector<int> configIds(const SnapshotCliOptions& o, const Ranking& ranking, render::SnapshotOptions* snap) {
  std::vector<int> ids;
  if (o.top > 0) {
    for (int i = 0; i < o.top && i < int(ranking.config_order.size()); ++i) ids.push_back(ranking.config_order[i]);
    snap->moments.clear();  // all kept; the sheet picks one
  } else if (o.config == "best") {
    ids.push_back(ranking.config_order.front());
  } else {
    int id = -1;
    try {
      std::size_t used = 0;
      id = std::stoi(o.config, &used);
      if (used != o.config.size()) id = -1;
    } catch (const std::exception&) {
      id = -1;
    }
    if (id < 0 || id >= int(ranking.configs.size()))
      throw InputError("--config", "no configuration '" + o.config + "' (ids 0.." +
                                       std::to_string(ranking.configs.size() - 1) + " or best)");
    ids.push_back(id);
  }
  return ids;
}

// A contact sheet's cell: the sheet moment, or the last one the trial reached when it ended early.
render::SheetCell sheetCell(const render::TrialSnapshotter& snapshotter, const physics::TrialResult& result,
                            const std::string& sheet_moment, int id, const char* title) {
  const std::vector<render::Snapshot> shots = snapshotter.render();
  const render::Snapshot* shown = shots.empty() ? nullptr : &shots.back();
  for (const auto& s : shots)
    if (s.moment == sheet_moment) shown = &s;
  render::SheetCell cell;
  cell.title = title;
  cell.caption = outcome(result);
  cell.good = result.status == physics::TrialStatus::Success;
  if (shown && shown->moment != sheet_moment) cell.caption += " (" + shown->moment + ")";
  if (shown && shown->ok) cell.image = shown->image;
  else std::cerr << "gripsim: warning: config " << id << " not rendered: "
                 << (shown ? shown->failure : "the trial reported no moment") << "\n";
  return cell;
}

// DIR/<stem>_sheet.png of the cells; a failure to write it is a warning, counted.
void writeSheet(const std::vector<render::SheetCell>& cells, const std::string& stem,
                const physics::TrialConditions& conditions, const SnapshotCliOptions& o, int* written, int* failed) {
  char heading[256];
  std::snprintf(heading, sizeof heading, "%s: top %zu grips at mu %.2f, weight %.2g (%s)", stem.c_str(),
                cells.size(), conditions.mu, conditions.weight, o.sheet_moment.c_str());
  const std::string path = o.out + "/" + stem + "_sheet.png";
  try {
    io::writePng(render::composeContactSheet(cells, heading), path, io::PngCompression::FastRle);
    std::printf("wrote %s\n", path.c_str());
    ++*written;
  } catch (const InputError& e) {
    std::cerr << "gripsim: warning: contact sheet not written: " << e.what() << "\n";
    ++*failed;
  }
}

void run(const SnapshotCliOptions& o) {
  render::SnapshotOptions snap = snapshotOptions(o);
  physics::PhysicsSettings physics = snapshotPhysics(o);

  const Ranking ranking = loadAndRank(o.shape);
  if (ranking.config_order.empty()) throw InputError(o.shape.shape, "no feasible configuration to simulate");
  applyObjectSizeOptions(ranking.contour, o.object, physics);

  if (!o.eye.empty()) {
    render::Camera cam;
    cam.eye_mm = parseVec3(o.eye, "--eye");
    const Vec2& c = ranking.contour.centroid_mm;
    cam.target_mm = o.target.empty() ? render::Vec3d{c.x(), c.y(), 0.5 * physics.object_height_mm}
                                     : parseVec3(o.target, "--target");
    cam.fov_y_deg = o.fov_deg;
    snap.camera = cam;
  }
  const std::vector<int> ids = configIds(o, ranking, &snap);

  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (!std::filesystem::is_directory(o.out)) throw InputError(o.out, "cannot create the output directory");

  const physics::HandModel hand = physics::loadHandModel(physics.hand_urdf.empty() ? physics::defaultHandUrdf() : physics.hand_urdf);
  const render::SnapshotModels models = render::makeSnapshotModels(hand, ranking.contour, physics.object_height_mm);
  physics::TrialConditions conditions = o.trial;
  conditions.seed = o.seed;

  const std::string stem = shapeStem(o.shape.shape);
  std::vector<render::SheetCell> cells;
  int written = 0, failed = 0;
  for (const int id : ids) {
    const auto& rc = ranking.configs[id];
    render::TrialSnapshotter snapshotter(models, snap, rc.config);
    const physics::TrialResult result = physics::runTrial(ranking.contour, rc.config, conditions, physics, snapshotter.observer());
    char title[128];
    std::snprintf(title, sizeof title, "rank %d  config %d  Q %.2f", rc.rank, id, rc.quality);
    std::cout << stem << " config " << id << " (rank " << rc.rank << "): " << outcome(result) << "\n";
    if (o.top > 0) {
      cells.push_back(sheetCell(snapshotter, result, o.sheet_moment, id, title));
      continue;
    }
    writeRenderedMoments(snapshotter, o.out, stem + "_config" + std::to_string(id) + "_", &written, &failed);
  }
  if (o.top > 0) writeSheet(cells, stem, conditions, o, &written, &failed);
  if (failed > 0) std::cerr << "gripsim: " << written << " written, " << failed << " failed\n";
}

}  // namespace

void addSnapshotCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("snapshot", "off-screen rendered PNGs of a physics trial's key moments");
  auto o = std::make_shared<SnapshotCliOptions>();
  // As in gripsim simulate: --mu and --weight are the trial's, the ranking's are --select-*.
  addShapeOptions(*cmd, o->shape, "select-");
  addWeightsOption(*cmd, o->shape);
  addConditionOptions(*cmd, o->trial);
  cmd->add_option("--config", o->config, "configuration id (config_id of configurations.csv) or best")
      ->capture_default_str();
  cmd->add_option("--moments", o->moments, "comma-separated: before_closing,closed,lifted,end (default all)");
  cmd->add_option("--camera", o->camera, "camera preset: top, oblique, side")->capture_default_str();
  cmd->add_option("--eye", o->eye, "camera position x,y,z in mm (overrides --camera)");
  cmd->add_option("--target", o->target, "point looked at x,y,z in mm (default: object centre)");
  cmd->add_option("--fov-deg", o->fov_deg, "vertical field of view of --eye, degrees")->capture_default_str();
  cmd->add_option("--size", o->size, "image size WIDTHxHEIGHT in pixels")->capture_default_str();
  cmd->add_option("--samples", o->samples, "anti-aliasing samples per pixel (1 = off, fastest)")
      ->capture_default_str();
  cmd->add_flag("--overlay-contacts", o->overlay_contacts, "draw measured contact points and force arrows");
  cmd->add_flag("--overlay-planned", o->overlay_planned, "draw the configuration's planned contact points");
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--top", o->top, "contact sheet of the N best configurations instead (DIR/<shape>_sheet.png)");
  cmd->add_option("--sheet-moment", o->sheet_moment, "moment shown in the contact sheet")->capture_default_str();
  cmd->add_option("--seed", o->seed, "trial seed")->capture_default_str();
  addObjectSizeOptions(*cmd, o->object);
  cmd->add_option("--hand", o->hand_urdf, "hand URDF (default models/barrett/barrett.urdf)");
  addSolverOptions(*cmd, o->physics);
  addEngineOption(*cmd, o->physics);
  addPhysicsOption(*cmd, o->physics_items);
  cmd->callback([o] { run(*o); });
}

}  // namespace gripsim::cli
