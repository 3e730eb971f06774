// format_number: text that reads back to the very same number, and no longer than needed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

#include <animcurve/engine/number.hpp>

#include "shortest_text.hpp"

namespace animcurve {
namespace {

TEST(FormatNumber, WritesTheShortestDecimalThatReadsBack) {
  EXPECT_EQ(format_number(25.0), "25");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_number(-2.5), "-2.5");
  EXPECT_EQ(format_number(0.0), "0");
  EXPECT_EQ(format_number(-0.0), "-0");
  EXPECT_EQ(format_number(1e6), "1e+06");  // shorter than "1000000"
  EXPECT_EQ(format_number(123456.0), "123456");
  EXPECT_EQ(format_number(2.5e-7), "2.5e-07");
  EXPECT_EQ(format_number(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(format_number(std::numeric_limits<double>::max()), "1.7976931348623157e+308");
  EXPECT_EQ(format_number(std::numeric_limits<double>::denorm_min()), "5e-324");
  // Fewest characters, not fewest digits: a large integer in full when that is shorter.
  EXPECT_EQ(format_number(std::ldexp(1.0, 60)), "1152921504606846976");  // 2^60
}

TEST(FormatNumber, FloatsNeedOnlyTheirOwnDigits) {
  EXPECT_EQ(format_number(25.0f), "25");
  EXPECT_EQ(format_number(0.1f), "0.1");
  // The float nearest 25.000273 reads back from "25.000273"; as a double it needs 17 digits.
  const float f = std::strtof("25.000273", nullptr);
  EXPECT_EQ(format_number(f), "25.000273");
  EXPECT_EQ(format_number(static_cast<double>(f)), "25.000272750854492");
}

TEST(FormatNumber, NonFiniteValuesAreNamed) {
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_number(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(format_number(std::numeric_limits<double>::quiet_NaN()), "nan");
}

TEST(FormatNumber, RandomDoublesAndFloatsRoundTripBitForBit) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 100000; ++i) {
    double d;
    const std::uint64_t bits = rng();
    static_assert(sizeof d == sizeof bits);
    std::memcpy(&d, &bits, sizeof d);
    if (!std::isfinite(d)) continue;
    const std::string text = format_number(d);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), d) << text;
    EXPECT_EQ(text, test::shortest_text(d));
    float f;
    const auto fbits = static_cast<std::uint32_t>(bits >> 32);
    std::memcpy(&f, &fbits, sizeof f);
    if (!std::isfinite(f)) continue;
    const std::string ftext = format_number(f);
    EXPECT_EQ(std::strtof(ftext.c_str(), nullptr), f) << ftext;
    EXPECT_EQ(ftext, test::shortest_text(f));
  }
}

}  // namespace
}  // namespace animcurve
