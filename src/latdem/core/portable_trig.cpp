#include "latdem/core/portable_trig.hpp"

#include <array>
#include <cmath>

namespace latdem {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The Taylor series of cos and sin on |x| <= pi / 4, to x^16 and x^17. The
// first terms left out, x^18 / 18! and x^19 / 19!, are below 2.1e-18 and
// 8.1e-20 there, under a fiftieth of an ulp of the result; the coefficients
// 1 / k! are correctly rounded (k! is exact in a double up to 18!), so the
// sums are within about 1 ulp of cos and sin. An angle is first reduced
// exactly to the nearest quarter turn plus a remainder x, which leaves only
// the rounding of x itself and the exact quarter turns.

/// (-1)^j / (2j)! and (-1)^j / (2j + 1)!, j = 0 .. 8.
struct TaylorCoefficients {
  std::array<double, 9> cosine{}, sine{};
};
constexpr TaylorCoefficients kTaylor = [] {
  TaylorCoefficients t;
  double factorial = 1.0;  // (2j)!
  for (int j = 0; j < 9; ++j) {
    const double sign = j % 2 == 0 ? 1.0 : -1.0;
    t.cosine[static_cast<std::size_t>(j)] = sign / factorial;
    factorial *= static_cast<double>(2 * j + 1);
    t.sine[static_cast<std::size_t>(j)] = sign / factorial;
    factorial *= static_cast<double>(2 * j + 2);
  }
  return t;
}();

/// cos and sin of q quarter turns plus r.
CosSin turned_by_quarters(long long q, CosSin r) {
  switch (((q % 4) + 4) % 4) {
    case 0:
      return {r.c, r.s};
    case 1:
      return {-r.s, r.c};
    case 2:
      return {-r.c, -r.s};
    default:
      return {r.s, -r.c};
  }
}

}  // namespace

CosSin cos_sin_near_zero(double x) {
  const double x2 = x * x;
  double c = kTaylor.cosine[8], s = kTaylor.sine[8];
  for (std::size_t j = 8; j-- > 0;) {
    c = c * x2 + kTaylor.cosine[j];
    s = s * x2 + kTaylor.sine[j];
  }
  return {c, x * s};
}

CosSin cos_sin_of_turn_fraction(std::size_t k, std::size_t n) {
  // k / n = q / 4 + m / (4n) with q the nearest quarter turn, so the
  // remainder x = (pi / 2) m / n has |x| <= pi / 4.
  const std::size_t q = (8 * k + n) / (2 * n);  // round(4k / n), halves up
  const auto m = static_cast<double>(static_cast<long long>(4 * k) - static_cast<long long>(q * n));
  return turned_by_quarters(static_cast<long long>(q), cos_sin_near_zero(0.5 * kPi * m / static_cast<double>(n)));
}

CosSin cos_sin_of_degrees(double degrees) {
  // fmod is exact, q * 90 is, and so is the difference: the turn lies within
  // a factor 2 of 90 q when q != 0 (Sterbenz's lemma).
  const double turn = std::fmod(degrees, 360.0);
  const double q = std::nearbyint(turn / 90.0);
  const double rest = turn - 90.0 * q;  // in [-45, 45]
  return turned_by_quarters(static_cast<long long>(q), cos_sin_near_zero(rest * (kPi / 180.0)));
}

}  // namespace latdem
