// Rendered snapshots of a physics trial's key moments (before_closing, closed, lifted, end)
// and contact sheets of several grips, built on the generic renderer.
#pragma once

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gripsim/configuration.hpp"
#include "gripsim/contour.hpp"
#include "gripsim/physics/hand_model.hpp"
#include "gripsim/render/renderer.hpp"
#include "gripsim/physics/trial.hpp"

namespace gripsim::render {

// The moments runTrial reports, in order.
const std::vector<std::string>& trialMomentNames();

struct SnapshotOptions {
  int width = 640, height = 480;          // pixels
  int samples = 1;                        // multisampling per pixel (4: smoother edges, 3x slower)
  CameraPreset preset = CameraPreset::Oblique;
  std::optional<Camera> camera;           // overrides the preset when set
  bool overlay_contacts = false;          // measured contact points and force arrows
  bool overlay_planned = false;           // the configuration's planned contact points
  double arrow_mm_per_n = 2.5;            // force arrow length per newton (clamped 8..60 mm)
  double hand_opacity = -1;               // < 0: 0.3 from the top (the palm hides the grip), else 1
  std::vector<std::string> moments;       // moments to keep; empty: all
};

// Meshes built once per hand and object: the hand's visual meshes converted to mm, and the
// contour extruded to a prism (contour frame, z = 0 .. height_mm).
struct SnapshotModels {
  struct LinkVisual {
    std::shared_ptr<const RenderMesh> mesh;
    Mat4d link_from_mesh;                 // the URDF visual origin, mm
  };
  std::map<std::string, LinkVisual> links;
  std::shared_ptr<const RenderMesh> object;
  double object_height_mm = 0;
};
SnapshotModels makeSnapshotModels(const physics::HandModel& hand, const Contour& contour, double object_height_mm);
// The contour extruded to a closed prism, caps triangulated (mm, contour frame).
std::shared_ptr<const RenderMesh> makePrismMesh(const Contour& contour, double height_mm);

// The scene of one moment: the object at its "object" pose (the contour frame in the world),
// each hand link at its pose, optional overlays.
RenderScene sceneOfMoment(const SnapshotModels& models, const physics::TrialMoment& moment,
                          const Configuration* planned, const SnapshotOptions& options);

struct Snapshot {
  std::string moment;
  double time_s = 0;
  bool ok = false;
  std::string failure;                    // why it could not be rendered or written
  std::string path;                       // the PNG written, when a directory was given
  io::Image image;
  // The object's lowest point above the world's z = 0, the table top, at this moment (mm):
  // about the lift for a held grip, about 0 for an object on the table.
  double object_z_mm = std::numeric_limits<double>::quiet_NaN();
};

// Collects a trial's moments (pass observer() to runTrial), then renders them all with one
// camera framing every moment, so that the pictures of one trial compare directly.
class TrialSnapshotter {
public:
  TrialSnapshotter(const SnapshotModels& models, SnapshotOptions options,
                   std::optional<Configuration> planned = std::nullopt);
  physics::MomentObserver observer();
  const std::vector<physics::TrialMoment>& moments() const { return moments_; }
  // Renders the kept moments; writes DIR/<prefix><moment>.png atomically when out_dir is not
  // empty. Failures are recorded per snapshot, never thrown.
  std::vector<Snapshot> render(const std::string& out_dir = "", const std::string& prefix = "") const;

private:
  const SnapshotModels& models_;
  SnapshotOptions options_;
  std::optional<Configuration> planned_;
  std::vector<physics::TrialMoment> moments_;
};

// One cell of a contact sheet: a picture (or a failure) with two caption lines.
struct SheetCell {
  io::Image image;                        // empty when the snapshot failed
  std::string title;                      // e.g. "rank 1  config 7  Q 3.23"
  std::string caption;                    // e.g. "success" or "failure: dropped during lift"
  bool good = true;                       // colours the caption (green / red)
};
// Cells in a grid (columns wide), each scaled to cell_width, under a heading line.
io::Image composeContactSheet(const std::vector<SheetCell>& cells, const std::string& heading,
                              int columns = 3, int cell_width = 320);

}  // namespace gripsim::render
