// A trial's conditions and measures, each described once (docs/design.md §Records described
// once): its name (unit in the name), unit, type, the printed table's label, and how to read and
// write it. The campaign store's columns, the export, `simulate --json`, simulate's printed table
// and the store's reader are all generated from these tables: a new measure is added here and
// nowhere else.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "gripsim/cell_value.hpp"
#include "gripsim/error.hpp"
#include "gripsim/physics/trial.hpp"

namespace gripsim::physics {

enum class FieldType {
  Integer,   // stored as SQLite INTEGER
  Unsigned,  // a 64-bit unsigned number (a seed), stored as INTEGER with the same bits
  Boolean,   // INTEGER 0/1; true/false in JSON
  Real,      // REAL; NaN and infinities are stored as NULL, null in JSON
  Text,      // TEXT
};
// A field's value is a CellValue (cell_value.hpp): Integer, Unsigned (its bits) and Boolean as
// its long long, Real as its double, Text as its string.

// What a field is, whatever record holds it.
struct FieldInfo {
  std::string name;          // store column and JSON key, unit last: "finger_slide_f1_mm"
  std::string unit;          // "mm", "s", "N", ""; the printed table's "(unit)"
  FieldType type = FieldType::Real;
  std::string label;         // printed table row ("" not printed), without the unit
  int decimals = 2;          // printed table digits after the point
  const char* negative = nullptr;  // printed instead of a negative value ("none": never happened)
  // Per-finger fields (F1, F2, F3) share a group: one JSON array and one printed row.
  std::string group;         // "finger_slide_mm", "" for a scalar
  int finger = -1;           // 0, 1, 2 in a group
};

// One field of a record type (TrialConditions, TrialResult, or a campaign's records).
template <class Record>
struct Field : FieldInfo {
  std::function<CellValue(const Record&)> get;
  std::function<void(Record&, const CellValue&)> set;
};

// A condition a trial varies, described once: the TrialConditions member, its name (the campaign
// file's key and the store's column, unit last), unit, valid range, command-line flag and help.
// Its default is TrialConditions' initialiser. The range check (conditionsProblem: the trial
// itself, simulate, snapshot, select, the Python module, campaign files), the store's columns
// (conditionFields), and the flags of simulate and snapshot all follow from the row: a new
// condition is a member of TrialConditions, one row of conditionTable(), and its use in trial.cpp.
struct ConditionField {
  const char* name;                  // "pos_error_mm"
  const char* unit;                  // "mm", "deg", "" (dimensionless)
  double TrialConditions::*member;
  ValueRange range;
  const char* flag;                  // "--pos-error-mm"
  const char* help;                  // one line for --help, with the unit
};
// mu, weight, pos_error_mm, yaw_error_deg: the campaign file's condition axes, in their order.
const std::vector<ConditionField>& conditionTable();

// The first condition out of its range, named as TrialConditions names it ("mu", "must be in
// (0, 10), got 12"; the unit after the range); empty() when valid.
ParamProblem conditionsProblem(const TrialConditions& c);

// The conditionTable() rows' columns, then seed.
const std::vector<Field<TrialConditions>>& conditionFields();
// Every measure of TrialResult, in the store's column order: outcome, status, success,
// failure_reason, slip_time_s ... unstable_reason. Wall times per phase are not measures and not listed.
const std::vector<Field<TrialResult>>& resultFields();

// TrialStatus from statusName's text, TrialOutcome from outcomeName's; false for any other text.
bool parseStatus(const std::string& text, TrialStatus* status);
bool parseOutcome(const std::string& text, TrialOutcome* outcome);

}  // namespace gripsim::physics
