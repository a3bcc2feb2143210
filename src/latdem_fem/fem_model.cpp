#include "latdem_fem/fem_model.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

#include "latdem/core/exact_sum.hpp"

namespace latdem::fem {

LinearTriangleModel LinearTriangleModel::setup(const Triangulation& lattice, const Material& material,
                                               Kinematics kinematics) {
  if (!(material.thickness > 0.0)) throw std::invalid_argument("FEM model needs a positive plate thickness");
  LinearTriangleModel model;
  model.node_count_ = lattice.node_count();
  model.d_ = elasticity_matrix(material);
  model.thickness_ = material.thickness;
  model.density_ = material.density;
  model.kinematics_ = kinematics;
  const std::size_t n_elements = lattice.triangle_count();
  model.element_nodes_.resize(n_elements);
  model.elements_.resize(n_elements);
  for (std::size_t e = 0; e < n_elements; ++e) {
    const NodeId* v = &lattice.triangle_nodes[3 * e];
    model.element_nodes_[e] = {v[0], v[1], v[2]};
    model.elements_[e] =
        LinearTriangle::from_nodes(lattice.position[v[0]], lattice.position[v[1]], lattice.position[v[2]]);
  }
  return model;
}

// One element's forces and energy; the kinematics is chosen once per pass.
// Its displacement gradient H = grad u = sum_a u_a (x) grad N_a is constant,
// and everything else follows from it in scalars. Returns its term of the
// energy sum, V e.s (small) or V E:S (finite), twice its energy; `subtract(n, x, y)`
// takes x, y off node n's force.
template <Kinematics K, class Subtract>
double LinearTriangleModel::element(std::size_t e, std::span<const Vec2> u, Subtract subtract) const {
  const double d11 = d_.d11, d12 = d_.d12, d33 = d_.d33;
  const auto& nodes = element_nodes_[e];
  const auto& g = elements_[e].shape_gradient;
  double hxx = 0.0, hxy = 0.0, hyx = 0.0, hyy = 0.0;  // H_ij = du_i / dX_j
  for (std::size_t a = 0; a < 3; ++a) {
    const Vec2 ua = u[nodes[a]];
    hxx += ua.x * g[a].x;
    hxy += ua.x * g[a].y;
    hyx += ua.y * g[a].x;
    hyy += ua.y * g[a].y;
  }
  // Strain in Voigt form (e11, e22, 2 e12). Green's strain is written in H,
  // E = (H + H^T + H^T H) / 2, not as (F^T F - I) / 2, which would lose
  // the small strains to cancellation against I.
  double e11 = hxx, e22 = hyy, g12 = hxy + hyx;
  if constexpr (K == Kinematics::finite) {
    e11 += 0.5 * (hxx * hxx + hyx * hyx);
    e22 += 0.5 * (hxy * hxy + hyy * hyy);
    g12 += hxx * hxy + hyx * hyy;
  }
  const double s11 = d11 * e11 + d12 * e22;
  const double s22 = d12 * e11 + d11 * e22;
  const double s12 = d33 * g12;
  const double volume = elements_[e].area * thickness_;  // A s, m^3
  // Stress that acts on grad N_a: sigma (small) or P = F S (finite).
  double pxx = s11, pxy = s12, pyx = s12, pyy = s22;
  if constexpr (K == Kinematics::finite) {
    pxx = (1.0 + hxx) * s11 + hxy * s12;
    pxy = (1.0 + hxx) * s12 + hxy * s22;
    pyx = hyx * s11 + (1.0 + hyy) * s12;
    pyy = hyx * s12 + (1.0 + hyy) * s22;
  }
  for (std::size_t a = 0; a < 3; ++a)
    subtract(nodes[a], volume * (pxx * g[a].x + pxy * g[a].y), volume * (pyx * g[a].x + pyy * g[a].y));
  return volume * (e11 * s11 + e22 * s22 + g12 * s12);
}

template <Kinematics K>
double LinearTriangleModel::accumulate(std::span<const Vec2> u, std::span<Vec2> f, bool want_energy) const {
  const auto subtract = [&](NodeId n, double x, double y) {
    f[n].x -= x;
    f[n].y -= y;
  };
  if (!want_energy) {
    for (std::size_t e = 0; e < elements_.size(); ++e) element<K>(e, u, subtract);
    return 0.0;
  }
  // Each element's term added exactly: the sum the ranks of a run over MPI
  // give too, whatever elements each holds.
  ExactSum twice_energy;
  for (std::size_t e = 0; e < elements_.size(); ++e) twice_energy.add(element<K>(e, u, subtract));
  return 0.5 * twice_energy.rounded();
}

template <Kinematics K>
void LinearTriangleModel::accumulate_part(std::span<const Vec2> u, std::span<Vec2> f,
                                          std::span<const std::uint32_t> elements, NodeId begin, NodeId end,
                                          std::vector<double>* energy_terms) const {
  const auto subtract = [&](NodeId n, double x, double y) {
    if (n < begin || n >= end) return;
    f[n].x -= x;
    f[n].y -= y;
  };
  for (const std::uint32_t e : elements) {
    const double term = element<K>(e, u, subtract);
    const auto& nodes = element_nodes_[e];
    const NodeId lowest = std::min({nodes[0], nodes[1], nodes[2]});
    if (energy_terms != nullptr && lowest >= begin && lowest < end) energy_terms->push_back(term);
  }
}

void LinearTriangleModel::compute_part(std::span<const Vec2> u, std::span<Vec2> f,
                                       std::span<const std::uint32_t> elements, NodeId begin, NodeId end,
                                       std::vector<double>* energy_terms) const {
  if (u.size() != node_count_ || f.size() != node_count_) {
    throw std::invalid_argument("FEM internal forces: u and f need one entry per node");
  }
  std::fill(f.begin() + begin, f.begin() + end, Vec2{});
  if (energy_terms != nullptr) energy_terms->clear();
  if (kinematics_ == Kinematics::small) {
    accumulate_part<Kinematics::small>(u, f, elements, begin, end, energy_terms);
  } else {
    accumulate_part<Kinematics::finite>(u, f, elements, begin, end, energy_terms);
  }
}

double LinearTriangleModel::compute(std::span<const Vec2> u, std::span<Vec2> f, bool want_energy) const {
  if (u.size() != node_count_ || f.size() != node_count_) {
    throw std::invalid_argument("FEM internal forces: u and f need one entry per node");
  }
  std::fill(f.begin(), f.end(), Vec2{});
  return kinematics_ == Kinematics::small ? accumulate<Kinematics::small>(u, f, want_energy)
                                          : accumulate<Kinematics::finite>(u, f, want_energy);
}

double LinearTriangleModel::max_frequency_squared_bound(std::span<const double> mass) const {
  return max_frequency_squared_bound(mass, 0, static_cast<NodeId>(node_count_));
}

double LinearTriangleModel::max_frequency_squared_bound(std::span<const double> mass, NodeId begin, NodeId end) const {
  if (mass.size() != node_count_) throw std::invalid_argument("FEM stability bound: one mass per node");
  if (begin > end || end > node_count_) throw std::invalid_argument("FEM stability bound: nodes out of range");
  const Eigen::Matrix3d D = elasticity();
  std::vector<double> node_sum(node_count_, 0.0);  // sum over a node's elements of lambda_max(K_e), N/m
  Eigen::SelfAdjointEigenSolver<ElementMatrix> solver;
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    solver.compute(elements_[e].element_stiffness(D, thickness_), Eigen::EigenvaluesOnly);
    const double top = solver.eigenvalues().maxCoeff();
    for (NodeId n : element_nodes_[e]) node_sum[n] += top;
  }
  double bound = 0.0;
  for (std::size_t n = begin; n < end; ++n) bound = std::max(bound, node_sum[n] / mass[n]);
  return bound;
}

