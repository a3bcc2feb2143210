#pragma once
// Static equilibrium of the small-displacement lattice, K u = f, solved
// directly (Eigen's sparse LDL^T). The reference for effective-modulus tests
// and for checking long-time dynamic solutions.
#include <Eigen/SparseCore>
#include <span>
#include <vector>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// Global stiffness (2 dof per node, x then y) of the small-kinematics springs, N/m.
Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const SpringArrays& springs, std::size_t node_count);
/// Same with the model's triangle area terms added.
Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const LatticeModel& model);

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
