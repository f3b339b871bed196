// The constants every layer shares, one definition each (docs/design.md §Units): pi, the
// millimetre-metre conversion at the engine boundary, and the marker of a value that could not
// be computed. Header-only, no dependency: core, io, sim and tools all include it.
#pragma once

#include <limits>

namespace gripsim {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kMmToM = 1e-3;  // millimetres (core, files) to metres (the engines)
inline constexpr double kMToMm = 1e3;
// A measure or statistic that could not be computed (a quiet NaN; never compared with ==).
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace gripsim
