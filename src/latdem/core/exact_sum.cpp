#include "latdem/core/exact_sum.hpp"

#include <bit>
#include <cmath>

namespace latdem {

namespace {

// 128-bit integers (GCC's and Clang's): a 53-bit mantissa shifted within a digit.
__extension__ typedef unsigned __int128 u128;

/// Digits between carry passes: each term adds less than 2^32 to a digit's
/// magnitude, so 2^30 terms keep every digit below 2^62.
constexpr std::int64_t kTermsPerCarry = std::int64_t{1} << 30;
constexpr std::int64_t kDigitBase = std::int64_t{1} << 32;

}  // namespace

void ExactSum::add(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const auto exponent = static_cast<int>((bits >> 52) & 0x7ff);
  if (exponent == 0x7ff) {
    w_.non_finite += x;
    w_.has_non_finite = 1;
    return;
  }
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  if (exponent != 0) mantissa |= std::uint64_t{1} << 52;
  if (mantissa == 0) return;
  // |x| = mantissa * 2^(position - 1074): a subnormal's position is 0.
  const int position = exponent == 0 ? 0 : exponent - 1;
  const u128 shifted = static_cast<u128>(mantissa) << (position % 32);
  const int d = position / 32;
  const auto low = static_cast<std::int64_t>(static_cast<std::uint64_t>(shifted) & 0xffffffffu);
  const auto mid = static_cast<std::int64_t>(static_cast<std::uint64_t>(shifted >> 32) & 0xffffffffu);
  const auto high = static_cast<std::int64_t>(static_cast<std::uint64_t>(shifted >> 64));
  if ((bits >> 63) != 0) {
    w_.digit[d] -= low;
    w_.digit[d + 1] -= mid;
    w_.digit[d + 2] -= high;
  } else {
    w_.digit[d] += low;
    w_.digit[d + 1] += mid;
    w_.digit[d + 2] += high;
  }
  if (++w_.terms_since_carry == kTermsPerCarry) carry();
}

void ExactSum::add(const ExactSum& other) {
  ExactSum o = other;
  o.carry();
  carry();
  // Two digits below 2^32 each: the sum is below 2^33, two terms' worth.
  for (int d = 0; d < kDigits; ++d) w_.digit[d] += o.w_.digit[d];
  w_.terms_since_carry = 2;
  if (o.w_.has_non_finite != 0) {
    w_.non_finite += o.w_.non_finite;
    w_.has_non_finite = 1;
  }
}

void ExactSum::carry() {
  for (int d = 0; d + 1 < kDigits; ++d) {
    const std::int64_t c = w_.digit[d] >> 32;  // floor(digit / 2^32)
    w_.digit[d] -= c * kDigitBase;
    w_.digit[d + 1] += c;
  }
  w_.terms_since_carry = 0;
}

double ExactSum::rounded() const {
  if (w_.has_non_finite != 0) return w_.non_finite;
  ExactSum s = *this;
  s.carry();
  auto& digit = s.w_.digit;
  const bool negative = digit[kDigits - 1] < 0;
  if (negative) {
    for (auto& d : digit) d = -d;
    s.carry();
  }
  int top = kDigits - 1;
  while (top >= 0 && digit[top] == 0) --top;
  if (top < 0) return 0.0;
  // The top three digits as one 96-bit integer W, its lowest bit at 2^(32 base - 1074);
  // below them, whether anything is left (sticky).
  const int base = top - 2;
  const auto digit_at = [&](int d) -> std::uint64_t { return d >= 0 ? static_cast<std::uint64_t>(digit[d]) : 0; };
  const u128 W =
      (static_cast<u128>(digit_at(top)) << 64) | (static_cast<u128>(digit_at(top - 1)) << 32) | digit_at(top - 2);
  bool sticky = false;
  for (int d = 0; d < base; ++d) sticky = sticky || digit[d] != 0;
  const int length = 64 + static_cast<int>(std::bit_width(digit_at(top)));  // bits of W
  // The highest bit's position above 2^-1074; a double keeps 53 bits from
  // there down, and none below 2^-1074 (the subnormals).
  const int highest = 32 * base + length - 1;
  const int lowest_kept = highest - 52 > 0 ? highest - 52 : 0;
  const int shift = lowest_kept - 32 * base;  // >= 0: see the tests' subnormals
  u128 mantissa = W >> shift;
  if (shift > 0) {
    const u128 rest = W & ((static_cast<u128>(1) << shift) - 1);
    const u128 half = static_cast<u128>(1) << (shift - 1);
    if (rest > half || (rest == half && (sticky || (mantissa & 1) != 0))) ++mantissa;
  }
  // mantissa <= 2^53: exact as a double, and the scaling by a power of two
  // is exact (or overflows to infinity, as rounding to nearest does).
  const double magnitude = std::ldexp(static_cast<double>(static_cast<std::uint64_t>(mantissa)), lowest_kept - 1074);
  return negative ? -magnitude : magnitude;
}

}  // namespace latdem
