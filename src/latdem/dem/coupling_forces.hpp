#pragma once
// Forces of the edge couplings of the triangle_springs law
// (TriangleCouplingTerms, triangle_springs.hpp): a triangle's energy
// M_01 h0 h1 + M_12 h1 h2 + M_20 h2 h0 in its edges' elongations h gives
// edge k the axial force N_k = sum_{l != k} M_kl h_l, applied along the edge
// like a spring's (along n0 in small kinematics, along the current line in
// finite). The edges' own springs M_kk are in the spring pass.
#include <span>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// f += the coupling forces of triangles [begin, end); returns their energy
/// (J) when want_energy. Triangles with a broken edge (broken[e] != 0) are
/// skipped.
double add_coupling_forces_range(const TriangleCouplingTerms& couplings, const SpringArrays& springs,
                                 Kinematics kinematics, std::span<const Vec2> u, std::span<Vec2> f,
                                 std::span<const std::uint8_t> broken, std::size_t begin, std::size_t end,
                                 bool want_energy);

}  // namespace latdem
