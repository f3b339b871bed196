// The value of one cell of a table of records, whatever the table: a ranking's CSV columns
// (ranking_tables.hpp) and a trial's fields (the store's columns, the export, simulate --json;
// physics/trial_fields.hpp). An integer as long long, a real as double (NaN: no value), text.
#pragma once

#include <string>
#include <variant>

namespace gripsim {

using CellValue = std::variant<long long, double, std::string>;

}  // namespace gripsim
