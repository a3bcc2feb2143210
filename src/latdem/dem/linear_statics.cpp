#include "latdem/dem/linear_statics.hpp"

#include <Eigen/SparseCholesky>
#include <stdexcept>

namespace latdem {

Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const SpringArrays& s, std::size_t node_count) {
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(16 * s.size());
  for (std::size_t e = 0; e < s.size(); ++e) {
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
          for (int c = 0; c < 2; ++c) entries.emplace_back(2 * ends[a] + r, 2 * ends[b] + c, sign * k[r][c]);
      }
  }
  const auto dofs = static_cast<Eigen::Index>(2 * node_count);
  Eigen::SparseMatrix<double> K(dofs, dofs);
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const LatticeModel& model) {
  Eigen::SparseMatrix<double> K = assemble_small_strain_stiffness(model.springs, model.node_count());
  const TriangleCouplingTerms& couplings = model.couplings;
  if (!couplings.empty()) {
    // M_kl (b_k b_l^T + b_l b_k^T), with h_k = b_k . u = n_k . (u_j - u_i).
    const SpringArrays& s = model.springs;
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(3 * 32 * couplings.size());
    const auto add_pair = [&](SpringId e, SpringId g, double m) {
      const int ends_e[2] = {static_cast<int>(s.node_i[e]), static_cast<int>(s.node_j[e])};
      const int ends_g[2] = {static_cast<int>(s.node_i[g]), static_cast<int>(s.node_j[g])};
      const Vec2 ne = s.rest_direction[e], ng = s.rest_direction[g];
      const double be[2] = {ne.x, ne.y}, bg[2] = {ng.x, ng.y};
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const double sign = (a == 0 ? -1.0 : 1.0) * (b == 0 ? -1.0 : 1.0);
          for (int r = 0; r < 2; ++r)
            for (int q = 0; q < 2; ++q) {
              entries.emplace_back(2 * ends_e[a] + r, 2 * ends_g[b] + q, sign * m * be[r] * bg[q]);
              entries.emplace_back(2 * ends_g[b] + q, 2 * ends_e[a] + r, sign * m * be[r] * bg[q]);
            }
        }
    };
    for (std::size_t t = 0; t < couplings.size(); ++t) {
      for (std::size_t k = 0; k < 3; ++k) {
        add_pair(couplings.springs[3 * t + k], couplings.springs[3 * t + (k + 1) % 3], couplings.coupling[3 * t + k]);
      }
    }
    Eigen::SparseMatrix<double> KC(K.rows(), K.cols());
    KC.setFromTriplets(entries.begin(), entries.end());
    K += KC;
  }
  const TriangleAreaTerms& a = model.area;
  if (a.empty()) return K;
  // (C / A0) g g^T with g the stacked area gradients of the triangle's corners.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(36 * a.size());
  for (std::size_t t = 0; t < a.size(); ++t) {
    const NodeId n[3] = {a.nodes[3 * t], a.nodes[3 * t + 1], a.nodes[3 * t + 2]};
    double g[6];
    for (int k = 0; k < 3; ++k) {
      const Vec2 pb = model.reference_position[n[(k + 1) % 3]], pc = model.reference_position[n[(k + 2) % 3]];
      g[2 * k] = 0.5 * (pb.y - pc.y);
      g[2 * k + 1] = 0.5 * (pc.x - pb.x);
    }
    const double c = a.stiffness[t] / a.rest_area[t];
    for (int r = 0; r < 6; ++r)
      for (int q = 0; q < 6; ++q) entries.emplace_back(2 * n[r / 2] + r % 2, 2 * n[q / 2] + q % 2, c * g[r] * g[q]);
  }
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
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(K_ff);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("static stiffness is singular: constrain rigid motions");
  const Eigen::VectorXd u_free = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !u_free.allFinite() ||
      (solver.vectorD().array().abs() < 1e-12 * solver.vectorD().cwiseAbs().maxCoeff()).any()) {
    throw std::runtime_error("static stiffness is singular: constrain rigid motions");
  }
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
