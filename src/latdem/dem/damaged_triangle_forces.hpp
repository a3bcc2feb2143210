#pragma once
// The force passes of softening triangle springs (triangle_damage.hpp):
// each edge's spring a^2 K h and each triangle's couplings in the scaled
// elongations g = a h, a the edge's tension scale in tension and 1 in
// compression, and what a change of the law since the last step takes out
// of velocity Verlet's balance, (1/2) h_0^T (M_0 - M_1) h_1 (M_0 the last
// step's, at its scales and its edges' signs), the part each term holds:
// the damage's dissipation, and on damaged edges whose sign changed the
// trapezoid's share of a crack closing or opening (O(dt^2), of either sign).
// The reference pass's building blocks (lattice_forces.cpp), band by band
// like the brittle ones.
#include <span>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// f += the forces of springs [begin, end) that fall in `part`
/// (add_spring_forces_range); returns their energy when want_energy, and
/// adds their dissipation to rupture.softening_dissipation.
double add_damaged_spring_forces_range(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                                       std::span<Vec2> f, RuptureState& rupture, std::size_t begin, std::size_t end,
                                       NodeId node_limit, BandPart part, bool want_energy);

/// f += the coupling forces of triangles [begin, end); returns their energy
/// when want_energy, and adds their dissipation to rupture.softening_dissipation.
double add_damaged_coupling_forces_range(const TriangleCouplingTerms& couplings, const SpringArrays& springs,
                                         Kinematics kinematics, std::span<const Vec2> u, std::span<Vec2> f,
                                         RuptureState& rupture, std::size_t begin, std::size_t end, bool want_energy);

}  // namespace latdem
