// FormatSignificant against the standard library's exact conversion.
#include "core/io/number_text.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <random>
#include <string>

namespace octoarm::io {
namespace {

std::string Standard(double value, int digits) {
  char text[64];
  return std::string(text, std::to_chars(text, text + sizeof text, value, std::chars_format::general, digits).ptr);
}

std::string Fast(double value, int digits) {
  char text[32];
  return std::string(text, FormatSignificant(value, digits, text));
}

TEST(FormatSignificant, WritesWhatToCharsWritesOverEveryMagnitude) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-40, 40);
  for (int digits : {1, 3, 6, 9, 12, 15}) {
    for (int i = 0; i < 200000; ++i) {
      const double value = mantissa(random) * std::pow(10.0, exponent(random));
      ASSERT_EQ(Fast(value, digits), Standard(value, digits)) << "value " << Standard(value, 17) << ", " << digits;
    }
  }
}

TEST(FormatSignificant, HandlesTiesPowersOfTenAndRoundingCarries) {
  for (double value : {0.0, -0.0, 1.0, 10.0, 1e8, 1e9, 1e-5, 1e-4, 0.5, 2.5, 0.125, 999999999.5, 9.9999999995,
                       0.000123456789, 123456789012.0, 1.5e-300, 5e-324, 1.7976931348623157e308, 0.1 + 0.2}) {
    for (int digits : {1, 2, 9, 15}) {
      EXPECT_EQ(Fast(value, digits), Standard(value, digits)) << Standard(value, 17) << ", " << digits;
      EXPECT_EQ(Fast(-value, digits), Standard(-value, digits)) << Standard(-value, 17) << ", " << digits;
    }
  }
}

TEST(FormatSignificant, ValuesOneUlpAroundDecimalHalvesMatch) {
  // 1.0000000005 and its neighbours: the exact binary value decides the rounding.
  for (double base : {1.0000000005, 0.12345678950, 4.5e-7, 2.0000000005e10}) {
    double value = base;
    for (int i = 0; i < 40; ++i) value = std::nextafter(value, 0.0);
    for (int i = 0; i < 80; ++i, value = std::nextafter(value, 1e300)) {
      ASSERT_EQ(Fast(value, 9), Standard(value, 9)) << Standard(value, 17);
    }
  }
}

}  // namespace
}  // namespace octoarm::io
