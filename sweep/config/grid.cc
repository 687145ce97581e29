#include "sweep/config/grid.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

namespace atlas {
namespace {

using Wide = __int128;  // GCC and Clang on every 64-bit target the project builds on

// digits · 10^exponent, exactly.
struct Decimal {
  Wide digits;
  int exponent;
};

// The shortest decimal that reads back as v > 0: what the config says.
Decimal ShortestDecimal(double v) {
  char text[64];
  char* end = std::to_chars(text, text + sizeof text - 1, v, std::chars_format::scientific).ptr;
  *end = '\0';
  const char* e = std::strchr(text, 'e');  // d.ddde±x
  Decimal d{0, std::atoi(e + 1)};
  bool after_point = false;
  for (const char* p = text; p < e; ++p) {
    if (*p == '.') {
      after_point = true;
    } else {
      d.digits = d.digits * 10 + (*p - '0');
      if (after_point) --d.exponent;
    }
  }
  return d;
}

// v·10^times, or false past 2¹⁰⁰ (so that a·lo + b·hi with a, b ≤ 2²⁰ fits).
bool TimesPowerOfTen(Wide* v, int times) {
  constexpr Wide kLimit = Wide(1) << 100;
  for (int t = 0; t < times; ++t) {
    if (*v > kLimit / 10) return false;
    *v *= 10;
  }
  return true;
}

// (a·lo + b·hi)/m, 0 < lo ≤ hi, from the decimals of lo and hi: the exact
// numerator, then its quotient by m written out in decimal and read once by
// from_chars (correctly rounded). A quotient with no end is cut after 60
// significant digits (relative error < 10⁻⁵⁹) with a sticky 1 after them, so
// a cut never lands on a halfway point between doubles. Nor can it cross one:
// the quotient is N/(m·10^s), a halfway point below 2⁵³ is P/2^G (P < 2⁵⁴),
// so unless they are equal they differ by at least 1/(m·10^s·2⁵⁴) relatively,
// > 10⁻⁴⁸ for m < 2²⁰ and s ≤ 25 decimal places. Outside those bounds: none.
std::optional<double> DecimalCentre(double lo, double hi, long a, long b, long m) {
  Decimal l = ShortestDecimal(lo), h = ShortestDecimal(hi);
  const int exponent = std::min(l.exponent, h.exponent);
  if (exponent < -25 || !(hi < 0x1p52) || !TimesPowerOfTen(&l.digits, l.exponent - exponent) ||
      !TimesPowerOfTen(&h.digits, h.exponent - exponent)) {
    return std::nullopt;
  }
  const Wide numerator = Wide(a) * l.digits + Wide(b) * h.digits;  // < 2·2²⁰·2¹⁰⁰
  // Built in a fixed buffer (GCC 12 warns falsely, -Wrestrict, on string
  // appends): ≤ 39 integer digits, ≤ 60 significant ones after ≤ 7 zeros
  // (the quotient is ≥ 1/m), the sticky digit, 'e' and the exponent.
  char text[160];
  int length = 0;
  char integer[48];
  int integer_digits = 0;
  for (Wide q = numerator / m; q != 0; q /= 10) integer[integer_digits++] = char('0' + int(q % 10));
  while (integer_digits > 0) text[length++] = integer[--integer_digits];
  Wide remainder = numerator % m;
  int significant = length, places = 0;
  while (remainder != 0 && significant < 60) {
    remainder *= 10;
    const int digit = static_cast<int>(remainder / m);
    remainder %= m;
    text[length++] = char('0' + digit);
    ++places;
    if (significant > 0 || digit != 0) ++significant;
  }
  if (remainder != 0) {
    text[length++] = '1';
    ++places;
  }
  if (length == 0) text[length++] = '0';
  length += std::snprintf(text + length, sizeof text - length, "e%d", exponent - places);
  double centre = 0;
  std::from_chars(text, text + length, centre);
  return centre;
}

// The same from the doubles themselves, for ends too far apart for the
// decimal route: the numerator as a double-double (TwoProduct by fma,
// TwoSum), one division with its exact remainder, rounded once (to the
// nearest double but in near-halfway cases).
double RoundedCentre(double lo, double hi, double a, double b, double m) {
  const double p1 = a * lo, e1 = std::fma(a, lo, -p1);
  const double p2 = b * hi, e2 = std::fma(b, hi, -p2);
  const double sum = p1 + p2, virtual_b = sum - p1;
  const double tail = (p1 - (sum - virtual_b)) + (p2 - virtual_b) + e1 + e2;
  const double q = sum / m;
  return q + (std::fma(-q, m, sum) + tail) / m;
}

}  // namespace

double GridCentre(const std::array<double, 2>& range, int n, int k) {
  // c_k = (a·lo + b·hi)/m.
  const long a = n == 1 ? 1 : n - 1 - k, b = n == 1 ? 1 : k, m = n == 1 ? 2 : n - 1;
  if (a == 0) return range[1];
  if (b == 0) return range[0];
  if (const std::optional<double> c = DecimalCentre(range[0], range[1], a, b, m)) return *c;
  return RoundedCentre(range[0], range[1], static_cast<double>(a), static_cast<double>(b),
                       static_cast<double>(m));
}

}  // namespace atlas
