#pragma once
// The arithmetic the connection elements' laws are written in
// (springs/spring_laws.hpp, fracture/tensile_rupture.hpp), for one spring
// (double, here) and for eight lanes at once (simd::v8, whose Lanes are in
// core/simd.hpp, so that files without vectors never see a vector type): a
// law is a function template over the number type, and every pass
// instantiates the same template, as HOOMD-blue's bond evaluators serve its
// CPU and GPU loops. Each primitive is exact in both types (no rounding a
// lane could do differently), so a law gives the same bits one spring at a
// time and eight at a time by construction; NaN aside, where a comparison
// and a sign bit may differ, and the run is lost anyway.
#include <cmath>

namespace latdem::lanes {

/// The primitives of one number type.
template <class T>
struct Lanes;

template <>
struct Lanes<double> {
  static double positive_part(double x) { return 0.5 * (x + std::fabs(x)); }
  static bool at_least(double a, double b) { return a >= b; }
};

/// max(x, 0), exactly: (x + |x|) / 2 (+0 for any x <= 0).
template <class T>
[[gnu::always_inline]] inline T positive_part(T x) {
  return Lanes<T>::positive_part(x);
}

/// Whether a >= b: a bool for one spring, a lane mask for eight.
template <class T>
[[gnu::always_inline]] inline auto at_least(T a, T b) {
  return Lanes<T>::at_least(a, b);
}

}  // namespace latdem::lanes
