#include "core/io/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace octoarm::io {
namespace {

// Powers of ten that doubles hold exactly.
constexpr double kExactPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                   1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr int kMaxExactPower = 22;

constexpr std::uint64_t kIntegerPowers[] = {
    1,         10,         100,         1000,         10000,         100000,         1000000,         10000000,
    100000000, 1000000000, 10000000000, 100000000000, 1000000000000, 10000000000000, 100000000000000, 1000000000000000};

std::uint64_t PowerOfTen(int k) { return kIntegerPowers[k]; }

char* Fallback(double value, int digits, char* out) {
  return std::to_chars(out, out + 32, value, std::chars_format::general, digits).ptr;
}

}  // namespace

char* FormatSignificant(double value, int digits, char* out) {
  if (value == 0.0 || digits < 1 || digits > 15) return Fallback(value, digits, out);
  const double magnitude = std::fabs(value);
  // floor(log10(magnitude)) or one less: floor(log10(2^(e - 1))) from the
  // binary exponent (78913 / 2^18 = log10(2) to 7 digits); corrected below.
  int binary_exponent = 0;
  std::frexp(magnitude, &binary_exponent);
  int exponent = ((binary_exponent - 1) * 78913) >> 18;
  // magnitude * 10^(digits - 1 - exponent) in [10^(digits-1), 10^digits),
  // with a single rounding: a product or quotient by an exact power.
  auto scale = [&](int e) {
    const int k = digits - 1 - e;
    if (k > kMaxExactPower || -k > kMaxExactPower) return -1.0;
    return k >= 0 ? magnitude * kExactPowers[k] : magnitude / kExactPowers[-k];
  };
  const double low = static_cast<double>(PowerOfTen(digits - 1)), high = low * 10;
  double scaled = scale(exponent);
  if (scaled < 0) return Fallback(value, digits, out);
  if (scaled >= high) scaled = scale(++exponent);  // log10 rounded up below a power of ten
  if (scaled < low) scaled = scale(--exponent);
  if (scaled < low || scaled >= high) return Fallback(value, digits, out);
  // The exact value rounds to the same integer unless it lies within the
  // product's rounding error of a half: then the exact conversion decides.
  const double floor = std::floor(scaled);
  const double fraction = scaled - floor;
  if (std::fabs(fraction - 0.5) <= high * 1e-15) return Fallback(value, digits, out);
  std::uint64_t mantissa = static_cast<std::uint64_t>(floor) + (fraction > 0.5 ? 1 : 0);
  if (mantissa == PowerOfTen(digits)) {  // rounded up to the next power of ten
    mantissa /= 10;
    ++exponent;
  }
  char text[16];
  for (int i = digits - 1; i >= 0; --i) {
    text[i] = static_cast<char>('0' + mantissa % 10);
    mantissa /= 10;
  }
  int length = digits;
  while (length > 1 && text[length - 1] == '0') --length;  // %g drops trailing zeros.

  char* p = out;
  if (value < 0) *p++ = '-';
  if (exponent < -4 || exponent >= digits) {  // d[.ddd]e+XX
    *p++ = text[0];
    if (length > 1) {
      *p++ = '.';
      std::memcpy(p, text + 1, length - 1);
      p += length - 1;
    }
    *p++ = 'e';
    *p++ = exponent < 0 ? '-' : '+';
    const int e = std::abs(exponent);
    if (e >= 100) *p++ = static_cast<char>('0' + e / 100);
    *p++ = static_cast<char>('0' + e / 10 % 10);
    *p++ = static_cast<char>('0' + e % 10);
  } else if (exponent >= 0) {  // ddd[.ddd]
    const int whole = exponent + 1;
    for (int i = 0; i < whole; ++i) *p++ = i < length ? text[i] : '0';
    if (length > whole) {
      *p++ = '.';
      std::memcpy(p, text + whole, length - whole);
      p += length - whole;
    }
  } else {  // 0.000ddd
    *p++ = '0';
    *p++ = '.';
    for (int i = 0; i < -exponent - 1; ++i) *p++ = '0';
    std::memcpy(p, text, length);
    p += length;
  }
  return p;
}

}  // namespace octoarm::io
