#pragma once
// The linear (constant-strain) triangle written in its three edges'
// elongations: a law that is right on any triangulation, for any triangle
// shape and any Poisson's ratio (docs/theory.md, "Triangle springs").
//
// A triangle's uniform small strain eps is fixed by its edges' strains
// e_k = h_k / L_k = n_k . eps . n_k (three independent linear functionals for
// a triangle of non-zero area): in Voigt form e = T eps with the row
// T_k = (n_kx^2, n_ky^2, n_kx n_ky) against (eps_xx, eps_yy, gamma_xy). Its
// energy (1/2) A s eps^T D eps is therefore
//   W = (1/2) h^T M h,   M = Lambda^-1 T^-T (A s D) T^-1 Lambda^-1,
// Lambda = diag(L_k): a spring K = M_kk on each edge and a coupling
// M_kl h_k h_l between each pair of edges. Forces from an energy of the
// edge elongations act along the edges: the law is central, conserves linear
// and angular momentum and, with h_k = |x_j - x_i| - L_k, is rotation
// invariant under finite kinematics. On an equilateral triangle at nu = 1/3
// the couplings vanish and K = K1 / 2 per bordering triangle.
#include <array>

#include "latdem/core/vec2.hpp"
#include "latdem/material/material.hpp"

namespace latdem {

/// M of one triangle; edge k runs from corner k to corner (k + 1) % 3.
struct TriangleEdgeStiffness {
  std::array<double, 3> spring{};    ///< M_kk, N/m: edge k's own spring
  std::array<double, 3> coupling{};  ///< M_01, M_12, M_20, N/m: coupling c couples edges c and (c + 1) % 3
};

/// The edge stiffness of the linear triangle (p0, p1, p2) (either
/// orientation, non-zero area) of the material (plane stress, or plane strain
/// through plane_stress_constants).
TriangleEdgeStiffness triangle_edge_stiffness(Vec2 p0, Vec2 p1, Vec2 p2, const Material& material);

/// The triangle's strain from its edges' elongations, (eps_xx, eps_yy,
/// gamma_xy) = B h with B = T^-1 Lambda^-1 (row-major, 1/m), for edges along
/// the unit vectors n_k (either sense) of rest lengths L_k, m.
std::array<double, 9> strain_of_edge_elongations(const std::array<Vec2, 3>& n, const std::array<double, 3>& L);

}  // namespace latdem
