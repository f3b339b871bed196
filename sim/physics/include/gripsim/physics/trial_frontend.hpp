// What every front end of one trial shares (gripsim simulate, the Python module's simulate()):
// the check of its conditions and the trial as one JSON object, generated from the field
// tables (resultFields, conditionFields, physicsFields).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "gripsim/error.hpp"
#include "gripsim/physics/trial.hpp"
#include "gripsim/physics/trial_fields.hpp"  // conditionsProblem
#include "gripsim/physics/trial_samples.hpp"
#include "gripsim/ranking.hpp"

namespace gripsim::physics {

// shape, config_id, rank, quality, every measure (a finger group as one array of three,
// NaN as null), "conditions" and "physics" objects.
nlohmann::json trialJson(const std::string& shape, const RankedConfiguration& rc, const TrialConditions& conditions,
                         const PhysicsSettings& physics, const TrialResult& result);

// The sampled verdict (simulate --samples): shape, config_id, rank, quality, engine, samples,
// perturbation, outcomes (counts by name), p_clean and p_held_or_clean each with _lo and _hi
// (Wilson 95 %), "conditions" and "physics" as trialJson's, and "trials": each sample's
// conditions, outcome and failure_reason.
nlohmann::json sampledJson(const std::string& shape, const RankedConfiguration& rc, const TrialConditions& conditions,
                           const PhysicsSettings& physics, const SamplePerturbation& perturbation,
                           const SampledVerdict& verdict);

}  // namespace gripsim::physics
