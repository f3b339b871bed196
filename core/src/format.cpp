#include "gripsim/format.hpp"

#include <charconv>
#include <cmath>

#include "gripsim/error.hpp"

namespace gripsim {
namespace {

// to_chars with its format and precision; non-finite values spelled out, the sign of a NaN dropped.
template <class... Format>
std::string charsOf(double x, std::size_t size, Format... format) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::string s(size, '\0');
  const auto r = std::to_chars(s.data(), s.data() + s.size(), x, format...);
  GRIPSIM_DEMAND(r.ec == std::errc());
  s.resize(static_cast<std::size_t>(r.ptr - s.data()));
  return s;
}

}  // namespace

std::string formatShortest(double x) { return charsOf(x, 32); }

std::string formatFixed(double x, int decimals) {
  GRIPSIM_DEMAND(decimals >= 0);
  // Sign, the 309 digits of the largest double, the point, the decimals.
  return charsOf(x, 312 + static_cast<std::size_t>(decimals), std::chars_format::fixed, decimals);
}

std::string formatSignificant(double x, int digits) {
  GRIPSIM_DEMAND(digits >= 0);
  // Sign, the digits, the point, "e-308".
  return charsOf(x, 16 + static_cast<std::size_t>(digits), std::chars_format::general, digits);
}

}  // namespace gripsim
