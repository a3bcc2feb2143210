#pragma once
// Forces of the triangle area terms (TriangleAreaTerms): with A the
// triangle's area and g_a = dA/dx_a = (1/2) (y_b - y_c, x_c - x_b) for the
// counter-clockwise cycle (a, b, c), the term (1/2) C (A - A0)^2 / A0 pushes
// node a with f_a = -C (A - A0) / A0 g_a. Finite kinematics uses the current
// area and gradients (a rigid rotation keeps A and gives no force); small
// kinematics linearises: A - A0 = sum_a g_a(X) . u_a.
#include <span>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// f += the area-term forces; returns their energy (J) when want_energy.
/// Triangles with a broken edge spring (broken[e] != 0) are skipped.
double add_area_forces(const TriangleAreaTerms& area, const std::vector<Vec2>& reference_position,
                       Kinematics kinematics, std::span<const Vec2> u, std::span<Vec2> f,
                       std::span<const std::uint8_t> broken, bool want_energy);

/// The same over triangles [begin, end) only (the banded pass's building block).
double add_area_forces_range(const TriangleAreaTerms& area, const std::vector<Vec2>& reference_position,
                             Kinematics kinematics, std::span<const Vec2> u, std::span<Vec2> f,
                             std::span<const std::uint8_t> broken, std::size_t begin, std::size_t end,
                             bool want_energy);

}  // namespace latdem
