// The field tables of a trial's conditions and measures (trial_fields.hpp).
#include "gripsim/physics/trial_fields.hpp"

#include <array>

#include "gripsim/format.hpp"

namespace gripsim::physics {
namespace {

template <class R>
Field<R> real(std::string name, std::string unit, double R::*m, std::string label = "", int decimals = 2) {
  Field<R> f;
  f.name = std::move(name);
  f.unit = std::move(unit);
  f.type = FieldType::Real;
  f.get = [m](const R& r) { return CellValue(r.*m); };
  f.set = [m](R& r, const CellValue& v) { r.*m = std::get<double>(v); };
  f.label = std::move(label);
  f.decimals = decimals;
  return f;
}

template <class R>
Field<R> text(std::string name, std::string R::*m, std::string label) {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Text;
  f.get = [m](const R& r) { return CellValue(r.*m); };
  f.set = [m](R& r, const CellValue& v) { r.*m = std::get<std::string>(v); };
  f.label = std::move(label);
  return f;
}

template <class R>
Field<R> boolean(std::string name, bool R::*m, std::string label) {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Boolean;
  f.get = [m](const R& r) { return CellValue(r.*m ? 1LL : 0LL); };
  f.set = [m](R& r, const CellValue& v) { r.*m = std::get<long long>(v) != 0; };
  f.label = std::move(label);
  return f;
}

// An enum stored as its name: nameOf gives the text, parse reads it back.
template <class R, class E>
Field<R> enumText(std::string name, E R::*m, const char* (*nameOf)(E), bool (*parse)(const std::string&, E*),
                  std::string label) {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Text;
  f.get = [m, nameOf](const R& r) { return CellValue(std::string(nameOf(r.*m))); };
  f.set = [m, parse](R& r, const CellValue& v) { parse(std::get<std::string>(v), &(r.*m)); };
  f.label = std::move(label);
  return f;
}

// The three fields of one finger array, for finger `k`: "<stem>_f<k+1>_<suffix>".
Field<TrialResult> fingerField(const std::string& stem, const std::string& suffix, std::string unit,
                               std::array<double, 3> TrialResult::*m, std::string label, int k) {
  Field<TrialResult> f;
  f.name = stem + "_f" + std::to_string(k + 1) + "_" + suffix;
  f.unit = std::move(unit);
  f.type = FieldType::Real;
  const auto i = static_cast<std::size_t>(k);
  f.get = [m, i](const TrialResult& r) { return CellValue((r.*m)[i]); };
  f.set = [m, i](TrialResult& r, const CellValue& v) { (r.*m)[i] = std::get<double>(v); };
  f.label = std::move(label);
  f.group = stem + "_" + suffix;
  f.finger = k;
  return f;
}

}  // namespace

bool parseStatus(const std::string& text, TrialStatus* status) {
  for (TrialStatus s : {TrialStatus::Success, TrialStatus::Failure, TrialStatus::Unstable})
    if (text == statusName(s)) {
      *status = s;
      return true;
    }
  return false;
}

bool parseOutcome(const std::string& text, TrialOutcome* outcome) {
  for (TrialOutcome o : {TrialOutcome::Clean, TrialOutcome::Held, TrialOutcome::Dropped, TrialOutcome::Unstable})
    if (text == outcomeName(o)) {
      *outcome = o;
      return true;
    }
  return false;
}

const std::vector<ConditionField>& conditionTable() {
  using C = TrialConditions;
  static const std::vector<ConditionField> table = {
      {"mu", "", &C::mu, {0, 10, true, true}, "--mu", "friction coefficient of the trial's finger contacts"},
      {"weight", "", &C::weight, ValueRange::leftOpen(0, 100), "--weight",
       "weight index of the object (mass = base mass x weight)"},
      {"pos_error_mm", "mm", &C::pos_error_mm, ValueRange::closed(0, 100), "--pos-error-mm",
       "spread (std dev) of the palm's xy positioning error, mm"},
      {"yaw_error_deg", "deg", &C::yaw_error_deg, ValueRange::closed(0, 90), "--yaw-error-deg",
       "spread (std dev) of the palm's yaw error, degrees"},
  };
  return table;
}

ParamProblem conditionsProblem(const TrialConditions& c) {
  for (const ConditionField& f : conditionTable()) {
    const double v = c.*f.member;
    if (f.range.contains(v)) continue;
    // The value refused is part of the message, as the selection parameters' are.
    std::string range = f.range.text();
    if (*f.unit) range += std::string(" ") + f.unit;
    return ParamProblem{f.name, "must be in " + range + ", got " + formatSignificant(v, 6)};
  }
  return {};
}

const std::vector<Field<TrialConditions>>& conditionFields() {
  using C = TrialConditions;
  static const std::vector<Field<C>> fields = [] {
    std::vector<Field<C>> f;
    for (const ConditionField& c : conditionTable()) f.push_back(real(c.name, c.unit, c.member));
    Field<C> seed;
    seed.name = "seed";
    seed.type = FieldType::Unsigned;
    seed.get = [](const C& c) { return CellValue(static_cast<long long>(c.seed)); };
    seed.set = [](C& c, const CellValue& v) { c.seed = static_cast<std::uint64_t>(std::get<long long>(v)); };
    f.push_back(std::move(seed));
    return f;
  }();
  return fields;
}

const std::vector<Field<TrialResult>>& resultFields() {
  using R = TrialResult;
  static const std::vector<Field<R>> fields = [] {
    std::vector<Field<R>> f;
    f.push_back(enumText("outcome", &R::outcome, outcomeName, parseOutcome, "outcome"));
    f.push_back(enumText("status", &R::status, statusName, parseStatus, "status"));
    f.push_back(boolean("success", &R::success, ""));
    f.push_back(text("failure_reason", &R::failure_reason, "failure"));
    f.push_back(real("slip_time_s", "s", &R::slip_time_s, "slip time", 3));
    f.back().negative = "none";
    f.push_back(real("drop_time_s", "s", &R::drop_time_s, "drop time", 3));
    f.back().negative = "none";
    f.push_back(real("com_displacement_grasp_mm", "mm", &R::com_displacement_grasp_mm, "centre shift, closing-lifted"));
    f.push_back(real("com_displacement_transport_mm", "mm", &R::com_displacement_transport_mm,
                     "centre shift, lifted-end"));
    f.push_back(real("rotation_out_of_plane_deg", "deg", &R::rotation_out_of_plane_deg, "rotation out of plane"));
    f.push_back(real("in_hand_shift_mm", "mm", &R::in_hand_shift_mm, "in-hand shift, closing-end"));
    f.push_back(real("shove_mm", "mm", &R::shove_mm, "shove, approach and closing"));
    f.push_back(real("peak_pad_force_n", "N", &R::peak_pad_force_n, "peak pad force (10 ms mean)"));
    f.push_back(real("drive_load_ratio", "", &R::drive_load_ratio, "joint load over the drive's hold"));
    f.push_back(boolean("jam", &R::jam, "jam (joint load over 1.25x the drive's)"));
    f.push_back(real("resisted_force_n", "N", &R::resisted_force_n, "in-plane force resisted"));
    f.push_back(real("resisted_torque_nmm", "Nmm", &R::resisted_torque_nmm, "torque resisted, vertical axis", 0));
    f.push_back(real("wrench_force_n", "N", &R::wrench_force_n, "wrench space: in-plane force (LP)"));
    f.push_back(real("wrench_torque_nmm", "Nmm", &R::wrench_torque_nmm, "wrench space: torque, palm normal (LP)", 0));
    f.push_back(real("wrench_weakest_deg", "deg", &R::wrench_weakest_deg, "wrench space: weakest direction, palm frame", 1));
    f.push_back(real("grip_force_n", "N", &R::grip_force_n, "grip force, end of hold"));
    f.push_back(real("wrench_force_ratio", "", &R::wrench_force_ratio, "wrench force / (mu grip force)"));
    f.push_back(text("wrench_note", &R::wrench_note, "wrench note"));
    // Finger by finger (the store's column order), each a row of the printed table.
    for (int k = 0; k < 3; ++k) {
      f.push_back(fingerField("finger_slide", "mm", "mm", &R::finger_slide_mm, "slide along the side", k));
      f.push_back(fingerField("contact_force", "n", "N", &R::contact_force_n, "mean normal force held", k));
      f.push_back(fingerField("contact_error", "mm", "mm", &R::contact_error_mm, "landed vs planned contact", k));
      f.push_back(fingerField("pad_force_estimate", "n", "N", &R::pad_force_estimate_n, "pad force, torque / lever", k));
    }
    f.push_back(real("applied_palm_offset_mm", "mm", &R::applied_palm_offset_mm, "applied palm offset"));
    f.push_back(real("applied_yaw_offset_deg", "deg", &R::applied_yaw_offset_deg, "applied yaw offset"));
    Field<R> steps;
    steps.name = "steps";
    steps.type = FieldType::Integer;
    steps.get = [](const R& r) { return CellValue(static_cast<long long>(r.steps)); };
    steps.set = [](R& r, const CellValue& v) { r.steps = static_cast<long>(std::get<long long>(v)); };
    steps.label = "steps";
    f.push_back(std::move(steps));
    f.push_back(real("simulated_s", "s", &R::simulated_s, "simulated", 3));
    f.push_back(text("unstable_reason", &R::unstable_reason, "unstable"));
    // The prism simulated (docs/design.md §Object): a mesh's own height, a given mass; last, so
    // that the store can add them to a database written before them.
    f.push_back(real("object_height_mm", "mm", &R::object_height_mm, "object height", 1));
    f.push_back(real("object_mass_kg", "kg", &R::object_mass_kg, "object mass", 3));
    return f;
  }();
  return fields;
}

}  // namespace gripsim::physics
