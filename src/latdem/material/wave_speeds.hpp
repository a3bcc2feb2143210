#pragma once
// The elastic wave speeds of the plate's material (docs/fracture.md, "Crack
// tracking"): the in-plane P and S waves of the plane-stress or plane-strain
// continuum, and the Rayleigh (surface) wave, the speed a mode I crack cannot
// exceed and against which measured crack speeds are read.
//
// Both plane models reach the same formulas through plane_stress_constants:
// rho c_P^2 = E'/(1 - nu'^2) = d11 and rho c_S^2 = E'/(2 (1 + nu')) = d33 of
// the elasticity matrix, which are E/(1 - nu^2), E/(2 (1 + nu)) in plane
// stress and E (1 - nu)/((1 + nu)(1 - 2 nu)), E/(2 (1 + nu)) in plane strain.
#include "latdem/material/material.hpp"

namespace latdem {

struct ElasticWaveSpeeds {
  double p = 0.0;         ///< c_P, in-plane dilatational wave, m/s
  double s = 0.0;         ///< c_S, shear wave, m/s
  double rayleigh = 0.0;  ///< c_R, surface wave, m/s
};

/// c_P, c_S and c_R of the material, from basic IEEE operations and sqrt
/// only (no libm transcendental), so bitwise the same on every machine.
/// Throws std::invalid_argument for E or rho not finite and positive, or
/// nu outside (-1, 0.5).
ElasticWaveSpeeds elastic_wave_speeds(const Material& material);

/// c_R / c_S for k^2 = (c_S / c_P)^2 in (0, 1): the root x = (c_R / c_S)^2 in
/// (0, 1) of the Rayleigh equation (2 - x)^2 = 4 sqrt(1 - k^2 x) sqrt(1 - x),
/// found by bisection on the Rayleigh cubic.
double rayleigh_speed_over_shear_speed(double shear_over_p_squared);

}  // namespace latdem
