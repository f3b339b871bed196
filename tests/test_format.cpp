// The number formats of the output files: printf's digits without its locale, the shortest
// round trip, non-finite values spelled out.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "gripsim/format.hpp"

using gripsim::formatFixed;
using gripsim::formatShortest;
using gripsim::formatSignificant;

namespace {

std::string printfOf(const char* format, int precision, double x) {
  char buf[512];
  std::snprintf(buf, sizeof buf, format, precision, x);
  return buf;
}

// Doubles of every magnitude and sign, exact halves and tiny values among them.
std::vector<double> sampleValues() {
  std::vector<double> v{0.0, -0.0, 0.5, 1.5, 2.5, -2.5, 0.125, 0.375, 1e-25, 5e-4, -5e-4, 0.1, 1e15, 1e22,
                        123456789.0, 9.9999995, std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min()};
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> exponent(-30, 30);
  for (int i = 0; i < 2000; ++i) v.push_back(unit(rng) * std::pow(10.0, exponent(rng)));
  for (int i = 0; i < 500; ++i) {
    const std::uint64_t bits = rng();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    if (std::isfinite(x)) v.push_back(x);
  }
  return v;
}

}  // namespace

TEST(Format, FixedIsPrintfsFixedNotation) {
  for (const double x : sampleValues())
    for (const int decimals : {0, 1, 2, 3, 6, 10}) EXPECT_EQ(formatFixed(x, decimals), printfOf("%.*f", decimals, x)) << x;
  EXPECT_EQ(formatFixed(1.5, 6), "1.500000");
  EXPECT_EQ(formatFixed(-1e-9, 6), "-0.000000");  // the sign of a value rounded to zero stays
  EXPECT_EQ(formatFixed(0.125, 2), "0.12");        // exact halves round to even, as printf
}

TEST(Format, SignificantIsPrintfsGeneralNotation) {
  for (const double x : sampleValues())
    for (const int digits : {1, 3, 6, 10, 17}) EXPECT_EQ(formatSignificant(x, digits), printfOf("%.*g", digits, x)) << x;
  EXPECT_EQ(formatSignificant(1.0 / 3.0, 6), "0.333333");
  EXPECT_EQ(formatSignificant(2.0, 6), "2");
  EXPECT_EQ(formatSignificant(1.5e-7, 6), "1.5e-07");
  EXPECT_EQ(formatSignificant(-0.0, 6), "-0");
  EXPECT_EQ(formatSignificant(-0.0 + 0.0, 6), "0");
}

TEST(Format, ShortestReadsBackToTheSameDouble) {
  for (const double x : sampleValues()) {
    const std::string s = formatShortest(x);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), x) << s;
    EXPECT_EQ(std::signbit(std::strtod(s.c_str(), nullptr)), std::signbit(x)) << s;
  }
  EXPECT_EQ(formatShortest(0.1), "0.1");
  EXPECT_EQ(formatShortest(0.4), "0.4");
  EXPECT_EQ(formatShortest(101.5), "101.5");
  EXPECT_EQ(formatShortest(1.2033903200349365e-25), "1.2033903200349365e-25");
  EXPECT_EQ(formatShortest(7.0), "7");
}

TEST(Format, NonFiniteValuesAreSpelledOut) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& f : {+[](double x) { return formatShortest(x); }, +[](double x) { return formatFixed(x, 3); },
                        +[](double x) { return formatSignificant(x, 6); }}) {
    EXPECT_EQ(f(inf), "inf");
    EXPECT_EQ(f(-inf), "-inf");
    EXPECT_EQ(f(nan), "nan");
    EXPECT_EQ(f(-nan), "nan");  // no "-nan", whatever the sign bit
  }
}
