// A trial's conditions and measures, each described once (docs/design.md §Records described
// once): its name (unit in the name), unit, type, the printed table's label, and how to read and
// write it. The campaign store's columns, the export, `simulate --json`, simulate's printed table
// and the store's reader are all generated from these tables: a new measure is added here and
// nowhere else.
#pragma once

#include <string>
#include <vector>

#include "gripsim/error.hpp"
#include "gripsim/physics/field.hpp"
#include "gripsim/physics/trial.hpp"

namespace gripsim::physics {

// The conditions a trial varies, described once (field.hpp): each a TrialConditions member with
// its name (the campaign file's key and the store's column, unit last), unit, valid range and help;
// its default is TrialConditions' initialiser. Generated from these rows: the range check
// (conditionsProblem: the trial itself, simulate, snapshot, select, the Python module, campaign
// files), the campaign file's condition axes and their grid, the flags of simulate, snapshot and
// select and the Python keywords. A new condition is a member of TrialConditions, one row
// here, and its use in the trial (trial.cpp).
// mu, weight, pos_error_mm, yaw_error_deg: the campaign file's condition axes, in their order.
const std::vector<Field<TrialConditions>>& conditionFields();
// conditionFields(), then seed: the store's columns and JSON's conditions.
const std::vector<Field<TrialConditions>>& conditionColumns();

// The first condition out of its range, named as TrialConditions names it ("mu", "must be in
// (0, 10), got 12"; the unit after the range); empty() when valid.
ParamProblem conditionsProblem(const TrialConditions& c);

// Every measure of TrialResult, in the store's column order: outcome, status, success,
// failure_reason, slip_time_s ... unstable_reason. Wall times per phase are not measures and not listed.
const std::vector<Field<TrialResult>>& resultFields();

// TrialStatus from statusName's text, TrialOutcome from outcomeName's; false for any other text.
bool parseStatus(const std::string& text, TrialStatus* status);
bool parseOutcome(const std::string& text, TrialOutcome* outcome);

}  // namespace gripsim::physics
