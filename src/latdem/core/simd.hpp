#pragma once
// Fixed-width vectors of doubles through GCC's vector extensions: each
// marked function (vector_versions.hpp) compiles them to its own ISA (one
// AVX-512 register, two AVX2, four SSE2). They let the hot loops work on
// the interleaved x, y of Vec2 arrays as they lie in memory, where the
// auto-vectoriser would split them into x and y with a shuffle per load and
// store, and the shuffles, not the arithmetic, would bound the loop.
#include <cstring>

#include "latdem/core/lanes.hpp"

namespace latdem::simd {

/// Four Vec2: x0 y0 x1 y1 x2 y2 x3 y3.
using v8 = double __attribute__((vector_size(64)));
using v4 = double __attribute__((vector_size(32)));
/// One Vec2's x and y.
using v2 = double __attribute__((vector_size(16)));
/// A lane mask: all ones (true) or zero.
using m8 = long long __attribute__((vector_size(64)));

[[gnu::always_inline]] inline v8 load(const double* p) {
  v8 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
[[gnu::always_inline]] inline v4 load4(const double* p) {
  v4 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
[[gnu::always_inline]] inline void store(double* p, v8 x) {
  std::memcpy(p, &x, sizeof x);
}
[[gnu::always_inline]] inline v2 load2(const double* p) {
  v2 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
[[gnu::always_inline]] inline void store2(double* p, v2 x) {
  std::memcpy(p, &x, sizeof x);
}

/// a0 a0 a1 a1 a2 a2 a3 a3: one value per Vec2, for both its components.
[[gnu::always_inline]] inline v8 pairs(v4 a) {
  return __builtin_shufflevector(a, a, 0, 0, 1, 1, 2, 2, 3, 3);
}
/// x0+y0 twice, x1+y1 twice, ...: the sum of each Vec2's components.
[[gnu::always_inline]] inline v8 pair_sums(v8 a) {
  return a + __builtin_shufflevector(a, a, 1, 0, 3, 2, 5, 4, 7, 6);
}
/// The even lanes of a, then those of b: a0 a2 a4 a6 b0 b2 b4 b6.
[[gnu::always_inline]] inline v8 evens(v8 a, v8 b) {
  return __builtin_shufflevector(a, b, 0, 2, 4, 6, 8, 10, 12, 14);
}
/// Lanes 0-3 (4-7) of a, each twice: the inverse of evens.
[[gnu::always_inline]] inline v8 low_pairs(v8 a) {
  return __builtin_shufflevector(a, a, 0, 0, 1, 1, 2, 2, 3, 3);
}
[[gnu::always_inline]] inline v8 high_pairs(v8 a) {
  return __builtin_shufflevector(a, a, 4, 4, 5, 5, 6, 6, 7, 7);
}
/// The last Vec2 of a, then the first three of b.
[[gnu::always_inline]] inline v8 shift_in(v8 a, v8 b) {
  return __builtin_shufflevector(a, b, 6, 7, 8, 9, 10, 11, 12, 13);
}
// Masks from sign bits and integer arithmetic, not from vector comparisons:
// GCC lowers comparisons early, for the baseline ISA, one lane at a time,
// even in the AVX-512 version of a function.
[[gnu::always_inline]] inline m8 bits(v8 x) {
  m8 b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}
/// All ones where x >= +0 (sign bit clear), zero where x < 0.
[[gnu::always_inline]] inline m8 nonnegative(v8 x) {
  return ~(bits(x) >> 63);
}
/// All ones where x is +0.0, zero where x > 0 (x >= +0).
/// In unsigned arithmetic: -0.0's bits less one wrap (to a clear sign, not
/// a zero lane), which in signed arithmetic would be an overflow.
[[gnu::always_inline]] inline m8 zero_lanes(v8 x) {
  using u8 = unsigned long long __attribute__((vector_size(64)));
  u8 u;
  std::memcpy(&u, &x, sizeof u);
  u -= 1;
  m8 below;
  std::memcpy(&below, &u, sizeof below);
  return below >> 63;
}
/// Whether any lane of a mask is set.
[[gnu::always_inline]] inline bool any(m8 m) {
  m |= __builtin_shufflevector(m, m, 4, 5, 6, 7, 0, 1, 2, 3);
  m |= __builtin_shufflevector(m, m, 2, 3, 0, 1, 6, 7, 4, 5);
  m |= __builtin_shufflevector(m, m, 1, 0, 3, 2, 5, 4, 7, 6);
  return m[0] != 0;
}
/// max(x, 0), exactly: (x + |x|) / 2.
[[gnu::always_inline]] inline v8 positive_part(v8 x) {
  const m8 b = bits(x) & ~(m8{1, 1, 1, 1, 1, 1, 1, 1} << 63);
  v8 magnitude;
  std::memcpy(&magnitude, &b, sizeof magnitude);
  return 0.5 * (x + magnitude);
}
/// Lane by lane; with -fno-math-errno the compiler makes it one vector sqrt.
[[gnu::always_inline]] inline v8 sqrt(v8 a) {
  v8 r;
  for (int k = 0; k < 8; ++k) r[k] = __builtin_sqrt(a[k]);
  return r;
}
[[gnu::always_inline]] inline v8 splat(double a) {
  return v8{a, a, a, a, a, a, a, a};
}
/// The Vec2 (x, y) four times.
[[gnu::always_inline]] inline v8 splat2(double x, double y) {
  return v8{x, y, x, y, x, y, x, y};
}

}  // namespace latdem::simd

namespace latdem::lanes {

/// The laws' primitives eight lanes at a time (lanes.hpp). at_least is the
/// sign bit of a - b, which is +0 exactly when a == b and never rounds to
/// zero otherwise: a >= b in every lane, without a vector comparison.
template <>
struct Lanes<simd::v8> {
  [[gnu::always_inline]] static simd::v8 positive_part(simd::v8 x) { return simd::positive_part(x); }
  [[gnu::always_inline]] static simd::m8 at_least(simd::v8 a, simd::v8 b) { return simd::nonnegative(a - b); }
};

}  // namespace latdem::lanes
