#pragma once
// Force laws of one connection element as small value types, applied by the
// loops in dem/spring_forces.cpp. Keeping the law apart from the loop is what
// lets a new law (rupture, damping) be added without touching the integrator.
namespace latdem {

/// Linear spring F = K h, energy K h^2 / 2 (Eq. 4). h is the elongation
/// (normal law) or the tangential relative displacement (shear law), m.
struct LinearSpring {
  double stiffness;  ///< K, N/m
  [[nodiscard]] constexpr double force(double h) const { return stiffness * h; }
  [[nodiscard]] constexpr double energy(double h) const { return 0.5 * stiffness * h * h; }
};

}  // namespace latdem
