// The number formats of every output file, in one place. Each output keeps the format it
// documents (docs/design.md §Contract); the functions here only turn a number into text. All are
// independent of the C locale, spell a NaN "nan" and infinities "inf" / "-inf", and keep the sign
// of -0 (add 0.0 to a value to drop it); an output that shows missing values as "" or "-" says so
// where it writes them.
#pragma once

#include <string>

namespace gripsim {

// The shortest text that reads back to the same double ("0.1", "1e-25", "2.248514440437069"):
// the campaign's canonical definition, its store meta and its CSV export.
std::string formatShortest(double x);

// `decimals` digits after the point, as printf's "%.*f" ("1.500000" for 1.5 and 6):
// configurations.csv and grasps.csv (6), the tables of analyse and simulate, the report's pages (3).
std::string formatFixed(double x, int decimals);

// At most `digits` significant digits, trailing zeros dropped, exponent form for very small
// and large values, as printf's "%.*g" ("0.333333" for 1/3 and 6): the report's CSV (6),
// analyse's CSV (10), the hand model files (10).
std::string formatSignificant(double x, int digits);

}  // namespace gripsim
