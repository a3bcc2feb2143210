#pragma once
// Rupture in terms of a fracture energy G_F (J/m^2) instead of a strength
// (docs/fracture.md, "Fracture energy"). A spring of stiffness K that breaks
// at the force R holds R^2 / (2 K) when it breaks, and the break takes that
// energy out of the elastic energy for good. Giving each spring the energy
// e that its share of a crack's faces is worth, G_F times that share, and
// so the capacity R = sqrt(2 K e), makes a crack dissipate G_F per unit area
// whatever the lattice spacing (a strength-based capacity sigma_0 A_eff
// dissipates sigma_0^2 A_eff^2 / (2 K) per spring, which goes to 0 with L).
//
// Which share depends on what a crack crosses:
// - lattice_rows (the hex lattice, at any angle): cracks run along the
//   lattice rows, and a crack along a row cuts the two inclined springs of
//   every node of the row, two springs per spacing L: e = G_F s L / 2.
//   A crack across the rows (a zigzag) cuts 2 / (sqrt(3) L / 2) springs
//   per unit length instead of 2 / L: it dissipates 2/sqrt(3) = 1.155 G_F.
// - isotropic (random and mesh lattices): a straight line of any direction
//   crosses spring e with probability l_e |sin theta| / A per unit length
//   and area A (Cauchy-Crofton), (2/pi) l_e / A averaged over directions.
//   With e_e = (pi/4) G_F s (2 a_e / l_e), a_e the spring's share of area
//   (a third of each triangle it borders; the shares sum to the area), the
//   mean over straight cracks is (2/pi)(pi/4) G_F s 2 sum(a_e) / A = G_F s
//   per unit length. A real crack picks its path, so this is an upper
//   bound of what it dissipates; the benchmarks measure how far below.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/hex_lattice.hpp"

namespace latdem {

enum class CrackCalibration { lattice_rows, isotropic };

/// The energy each spring takes with it when it breaks, J, for a fracture
/// energy G_F (J/m^2) and thickness s (m). `spacing` (m) is the lattice's L
/// (lattice_rows); `triangle_nodes` and `triangle_springs` (3 per triangle)
/// give each spring's area share (isotropic). Throws std::invalid_argument
/// for a G_F, thickness or spacing that is not finite and positive, or a
/// spring that borders no triangle (isotropic).
std::vector<double> spring_break_energies(CrackCalibration calibration, double fracture_energy, double thickness,
                                          double spacing, std::span<const Vec2> position,
                                          std::span<const NodeId> spring_i, std::span<const NodeId> spring_j,
                                          std::span<const NodeId> triangle_nodes,
                                          std::span<const SpringId> triangle_springs);

/// Each spring's dual edge d_e = 2 a_e / l_e, m: a_e a third of each
/// triangle it borders, l_e its length, so that sum(l_e d_e / 2) is the
/// area. On the hex lattice an interior spring's is L / sqrt(3), and s d_e
/// is the paper's A_eff = (sqrt(3)/3) L s (Eq. 27): the cross-section a
/// spring stands for on any triangulation. Throws std::invalid_argument for
/// a spring that borders no triangle.
std::vector<double> dual_edge_lengths(std::span<const Vec2> position, std::span<const NodeId> spring_i,
                                      std::span<const NodeId> spring_j, std::span<const NodeId> triangle_nodes,
                                      std::span<const SpringId> triangle_springs);

/// The force at which a linear spring of stiffness K holds the energy e:
/// R = sqrt(2 K e), N.
double capacity_for_break_energy(double stiffness, double energy);

}  // namespace latdem
