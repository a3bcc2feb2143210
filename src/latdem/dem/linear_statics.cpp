#include "latdem/dem/linear_statics.hpp"

#include "latdem/dem/sparse_cholesky.hpp"

#include <stdexcept>

namespace latdem {

Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const SpringArrays& s, std::size_t node_count) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(16 * s.size());
  const auto add = [&](int r, int c, double v) { entries.emplace_back(r, c, v); };
  for (std::size_t e = 0; e < s.size(); ++e) add_spring_stiffness(s, e, add);
  const auto dofs = static_cast<Eigen::Index>(2 * node_count);
  Eigen::SparseMatrix<double> K(dofs, dofs);
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const LatticeModel& model) {
  Eigen::SparseMatrix<double> K = assemble_small_strain_stiffness(model.springs, model.node_count());
  std::vector<Eigen::Triplet<double>> entries;
  const auto add = [&](int r, int c, double v) { entries.emplace_back(r, c, v); };
  if (!model.couplings.empty()) {
    entries.reserve(3 * 32 * model.couplings.size());
    for (std::size_t t = 0; t < model.couplings.size(); ++t)
      add_coupling_stiffness(model.springs, model.couplings, t, add);
    Eigen::SparseMatrix<double> KC(K.rows(), K.cols());
    KC.setFromTriplets(entries.begin(), entries.end());
    K += KC;
  }
  if (model.area.empty()) return K;
  entries.clear();
  entries.reserve(36 * model.area.size());
  for (std::size_t t = 0; t < model.area.size(); ++t) add_area_stiffness(model, t, add);
  Eigen::SparseMatrix<double> KA(K.rows(), K.cols());
  KA.setFromTriplets(entries.begin(), entries.end());
  return K + KA;
}

std::vector<Vec2> solve_linear_static(const LatticeModel& model, std::span<const PrescribedComponent> prescribed,
                                      std::span<const Vec2> external_force) {
  return solve_linear_static(assemble_small_strain_stiffness(model), prescribed, external_force);
}

std::vector<Vec2> solve_linear_static(const Eigen::SparseMatrix<double>& K,
                                      std::span<const PrescribedComponent> prescribed,
                                      std::span<const Vec2> external_force) {
  const auto n = static_cast<std::size_t>(K.rows() / 2);
  const auto dofs = static_cast<Eigen::Index>(2 * n);

  Eigen::VectorXd u_full = Eigen::VectorXd::Zero(dofs);
  std::vector<bool> fixed(2 * n, false);
  for (const auto& p : prescribed) {
    fixed[2 * p.node + p.component] = true;
    u_full[2 * p.node + p.component] = p.value;
  }
  std::vector<Eigen::Index> free_index(2 * n, -1);
  Eigen::Index n_free = 0;
  for (std::size_t d = 0; d < 2 * n; ++d)
    if (!fixed[d]) free_index[d] = n_free++;

  // Partition K = [K_ff K_fp; K_pf K_pp]: K_ff u_f = f_f - K_fp u_p.
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_free);
  for (std::size_t node = 0; node < n && !external_force.empty(); ++node) {
    if (free_index[2 * node] >= 0) rhs[free_index[2 * node]] += external_force[node].x;
    if (free_index[2 * node + 1] >= 0) rhs[free_index[2 * node + 1]] += external_force[node].y;
  }
  std::vector<Eigen::Triplet<double>> free_entries;
  for (Eigen::Index col = 0; col < K.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
      const Eigen::Index r = free_index[it.row()];
      const Eigen::Index c = free_index[it.col()];
      if (r < 0) continue;
      if (c >= 0) {
        free_entries.emplace_back(r, c, it.value());
      } else {
        rhs[r] -= it.value() * u_full[it.col()];
      }
    }
  }
  Eigen::SparseMatrix<double> K_ff(n_free, n_free);
  K_ff.setFromTriplets(free_entries.begin(), free_entries.end());
  Eigen::VectorXd u_free;
  try {
    u_free = SparseCholesky(K_ff).solve(rhs);
  } catch (const std::runtime_error&) {
    throw std::runtime_error("static stiffness is singular: constrain rigid motions");
  }
  if (!u_free.allFinite()) throw std::runtime_error("static stiffness is singular: constrain rigid motions");
  std::vector<Vec2> u(n);
  for (std::size_t node = 0; node < n; ++node) {
    for (int c = 0; c < 2; ++c) {
      const std::size_t d = 2 * node + c;
      const double value = free_index[d] >= 0 ? u_free[free_index[d]] : u_full[static_cast<Eigen::Index>(d)];
      (c == 0 ? u[node].x : u[node].y) = value;
    }
  }
  return u;
}

}  // namespace latdem
