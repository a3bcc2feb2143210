#pragma once
// One linear (constant-strain) triangle, the element of the paper's FEM
// reference (docs/model.md section 4: "linear triangles on the same grid").
//
// Shape functions N_a(X), a = 0, 1, 2, are linear in the reference position
// X, so their gradients grad N_a (1/m) are constant over the element and so is
// the strain. With the nodes X_a = (x_a, y_a) counter-clockwise and
// 2A = (x_1 - x_0)(y_2 - y_0) - (x_2 - x_0)(y_1 - y_0) > 0:
//   dN_a/dx = (y_b - y_c) / (2A),  dN_a/dy = (x_c - x_b) / (2A),
// with (a, b, c) a cyclic permutation of (0, 1, 2).
//
// Nodal displacements are ordered u_e = (u0x, u0y, u1x, u1y, u2x, u2y) (m),
// strains in Voigt form e = (exx, eyy, gxy) with engineering shear
// gxy = du_x/dy + du_y/dx (dimensionless), stresses s = (sxx, syy, sxy) (Pa),
// so that e . s is the energy density (J/m^3) without factors of 2.
#include <Eigen/Core>
#include <array>

#include "latdem/core/vec2.hpp"
#include "latdem/material/material.hpp"

namespace latdem::fem {

using StrainDisplacement = Eigen::Matrix<double, 3, 6>;  ///< B, 1/m
using ElementMatrix = Eigen::Matrix<double, 6, 6>;       ///< K_e, N/m
using ElementVector = Eigen::Matrix<double, 6, 1>;       ///< u_e (m) or f_e (N)

/// The 3x3 elasticity matrix in Voigt form (Pa),
///   D = [d11 d12 0; d12 d11 0; 0 0 d33],
/// from the plane-stress or plane-strain entries of latdem::elasticity_matrix.
Eigen::Matrix3d voigt_elasticity(const ElasticityMatrix2D& d);

struct LinearTriangle {
  std::array<Vec2, 3> shape_gradient{};  ///< grad N_a in the reference configuration, 1/m
  double area = 0.0;                     ///< reference area A, m^2

  /// From the reference positions of the three nodes, counter-clockwise.
  /// Throws std::invalid_argument for a clockwise or degenerate triangle
  /// (A <= 0), which would give a negative or infinite stiffness.
  static LinearTriangle from_nodes(Vec2 x0, Vec2 x1, Vec2 x2);

  /// B (3x6): e = B u_e. Row exx = dN_a/dx on u_ax; row eyy = dN_a/dy on
  /// u_ay; row gxy = dN_a/dy on u_ax and dN_a/dx on u_ay.
  [[nodiscard]] StrainDisplacement strain_displacement() const;

  /// K_e = A s B^T D B (N/m), the Hessian of the element's energy
  /// W = (A s / 2) e^T D e in the small-strain theory. s is the plate
  /// thickness (m), D in Pa.
  [[nodiscard]] ElementMatrix element_stiffness(const Eigen::Matrix3d& D, double thickness) const;
};

}  // namespace latdem::fem
