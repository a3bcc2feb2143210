#pragma once
// The kinetic energy of a band of particles: the term of the global sum
// (core/exact_sum.hpp) that the damping power needs every damped step.
#include <cstddef>
#include <span>

#include "latdem/core/vec2.hpp"

namespace latdem {

/// Twice the kinetic energy of particles [begin, end), sum of m (f_x v_x^2 +
/// f_y v_y^2) with f the free components (1 free, 0 prescribed by a wall),
/// J. The order is fixed, the same on every ISA: eight lanes (the x and y of
/// four particles at a time, simd.hpp) each summed in particle order, the
/// lanes added pairwise, then the particles past the last four one by one.
double twice_kinetic_energy(std::span<const double> mass, std::span<const Vec2> v, std::span<const Vec2> free,
                            std::size_t begin, std::size_t end);

}  // namespace latdem
