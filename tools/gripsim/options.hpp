// Options every command that starts from a shape shares: the shape itself, its scale when it
// is an image, and the selection parameters of the ranking.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gripsim/io/shape_source.hpp"
#include "gripsim/physics/object_model.hpp"
#include "gripsim/physics/physics_settings.hpp"
#include "gripsim/physics/trial_fields.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::cli {

struct ShapeOptions {
  std::string shape;              // built-in name or file
  io::ImageScale scale;           // for images
  std::string mesh_unit;          // for meshes: --mesh-unit mm|cm|m|in, empty = mm
  std::string up = "z";           // for meshes: --up x|y|z
  SelectionParams params;         // thesis parameters and generation thresholds
  std::string flag_prefix;        // of the selection flags: "" (--mu) or "select-" (--select-mu)
  std::string weights;            // --weights FILE: rank by a learned weights.json; empty = by quality
};

// Adds SHAPE, --mm-per-px, --size-mm, --mesh-unit, --up and the selection parameters --mu, --pos-error-mm,
// --weight, --eta-mm, --generation-mu, --min-region-mm to a command. Commands whose --mu,
// --weight and --pos-error-mm are a physics trial's conditions (simulate, snapshot) pass
// selection_prefix "select-": their ranking then uses --select-mu ... with the thesis's
// defaults, so that configuration ids are the ones `gripsim rank` prints.
void addShapeOptions(CLI::App& cmd, ShapeOptions& opts, const std::string& selection_prefix = "");

// Adds --weights FILE (rank, simulate, snapshot): the configurations are then ranked by the
// learned score of FILE (rank 1 = highest), quality staying the thesis's sum.
void addWeightsOption(CLI::App& cmd, ShapeOptions& opts);

// Adds --time-step-ms and --solver-iterations (simulate, snapshot), written into `physics`.
void addSolverOptions(CLI::App& cmd, physics::PhysicsSettings& physics);

// Adds --engine bullet|mujoco (simulate, snapshot), written into `physics`.
void addEngineOption(CLI::App& cmd, physics::PhysicsSettings& physics);

// Adds --physics KEY=VALUE (simulate, snapshot; repeatable): any physics setting by its
// campaign file key (physicsFields), so that a stored trial can be rerun with its campaign's
// settings. The items land in `items`; applyPhysicsOptions sets them after the other flags.
void addPhysicsOption(CLI::App& cmd, std::vector<std::string>& items);
// Throws InputError("--physics", ...) for an item that is not KEY=VALUE of a known key.
void applyPhysicsOptions(const std::vector<std::string>& items, physics::PhysicsSettings& physics);

// Adds a flag per row of the trial's condition table (physics::conditionFields: --mu, --weight,
// --pos-error-mm, --yaw-error-deg), each with its help and its default (simulate, snapshot).
void addConditionOptions(CLI::App& cmd, physics::TrialConditions& conditions);

// Adds --object-height-mm, --mass-kg and --density-kg-m3 (simulate, snapshot): the shape's own
// prism, 0 when not given (physics::applyObjectSize).
void addObjectSizeOptions(CLI::App& cmd, physics::ObjectSize& size);
// physics::applyObjectSize with the flags' names in its errors, then the settings' validation.
void applyObjectSizeOptions(const Contour& contour, const physics::ObjectSize& size, physics::PhysicsSettings& physics);

// Loads the contour (printing the loader's notes on stderr) and validates the parameters;
// throws InputError on either.
Contour loadShapeContour(const ShapeOptions& opts);
Ranking loadAndRank(const ShapeOptions& opts);

// The command-line flag of a parameter field: ("select-", "pos_error_mm") -> "--select-pos-error-mm".
std::string flagOf(const std::string& prefix, const std::string& field);

}  // namespace gripsim::cli
