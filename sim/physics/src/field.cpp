// Ranges and lists of names of the field tables (field.hpp).
#include "gripsim/physics/field.hpp"

#include <cmath>
#include <sstream>

namespace gripsim::physics {

bool ValueRange::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string ValueRange::text() const {
  std::ostringstream o;
  o << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return o.str();
}

std::string orList(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

}  // namespace gripsim::physics
