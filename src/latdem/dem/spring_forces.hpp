#pragma once
// The force pass: one loop over connection elements that adds each spring's
// equal and opposite pair of forces to its two particles (Eq. 3). The spring
// law and the kinematics are chosen once per pass, not per spring.
#include <span>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// Overwrites f with the sum of spring forces for displacements u (m -> N).
void compute_spring_forces(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                           std::span<Vec2> f);

/// Same, and returns the elastic energy stored in the springs, J.
double compute_spring_forces_and_energy(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                                        std::span<Vec2> f);

/// Elastic energy alone, J.
double elastic_energy(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u);

/// The force spring e exerts on its node i (the force on node j is its negative), N.
Vec2 spring_force_on_i(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u, std::size_t e);

}  // namespace latdem
