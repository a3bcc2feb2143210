#include "latdem/dem/linear_statics.hpp"

#include "latdem/dem/sparse_cholesky.hpp"

#include <algorithm>
#include <stdexcept>

namespace latdem {

namespace {

/// K's entry (row, col) in the pattern small_strain_stiffness_pattern made,
/// found without a search for most terms: each term adds to one 2 x 2 block
/// (a particle pair) four times in a row, and both columns of a particle
/// hold the same rows, so a block's offset in its columns is looked up once
/// and kept (two blocks, for a coupling's pair of edges, which alternate).
/// The same += in the same order as coeffRef's: the same bits (1e6
/// particles: 144e6 terms, their adds 1.4 -> 1.1 s by perf).
class PatternEntries {
 public:
  explicit PatternEntries(Eigen::SparseMatrix<double>& K)
      : outer_(K.outerIndexPtr()), inner_(K.innerIndexPtr()), value_(K.valuePtr()) {}

  double& operator()(int row, int col) {
    const int row_node = row >> 1, col_node = col >> 1;
    const Block* block = &block_[0];
    if (block->row_node != row_node || block->col_node != col_node) {
      block = &block_[1];
      if (block->row_node != row_node || block->col_node != col_node) block = &find(row_node, col_node);
    }
    return value_[outer_[col] + block->offset + (row & 1)];
  }

 private:
  struct Block {
    int row_node = -1, col_node = -1, offset = 0;
  };
  Block& find(int row_node, int col_node) {
    const int* first = inner_ + outer_[2 * col_node];
    const int* last = inner_ + outer_[2 * col_node + 1];
    const int* at = std::lower_bound(first, last, 2 * row_node);
    if (at == last || *at != 2 * row_node)
      throw std::logic_error("stiffness assembly: a term outside the springs' pattern");
    Block& replaced = block_[next_];
    next_ ^= 1;
    replaced = {row_node, col_node, static_cast<int>(at - first)};
    return replaced;
  }

  const int* outer_;
  const int* inner_;
  double* value_;
  Block block_[2];
  int next_ = 0;
};

}  // namespace

Eigen::SparseMatrix<double> small_strain_stiffness_pattern(const SpringArrays& s, std::size_t node_count) {
  // Each particle's neighbours by its springs, itself among them, in order.
  std::vector<std::size_t> begin(node_count + 1, 0);
  for (std::size_t e = 0; e < s.size(); ++e) ++begin[s.node_i[e] + 1], ++begin[s.node_j[e] + 1];
  for (std::size_t n = 0; n < node_count; ++n) begin[n + 1] += begin[n] + 1;
  std::vector<NodeId> neighbour(begin[node_count]);
  std::vector<std::size_t> next(begin.begin(), begin.end() - 1);
  for (std::size_t n = 0; n < node_count; ++n) neighbour[next[n]++] = static_cast<NodeId>(n);
  for (std::size_t e = 0; e < s.size(); ++e) {
    neighbour[next[s.node_i[e]]++] = s.node_j[e];
    neighbour[next[s.node_j[e]]++] = s.node_i[e];
  }
  const auto dofs = static_cast<Eigen::Index>(2 * node_count);
  Eigen::VectorXi column_sizes(dofs);
  std::vector<std::size_t> unique_end(node_count);
  for (std::size_t n = 0; n < node_count; ++n) {
    const auto first = neighbour.begin() + static_cast<std::ptrdiff_t>(begin[n]);
    std::sort(first, neighbour.begin() + static_cast<std::ptrdiff_t>(begin[n + 1]));
    unique_end[n] = static_cast<std::size_t>(
        std::unique(first, neighbour.begin() + static_cast<std::ptrdiff_t>(begin[n + 1])) - neighbour.begin());
    column_sizes[2 * static_cast<Eigen::Index>(n)] = column_sizes[2 * static_cast<Eigen::Index>(n) + 1] =
        static_cast<int>(2 * (unique_end[n] - begin[n]));
  }
  Eigen::SparseMatrix<double> K(dofs, dofs);
  K.reserve(column_sizes);
  for (std::size_t n = 0; n < node_count; ++n)
    for (int c = 0; c < 2; ++c)
      for (std::size_t k = begin[n]; k < unique_end[n]; ++k)
        for (int r = 0; r < 2; ++r)
          K.insert(2 * static_cast<Eigen::Index>(neighbour[k]) + r, 2 * static_cast<Eigen::Index>(n) + c) = 0.0;
  K.makeCompressed();
  return K;
}

Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const SpringArrays& s, std::size_t node_count) {
  Eigen::SparseMatrix<double> K = small_strain_stiffness_pattern(s, node_count);
  PatternEntries entry(K);
  const auto add = [&](int r, int c, double v) { entry(r, c) += v; };
  for (std::size_t e = 0; e < s.size(); ++e) add_spring_stiffness(s, e, add);
  return K;
}

Eigen::SparseMatrix<double> assemble_small_strain_stiffness(const LatticeModel& model,
                                                            std::span<const std::uint8_t> broken) {
  const SpringArrays& s = model.springs;
  Eigen::SparseMatrix<double> K = small_strain_stiffness_pattern(s, model.node_count());
  PatternEntries entry(K);
  const auto add = [&](int r, int c, double v) { entry(r, c) += v; };
  const auto is_broken = [&](SpringId e) { return !broken.empty() && broken[e] != 0; };
  for (std::size_t e = 0; e < s.size(); ++e)
    if (!is_broken(static_cast<SpringId>(e))) add_spring_stiffness(s, e, add);
  const auto intact = [&](const std::vector<SpringId>& edges, std::size_t t) {
    return !is_broken(edges[3 * t]) && !is_broken(edges[3 * t + 1]) && !is_broken(edges[3 * t + 2]);
  };
  for (std::size_t t = 0; t < model.couplings.size(); ++t)
    if (intact(model.couplings.springs, t)) add_coupling_stiffness(s, model.couplings, t, add);
  for (std::size_t t = 0; t < model.area.size(); ++t)
    if (intact(model.area.springs, t)) add_area_stiffness(model, t, add);
  return K;
}

Eigen::SparseMatrix<double> assemble_secant_stiffness(const LatticeModel& model, std::span<const double> scale) {
  const SpringArrays& s = model.springs;
  if (scale.size() != s.size()) throw std::invalid_argument("a tension scale per spring");
  Eigen::SparseMatrix<double> K = small_strain_stiffness_pattern(s, model.node_count());
  PatternEntries entry(K);
  for (std::size_t e = 0; e < s.size(); ++e) {
    const double factor = scale[e] * scale[e];
    if (factor != 0.0) add_spring_stiffness(s, e, [&](int r, int c, double v) { entry(r, c) += factor * v; });
  }
  const TriangleCouplingTerms& c = model.couplings;
  for (std::size_t t = 0; t < c.size(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const double factor = scale[c.springs[3 * t + k]] * scale[c.springs[3 * t + (k + 1) % 3]];
      if (factor != 0.0)
        add_coupling_pair_stiffness(s, c, t, k, factor, [&](int r, int q, double v) { entry(r, q) += v; });
    }
  return K;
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
