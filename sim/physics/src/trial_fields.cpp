// The field tables of a trial's conditions and measures (trial_fields.hpp).
#include "gripsim/physics/trial_fields.hpp"

#include <array>
#include <cstdint>

#include "gripsim/format.hpp"

namespace gripsim::physics {
namespace {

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

const std::vector<Field<TrialConditions>>& conditionFields() {
  using C = TrialConditions;
  using R = ValueRange;
  // A condition's row: its name (unit last), unit, member, range and help.
  const auto row = [](const char* name, const char* unit, double C::*member, ValueRange range, const char* help) {
    Field<C> f = realField<C>(name, unit, member);
    f.range = range;
    f.help = help;
    return f;
  };
  static const std::vector<Field<C>> fields = {
      row("mu", "", &C::mu, R::open(0, 10), "friction coefficient of the trial's finger contacts"),
      row("weight", "", &C::weight, R::leftOpen(0, 100), "weight index of the object (mass = base mass x weight)"),
      row("pos_error_mm", "mm", &C::pos_error_mm, R::closed(0, 100),
          "spread (std dev) of the palm's xy positioning error, mm"),
      row("yaw_error_deg", "deg", &C::yaw_error_deg, R::closed(0, 90), "spread (std dev) of the palm's yaw error, degrees"),
  };
  return fields;
}

const std::vector<Field<TrialConditions>>& conditionColumns() {
  using C = TrialConditions;
  static const std::vector<Field<C>> fields = [] {
    std::vector<Field<C>> f = conditionFields();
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

ParamProblem conditionsProblem(const TrialConditions& c) {
  for (const auto& f : conditionFields()) {
    const double v = std::get<double>(f.get(c));
    if (f.range->contains(v)) continue;
    // The value refused is part of the message, as the selection parameters' are.
    std::string range = f.range->text();
    if (!f.unit.empty()) range += " " + f.unit;
    return ParamProblem{f.name, "must be in " + range + ", got " + formatSignificant(v, 6)};
  }
  return {};
}

const std::vector<Field<TrialResult>>& resultFields() {
  using R = TrialResult;
  static const std::vector<Field<R>> fields = [] {
    std::vector<Field<R>> f;
    f.push_back(enumField<R, TrialOutcome>("outcome", &R::outcome, outcomeName, parseOutcome, "outcome"));
    f.push_back(enumField<R, TrialStatus>("status", &R::status, statusName, parseStatus, "status"));
    f.push_back(booleanField<R>("success", &R::success, ""));
    f.push_back(textField<R>("failure_reason", &R::failure_reason, "failure"));
    f.push_back(realField<R>("slip_time_s", "s", &R::slip_time_s, "slip time", 3));
    f.back().negative = "none";
    f.push_back(realField<R>("drop_time_s", "s", &R::drop_time_s, "drop time", 3));
    f.back().negative = "none";
    f.push_back(realField<R>("com_displacement_grasp_mm", "mm", &R::com_displacement_grasp_mm, "centre shift, closing-lifted"));
    f.push_back(realField<R>("com_displacement_transport_mm", "mm", &R::com_displacement_transport_mm,
                     "centre shift, lifted-end"));
    f.push_back(realField<R>("rotation_out_of_plane_deg", "deg", &R::rotation_out_of_plane_deg, "rotation out of plane"));
    f.push_back(realField<R>("in_hand_shift_mm", "mm", &R::in_hand_shift_mm, "in-hand shift, closing-end"));
    f.push_back(realField<R>("shove_mm", "mm", &R::shove_mm, "shove, approach and closing"));
    f.push_back(realField<R>("peak_pad_force_n", "N", &R::peak_pad_force_n, "peak pad force (10 ms mean)"));
    f.push_back(realField<R>("drive_load_ratio", "", &R::drive_load_ratio, "joint load over the drive's hold"));
    f.push_back(booleanField<R>("jam", &R::jam, "jam (joint load over 1.25x the drive's)"));
    f.push_back(realField<R>("resisted_force_n", "N", &R::resisted_force_n, "in-plane force resisted"));
    f.push_back(realField<R>("resisted_torque_nmm", "Nmm", &R::resisted_torque_nmm, "torque resisted, vertical axis", 0));
    f.push_back(realField<R>("wrench_force_n", "N", &R::wrench_force_n, "wrench space: in-plane force (LP)"));
    f.push_back(realField<R>("wrench_torque_nmm", "Nmm", &R::wrench_torque_nmm, "wrench space: torque, palm normal (LP)", 0));
    f.push_back(realField<R>("wrench_weakest_deg", "deg", &R::wrench_weakest_deg, "wrench space: weakest direction, palm frame", 1));
    f.push_back(realField<R>("grip_force_n", "N", &R::grip_force_n, "grip force, end of hold"));
    f.push_back(realField<R>("wrench_force_ratio", "", &R::wrench_force_ratio, "wrench force / (mu grip force)"));
    f.push_back(textField<R>("wrench_note", &R::wrench_note, "wrench note"));
    // Finger by finger (the store's column order), each a row of the printed table.
    for (int k = 0; k < 3; ++k) {
      f.push_back(fingerField("finger_slide", "mm", "mm", &R::finger_slide_mm, "slide along the side", k));
      f.push_back(fingerField("contact_force", "n", "N", &R::contact_force_n, "mean normal force held", k));
      f.push_back(fingerField("contact_error", "mm", "mm", &R::contact_error_mm, "landed vs planned contact", k));
      f.push_back(fingerField("pad_force_estimate", "n", "N", &R::pad_force_estimate_n, "pad force, torque / lever", k));
    }
    f.push_back(realField<R>("applied_palm_offset_mm", "mm", &R::applied_palm_offset_mm, "applied palm offset"));
    f.push_back(realField<R>("applied_yaw_offset_deg", "deg", &R::applied_yaw_offset_deg, "applied yaw offset"));
    Field<R> steps;
    steps.name = "steps";
    steps.type = FieldType::Integer;
    steps.get = [](const R& r) { return CellValue(static_cast<long long>(r.steps)); };
    steps.set = [](R& r, const CellValue& v) { r.steps = static_cast<long>(std::get<long long>(v)); };
    steps.label = "steps";
    f.push_back(std::move(steps));
    f.push_back(realField<R>("simulated_s", "s", &R::simulated_s, "simulated", 3));
    f.push_back(textField<R>("unstable_reason", &R::unstable_reason, "unstable"));
    // The prism simulated (docs/design.md §Object): a mesh's own height, a given mass; last, so
    // that the store can add them to a database written before them.
    f.push_back(realField<R>("object_height_mm", "mm", &R::object_height_mm, "object height", 1));
    f.push_back(realField<R>("object_mass_kg", "kg", &R::object_mass_kg, "object mass", 3));
    return f;
  }();
  return fields;
}

}  // namespace gripsim::physics
