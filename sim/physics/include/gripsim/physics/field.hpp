// One field of a record, described once (docs/design.md §Records described once): its name (unit
// in the name), type, how to read and write it, and, for a field one sets, its help and valid
// range. Every record described field by field uses this one mechanism: the physics settings
// (physicsFields), a trial's conditions (conditionFields) and measures (resultFields), and the
// campaign store's columns. What reads a table (a campaign file, the command-line flags, the
// Python keywords, the store, JSON, the printed tables) is generated from the rows.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "gripsim/cell_value.hpp"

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

// A valid range of a number: lo to hi, each end open or closed.
struct ValueRange {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;

  static constexpr ValueRange closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr ValueRange leftOpen(double lo, double hi) { return {lo, hi, true, false}; }  // (lo, hi]
  static constexpr ValueRange open(double lo, double hi) { return {lo, hi, true, true}; }
  static constexpr ValueRange positive() { return {0, std::numeric_limits<double>::infinity(), true, true}; }
  bool contains(double v) const;  // never for NaN or an infinity
  std::string text() const;       // "(0, 1000]"
};

// What a field is, whatever record holds it.
struct FieldInfo {
  std::string name;          // store column, JSON key, campaign key: unit last ("finger_slide_f1_mm")
  std::string unit;          // "mm", "s", "N", ""; the printed table's "(unit)"
  FieldType type = FieldType::Real;
  std::string label;         // printed table row ("" not printed), without the unit
  int decimals = 2;          // printed table digits after the point
  const char* negative = nullptr;  // printed instead of a negative value ("none": never happened)
  // Per-finger fields (F1, F2, F3) share a group: one JSON array and one printed row.
  std::string group;         // "finger_slide_mm", "" for a scalar
  int finger = -1;           // 0, 1, 2 in a group
  // A field one sets (a physics setting, a trial condition):
  std::string help;                  // one line for --help and the docs, with the unit
  std::optional<ValueRange> range;   // a number's valid values; an Integer below lo is refused where written
  std::string problem;               // the message out of range; empty: "<name> must be in <range>"
  bool path = false;                 // a Text that is a file path
  std::vector<std::string> choices;  // a Text that is one of these names; empty: any text
};

// One field of a record type.
template <class Record>
struct Field : FieldInfo {
  std::function<CellValue(const Record&)> get;
  std::function<void(Record&, const CellValue&)> set;
};

// "a, b or c".
std::string orList(const std::vector<std::string>& names);

// The fields of the member types a record has: each its name, unit, member and printed label.
template <class R>
Field<R> realField(std::string name, std::string unit, double R::*m, std::string label = "", int decimals = 2) {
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
Field<R> integerField(std::string name, int R::*m) {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Integer;
  f.get = [m](const R& r) { return CellValue(static_cast<long long>(r.*m)); };
  f.set = [m](R& r, const CellValue& v) { r.*m = static_cast<int>(std::get<long long>(v)); };
  return f;
}

template <class R>
Field<R> textField(std::string name, std::string R::*m, std::string label = "") {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Text;
  f.get = [m](const R& r) { return CellValue(r.*m); };
  f.set = [m](R& r, const CellValue& v) { r.*m = std::get<std::string>(v); };
  f.label = std::move(label);
  return f;
}

template <class R>
Field<R> booleanField(std::string name, bool R::*m, std::string label = "") {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Boolean;
  f.get = [m](const R& r) { return CellValue(r.*m ? 1LL : 0LL); };
  f.set = [m](R& r, const CellValue& v) { r.*m = std::get<long long>(v) != 0; };
  f.label = std::move(label);
  return f;
}

// An enum stored as its name: nameOf gives the text, parse reads it back (a name parse refuses
// leaves the member as it was).
template <class R, class E>
Field<R> enumField(std::string name, E R::*m, const char* (*nameOf)(E), bool (*parse)(const std::string&, E*),
                   std::string label = "") {
  Field<R> f;
  f.name = std::move(name);
  f.type = FieldType::Text;
  f.get = [m, nameOf](const R& r) { return CellValue(std::string(nameOf(r.*m))); };
  f.set = [m, parse](R& r, const CellValue& v) { parse(std::get<std::string>(v), &(r.*m)); };
  f.label = std::move(label);
  return f;
}

// The field of that name in a table, or nullptr.
template <class R>
const Field<R>* findField(const std::vector<Field<R>>& fields, const std::string& name) {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

// A number field's value as a double (Real, Integer), for its range.
template <class R>
double numberOf(const Field<R>& f, const R& r) {
  const CellValue v = f.get(r);
  return f.type == FieldType::Real ? std::get<double>(v) : static_cast<double>(std::get<long long>(v));
}

}  // namespace gripsim::physics
