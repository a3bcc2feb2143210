#pragma once
// cos and sin without libm. libm's differ between libraries in the last bit,
// and a lattice must be bitwise the same on every machine, so the geometry
// (a disc's polygon, a rotated lattice) takes its angles from here: IEEE +,
// -, *, / and an exact reduction to |x| <= pi / 4 only.
#include <cstddef>

namespace latdem {

struct CosSin {
  double c, s;
};

/// cos x and sin x for |x| <= pi / 4: the Taylor series to x^16 and x^17,
/// by Horner's rule in x^2, within about 1 ulp (portable_trig.cpp).
CosSin cos_sin_near_zero(double x);

/// cos and sin of 2 pi k / n (n > 0): exact at every quarter turn.
CosSin cos_sin_of_turn_fraction(std::size_t k, std::size_t n);

/// cos and sin of an angle in degrees (finite): exact at every multiple of 90.
CosSin cos_sin_of_degrees(double degrees);

}  // namespace latdem
