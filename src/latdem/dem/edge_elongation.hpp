#pragma once
// A spring's elongation and the direction its axial force acts along, as
// every pass on a triangle's edges measures them (coupling_forces.cpp,
// damaged_triangle_forces.cpp): along its rest direction n0 in small
// kinematics, along the current line in finite.
#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// Spring e's elongation for the end difference du = u_j - u_i, m, and in
/// `direction` the unit vector from its node i toward node j.
template <Kinematics kKinematics>
inline double edge_elongation(const SpringArrays& s, SpringId e, Vec2 du, Vec2& direction) {
  const Vec2 n0 = s.rest_direction[e];
  if constexpr (kKinematics == Kinematics::small) {
    direction = n0;
    return dot(n0, du);
  } else {
    const double L = s.rest_length[e];
    const Vec2 d = L * n0 + du;
    const double len = norm(d);
    direction = (1.0 / len) * d;
    return len - L;
  }
}

}  // namespace latdem
