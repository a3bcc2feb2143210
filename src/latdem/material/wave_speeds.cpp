#include "latdem/material/wave_speeds.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace latdem {

double rayleigh_speed_over_shear_speed(double k2) {
  if (!(k2 > 0.0 && k2 < 1.0)) {
    throw std::invalid_argument("(c_S / c_P)^2 must lie in (0, 1), got " + std::to_string(k2));
  }
  // Squaring the Rayleigh equation and dividing out its trivial root x = 0
  // leaves the Rayleigh cubic x^3 - 8 x^2 + (24 - 16 k^2) x - 16 (1 - k^2).
  // Its roots in (0, 1) are roots of the equation itself (squaring can only
  // add roots of (2 - x)^2 = -4 sqrt(..) sqrt(..), whose sides have opposite
  // signs there), and the Rayleigh wave is unique: the cubic, -16 (1 - k^2)
  // at 0 and 1 at 1, changes sign once in (0, 1). Bisection with Horner's
  // rule is additions, multiplications and comparisons only: the same bits
  // wherever IEEE doubles are (the engine compiles without contraction).
  const double c1 = 24.0 - 16.0 * k2;
  const double c0 = -16.0 * (1.0 - k2);
  const auto cubic = [&](double x) { return ((x - 8.0) * x + c1) * x + c0; };
  double below = 0.0, above = 1.0;  // cubic(below) < 0 <= cubic(above)
  for (;;) {
    const double mid = 0.5 * (below + above);
    if (!(mid > below && mid < above)) break;  // adjacent doubles: done
    (cubic(mid) < 0.0 ? below : above) = mid;
  }
  return std::sqrt(above);
}

ElasticWaveSpeeds elastic_wave_speeds(const Material& material) {
  const double E = material.youngs_modulus, nu = material.poisson_ratio, rho = material.density;
  if (!(std::isfinite(E) && E > 0.0) || !(std::isfinite(rho) && rho > 0.0) || !(nu > -1.0 && nu < 0.5)) {
    throw std::invalid_argument("wave speeds need E > 0, rho > 0 and -1 < nu < 0.5, got E = " + std::to_string(E) +
                                ", rho = " + std::to_string(rho) + ", nu = " + std::to_string(nu));
  }
  // d11 = rho c_P^2 and d33 = rho c_S^2 in either plane model (header).
  const ElasticityMatrix2D d = elasticity_matrix(material);
  ElasticWaveSpeeds c;
  c.p = std::sqrt(d.d11 / rho);
  c.s = std::sqrt(d.d33 / rho);
  c.rayleigh = c.s * rayleigh_speed_over_shear_speed(d.d33 / d.d11);
  return c;
}

}  // namespace latdem
