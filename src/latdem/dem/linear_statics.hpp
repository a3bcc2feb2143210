#pragma once
// Static equilibrium of the small-displacement lattice, K u = f, solved
// directly (CHOLMOD's sparse Cholesky: sparse_cholesky.hpp). The reference for effective-modulus tests
// and for checking long-time dynamic solutions.
#include <Eigen/SparseCore>
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

// The terms of the small-kinematics stiffness, each as entries add(row, col,
// N/m) of K with dof 2 n + c (c = 0: x, 1: y): what the assembly sums and what
// a break takes out of it (static_equilibrium.cpp).

/// Spring e's: K n n^T + K_s t t^T on its two ends, with signs.
template <class Add>
void add_spring_stiffness(const SpringArrays& s, std::size_t e, Add&& add) {
  const Vec2 n = s.rest_direction[e];
  const Vec2 t = perpendicular(n);
  const double kn = s.stiffness_normal[e];
  const double ks = s.has_shear() ? s.stiffness_shear[e] : 0.0;
  const double k[2][2] = {{kn * n.x * n.x + ks * t.x * t.x, kn * n.x * n.y + ks * t.x * t.y},
                          {kn * n.y * n.x + ks * t.y * t.x, kn * n.y * n.y + ks * t.y * t.y}};
  const int ends[2] = {static_cast<int>(s.node_i[e]), static_cast<int>(s.node_j[e])};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double sign = a == b ? 1.0 : -1.0;
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) add(2 * ends[a] + r, 2 * ends[b] + c, sign * k[r][c]);
    }
}

/// Pair k of triangle t's edge couplings (its edges k and k + 1 mod 3),
/// times `factor`: factor M_kl (b_k b_l^T + b_l b_k^T), with
/// h_k = b_k . u = n_k . (u_j - u_i).
template <class Add>
void add_coupling_pair_stiffness(const SpringArrays& s, const TriangleCouplingTerms& couplings, std::size_t t,
                                 std::size_t k, double factor, Add&& add) {
  const SpringId e = couplings.springs[3 * t + k], g = couplings.springs[3 * t + (k + 1) % 3];
  const double m = factor * couplings.coupling[3 * t + k];
  const int ends_e[2] = {static_cast<int>(s.node_i[e]), static_cast<int>(s.node_j[e])};
  const int ends_g[2] = {static_cast<int>(s.node_i[g]), static_cast<int>(s.node_j[g])};
  const Vec2 ne = s.rest_direction[e], ng = s.rest_direction[g];
  const double be[2] = {ne.x, ne.y}, bg[2] = {ng.x, ng.y};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double sign = (a == 0 ? -1.0 : 1.0) * (b == 0 ? -1.0 : 1.0);
      for (int r = 0; r < 2; ++r)
        for (int q = 0; q < 2; ++q) {
          add(2 * ends_e[a] + r, 2 * ends_g[b] + q, sign * m * be[r] * bg[q]);
          add(2 * ends_g[b] + q, 2 * ends_e[a] + r, sign * m * be[r] * bg[q]);
        }
    }
}

/// Triangle t's edge couplings, its three pairs.
template <class Add>
void add_coupling_stiffness(const SpringArrays& s, const TriangleCouplingTerms& couplings, std::size_t t, Add&& add) {
  for (std::size_t k = 0; k < 3; ++k) add_coupling_pair_stiffness(s, couplings, t, k, 1.0, add);
}

/// Triangle t's area term: (C / A0) g g^T, g the stacked area gradients of its corners.
template <class Add>
void add_area_stiffness(const LatticeModel& model, std::size_t t, Add&& add) {
  const TriangleAreaTerms& a = model.area;
  const NodeId n[3] = {a.nodes[3 * t], a.nodes[3 * t + 1], a.nodes[3 * t + 2]};
  double g[6];
  for (int k = 0; k < 3; ++k) {
    const Vec2 pb = model.reference_position[n[(k + 1) % 3]], pc = model.reference_position[n[(k + 2) % 3]];
    g[2 * k] = 0.5 * (pb.y - pc.y);
    g[2 * k + 1] = 0.5 * (pc.x - pb.x);
  }
  const double c = a.stiffness[t] / a.rest_area[t];
  for (int r = 0; r < 6; ++r)
    for (int q = 0; q < 6; ++q)
      add(static_cast<int>(2 * n[r / 2] + r % 2), static_cast<int>(2 * n[q / 2] + q % 2), c * g[r] * g[q]);
}

/// The stiffness's pattern, values zero: the 2 x 2 block of every particle
/// with itself and with each particle a spring joins it to, which holds every
/// term above (a triangle's edges are springs). Compressed, rows in order.
Eigen::SparseMatrix<double> small_strain_stiffness_pattern(const SpringArrays& springs, std::size_t node_count);
/// Global stiffness (2 dof per node, x then y) of the small-kinematics springs, N/m.
Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const SpringArrays& springs, std::size_t node_count);
/// Same with the model's triangle couplings and area terms added. Springs
/// flagged `broken` (one flag a spring; empty: none) carry nothing, nor do
/// the couplings and area terms of the triangles they border; their entries
/// stay in the pattern, at zero.
Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const LatticeModel& model,
                                                            std::span<const std::uint8_t> broken = {});

/// The secant stiffness of softening triangle springs (triangle_damage.hpp)
/// at tension scales s, in tension and compression alike: each spring's
/// s_e^2 K, each coupling pair's s_k s_l M_kl (the congruent scaling S M S),
/// a scale of 0 a broken spring whose triangles keep their other pair.
/// The terms of the springs and couplings only (the law has no area terms).
Eigen::SparseMatrix<double> assemble_secant_stiffness(const LatticeModel& model, std::span<const double> tension_scale);

struct PrescribedComponent {
  NodeId node;
  int component;  ///< 0 = x, 1 = y
  double value;   ///< m
};

/// Displacements that balance the external forces with the given components
/// prescribed. Throws std::runtime_error if the constraints leave a rigid
/// motion free (singular stiffness).
std::vector<Vec2> solve_linear_static(const LatticeModel& model, std::span<const PrescribedComponent> prescribed,
                                      std::span<const Vec2> external_force);
/// The same for a given stiffness of 2 dof per node (x then y), N/m: the
/// FEM reference's (latdem_fem), say.
std::vector<Vec2> solve_linear_static(const Eigen::SparseMatrix<double>& stiffness,
                                      std::span<const PrescribedComponent> prescribed,
                                      std::span<const Vec2> external_force);

}  // namespace latdem