std::vector<double> LinearTriangleModel::lumped_mass() const {
  std::vector<double> mass(node_count_, 0.0);
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const double third = density_ * thickness_ * elements_[e].area / 3.0;
    for (NodeId n : element_nodes_[e]) mass[n] += third;
  }
  return mass;
}

Eigen::SparseMatrix<double> LinearTriangleModel::assemble_stiffness() const {
  const Eigen::Matrix3d D = elasticity();
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(36 * elements_.size());
  for (std::size_t e = 0; e < elements_.size(); ++e) {
    const ElementMatrix Ke = elements_[e].element_stiffness(D, thickness_);
    const auto& nodes = element_nodes_[e];
    for (int r = 0; r < 6; ++r) {
      const auto row =
          static_cast<Eigen::Index>(2 * nodes[static_cast<std::size_t>(r / 2)] + static_cast<NodeId>(r % 2));
      for (int c = 0; c < 6; ++c) {
        const auto col =
            static_cast<Eigen::Index>(2 * nodes[static_cast<std::size_t>(c / 2)] + static_cast<NodeId>(c % 2));
        entries.emplace_back(row, col, Ke(r, c));
      }
    }
  }
  const auto dofs = static_cast<Eigen::Index>(2 * node_count_);
  Eigen::SparseMatrix<double> K(dofs, dofs);
  K.setFromTriplets(entries.begin(), entries.end());
  return K;
}

}  // namespace latdem::fem
