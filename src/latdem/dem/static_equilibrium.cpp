#include "latdem/dem/static_equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/sparse_cholesky.hpp"

namespace latdem {

namespace {

/// Each particle's piece, by the intact springs (union-find): its root, the piece's lowest particle.
std::vector<NodeId> piece_roots(const LatticeModel& model, const std::vector<std::uint8_t>& broken) {
  const std::size_t n_nodes = model.node_count();
  std::vector<NodeId> parent(n_nodes);
  for (std::size_t n = 0; n < n_nodes; ++n) parent[n] = static_cast<NodeId>(n);
  const auto root = [&](NodeId n) {
    while (parent[n] != n) n = parent[n] = parent[parent[n]];
    return n;
  };
  for (std::size_t e = 0; e < model.springs.size(); ++e) {
    if (broken[e] != 0) continue;
    const NodeId a = root(model.springs.node_i[e]), b = root(model.springs.node_j[e]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  for (std::size_t n = 0; n < n_nodes; ++n) parent[n] = root(static_cast<NodeId>(n));
  return parent;
}

/// Per piece (at its root): whether a wall holds its x, its y.
std::vector<std::array<bool, 2>> held_components(const std::vector<NodeId>& root,
                                                 const std::vector<std::array<bool, 2>>& wall_holds) {
  std::vector<std::array<bool, 2>> holds(root.size(), {false, false});
  for (std::size_t n = 0; n < root.size(); ++n) {
    holds[root[n]][0] = holds[root[n]][0] || wall_holds[n][0];
    holds[root[n]][1] = holds[root[n]][1] || wall_holds[n][1];
  }
  return holds;
}

}  // namespace

StaticEquilibrium::StaticEquilibrium(const LatticeModel& model, std::span<const RigidWall> walls,
                                     std::span<const NodalLoad> loads, std::span<const SpringId> broken, double t,
                                     double grounding)
    : model_(model), grounding_(grounding) {
  const std::size_t n_nodes = model.node_count();
  const auto dofs = static_cast<Eigen::Index>(2 * n_nodes);
  // The pieces the intact springs hold together (a slit or breaks may cut
  // some free): each is held, or balanced and kept at rest, on its own.
  broken_.assign(model.springs.size(), 0);
  for (const SpringId e : broken)
    if (e < broken_.size()) broken_[e] = 1;
  secant_ = model.triangle_damage.has_value();
  scale_.assign(model.springs.size(), 1.0);
  for (std::size_t e = 0; e < broken_.size(); ++e)
    if (broken_[e] != 0) scale_[e] = 0.0;
  coupling_triangles_ = triangles_bordering_springs(model.couplings.springs, model.springs.size());
  area_triangles_ = triangles_bordering_springs(model.area.springs, model.springs.size());
  piece_root_ = piece_roots(model, broken_);
  const std::vector<NodeId>& root = piece_root_;
  std::vector<bool> prescribed(2 * n_nodes, false);
  prescribed_u_ = Eigen::VectorXd::Zero(dofs);
  wall_holds_.assign(n_nodes, {false, false});
  wall_of_.assign(n_nodes, -1);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const RigidWall& wall = walls[w];
    const WallMotion motion = wall_motion_at(wall, t);
    for (const NodeId n : wall.nodes) {
      if (wall_of_[n] < 0) wall_of_[n] = static_cast<std::int32_t>(w);
      if (wall.ux) prescribed[2 * n] = true, prescribed_u_[2 * n] = motion.value.x, wall_holds_[n][0] = true;
      if (wall.uy) prescribed[2 * n + 1] = true, prescribed_u_[2 * n + 1] = motion.value.y, wall_holds_[n][1] = true;
    }
  }
  for (Eigen::Index d = 0; d < prescribed_u_.size(); ++d)
    if (prescribed_u_[d] != 0.0) moved_dofs_.push_back(d);
  std::vector<Vec2> force(n_nodes);
  for (const NodalLoad& load : loads) add_nodal_load(load, t, force);
  force_.resize(dofs);
  for (std::size_t n = 0; n < n_nodes; ++n)
    force_[2 * static_cast<Eigen::Index>(n)] = force[n].x, force_[2 * static_cast<Eigen::Index>(n) + 1] = force[n].y;
  // Along a direction no wall holds a piece in (rollers hold no x), the
  // loads on it must balance, and its centre of mass stays where it was, as
  // in a run from rest: its lowest particle is held there for the solve,
  // then the piece is moved back by its mass-weighted mean (solve()).
  piece_holds_ = held_components(root, wall_holds_);
  pieces_current_ = true;  // for solve(), until a break
  const std::vector<std::array<bool, 2>>& holds = piece_holds_;
  std::vector<std::array<double, 2>> net(n_nodes, {0.0, 0.0});
  double scale = 0.0;
  for (std::size_t n = 0; n < n_nodes; ++n) {
    net[root[n]][0] += force[n].x;
    net[root[n]][1] += force[n].y;
    scale += std::abs(force[n].x) + std::abs(force[n].y);
  }
  for (std::size_t r = 0; r < n_nodes; ++r) {
    if (root[r] != r) continue;
    for (int c = 0; c < 2; ++c) {
      if (holds[r][c]) continue;
      if (std::abs(net[r][c]) > 1e-12 * scale)
        throw FreeRigidMotion(
            fmt::format("no wall holds a {0} component of the piece of particle {1} and the loads push it along {0} "
                        "with {2:.6g} N: there is no equilibrium",
                        c == 0 ? "x" : "y", r, net[r][c]));
      prescribed[2 * r + c] = true;
    }
  }
  prescribed_ = std::move(prescribed);
  K_ = secant_ ? assemble_secant_stiffness(model, scale_) : assemble_small_strain_stiffness(model, broken_);
  if (grounding > 0.0) {
    ground_ = grounding * K_.diagonal().mean();
    for (Eigen::Index d = 0; d < K_.rows(); ++d) K_.coeffRef(d, d) += ground_;
  }
  factorise();
  solve();
}

StaticEquilibrium::~StaticEquilibrium() = default;
StaticEquilibrium::StaticEquilibrium(StaticEquilibrium&&) noexcept = default;

void StaticEquilibrium::factorise() {
  // K with the prescribed components' rows and columns replaced by a
  // diagonal of K's mean: their equations say u_p = 0 (solve() adds the
  // values), and the free ones are K_ff's, without a copy into new numbers.
  // K_ itself is changed for the factorisation and given its entries back
  // after: the walls' few columns and rows, not a copy of the whole (340 MB
  // at 1e6 particles).
  const double diagonal = K_.diagonal().mean();
  // The entries changed and their values, given back however the factorisation ends.
  struct GivenBack {
    std::vector<std::pair<double*, double>> entries;
    ~GivenBack() {
      for (const auto& [entry, value] : entries) *entry = value;
    }
  } kept;
  for (Eigen::Index col = 0; col < K_.outerSize(); ++col) {
    const bool fixed_column = prescribed_[static_cast<std::size_t>(col)];
    for (Eigen::SparseMatrix<double>::InnerIterator it(K_, col); it; ++it)
      if (fixed_column || prescribed_[static_cast<std::size_t>(it.row())]) {
        kept.entries.emplace_back(&it.valueRef(), it.value());
        it.valueRef() = it.row() == col ? diagonal : 0.0;
      }
  }
  try {
    // Grounded, K_ff is positive definite however small its least pivot:
    // a particle the breaks left on one spring has one of the grounding's size.
    factor_ = std::make_unique<SparseCholesky>(K_, grounding_ > 0.0 ? 0.0 : 1e-12);
  } catch (const std::runtime_error&) {
    throw FreeRigidMotion(
        "the walls leave a rotation or a mechanism free (the stiffness is singular): hold the lattice at two points "
        "at least, and every part a slit cuts off");
  }
  ++factorisations_;
}

void StaticEquilibrium::solve() {
  const std::size_t n_nodes = model_.node_count();
  // K_ff u_f = f_f - K_fp u_p; the prescribed rows' equations give 0, and u_p is added.
  // K u_p by the columns of the moved dofs alone: the same sums as K's
  // product with the whole u_p, whose other terms add zeros.
  Eigen::VectorXd prescribed_force = Eigen::VectorXd::Zero(K_.rows());
  for (const Eigen::Index col : moved_dofs_)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K_, col); it; ++it)
      prescribed_force[it.row()] += it.value() * prescribed_u_[col];
  Eigen::VectorXd b = force_ - prescribed_force;
  for (std::size_t d = 0; d < prescribed_.size(); ++d)
    if (prescribed_[d]) b[static_cast<Eigen::Index>(d)] = 0.0;
  // After a break, the kept forward half has taken the change in: the backward half is the solve.
  if (refresh_kept_solution_) factor_->keep_solution_of(b);
  refresh_kept_solution_ = false;
  const Eigen::VectorXd u_full =
      (factor_->keeps_solution() ? factor_->solve_kept() : factor_->solve(b)) + prescribed_u_;
  b_ = b;
  // An updated factor drifts from K by the round-off of every update: where
  // its residual shows it, K is factorised afresh.
  const Eigen::VectorXd internal = K_ * u_full;
  double residual = 0.0;
  for (std::size_t d = 0; d < prescribed_.size(); ++d)
    if (!prescribed_[d])
      residual =
          std::max(residual, std::abs(force_[static_cast<Eigen::Index>(d)] - internal[static_cast<Eigen::Index>(d)]));
  const bool finite = u_full.allFinite();
  if (!finite || residual > 1e-10 * b.cwiseAbs().maxCoeff()) {
    if (updates_since_factorisation_ > 0) {
      factorise();
      updates_since_factorisation_ = 0;
      solve();
      return;
    }
    if (!finite) throw FreeRigidMotion("the static solve gave a non-finite displacement: the stiffness is singular");
  }
  stored_energy_ = 0.5 * (u_full.dot(internal) - ground_ * u_full.squaredNorm());
  u_.assign(n_nodes, Vec2{});
  for (std::size_t n = 0; n < n_nodes; ++n)
    u_[n] = {u_full[2 * static_cast<Eigen::Index>(n)], u_full[2 * static_cast<Eigen::Index>(n) + 1]};
  // Each piece along the directions no wall holds it in: its centre of mass at rest.
  if (!pieces_current_) {
    piece_root_ = piece_roots(model_, broken_);
    piece_holds_ = held_components(piece_root_, wall_holds_);
    pieces_current_ = true;
  }
  const std::vector<NodeId>& root = piece_root_;
  const std::vector<std::array<bool, 2>>& holds = piece_holds_;
  std::vector<std::array<double, 3>> moment(n_nodes, {0.0, 0.0, 0.0});  // per piece: m u_x, m u_y, m
  for (std::size_t n = 0; n < n_nodes; ++n) {
    std::array<double, 3>& p = moment[root[n]];
    p[0] += model_.mass[n] * u_[n].x;
    p[1] += model_.mass[n] * u_[n].y;
    p[2] += model_.mass[n];
  }
  std::vector<std::int32_t> piece_wall(n_nodes, -1);
  walls_joined_ = false;
  for (std::size_t n = 0; n < n_nodes; ++n) {
    const NodeId r = root[n];
    if (!holds[r][0]) u_[n].x -= moment[r][0] / moment[r][2];
    if (!holds[r][1]) u_[n].y -= moment[r][1] / moment[r][2];
    if (wall_of_[n] < 0) continue;
    if (piece_wall[r] < 0) piece_wall[r] = wall_of_[n];
    walls_joined_ = walls_joined_ || piece_wall[r] != wall_of_[n];
  }
}

void StaticEquilibrium::break_spring(SpringId e, FactorChange how) {
  if (e >= broken_.size() || broken_[e] != 0) return;
  if (secant_) {
    set_spring_scale(e, 0.0, how);
    return;
  }
  // What leaves K: the spring, and the couplings and area terms of the
  // intact triangles it borders (a triangle with a broken edge has none left).
  std::vector<std::tuple<int, int, double>> change;
  const auto take = [&](int r, int c, double v) { change.emplace_back(r, c, -v); };
  add_spring_stiffness(model_.springs, e, take);
  const auto intact = [&](const std::vector<SpringId>& springs_of, std::uint32_t t) {
    return broken_[springs_of[3 * t]] == 0 && broken_[springs_of[3 * t + 1]] == 0 &&
           broken_[springs_of[3 * t + 2]] == 0;
  };
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t coupled = coupling_triangles_[2 * e + side], area = area_triangles_[2 * e + side];
    if (coupled != kNoTriangle && intact(model_.couplings.springs, coupled))
      add_coupling_stiffness(model_.springs, model_.couplings, coupled, take);
    if (area != kNoTriangle && intact(model_.area.springs, area)) add_area_stiffness(model_, area, take);
  }
  broken_[e] = 1;
  pieces_current_ = false;
  scale_[e] = 0.0;
  change_stiffness(change, e, how);
}

void StaticEquilibrium::set_spring_scale(SpringId e, double s, FactorChange how) {
  if (!secant_) throw std::logic_error("set_spring_scale: the springs are not softening triangle springs");
  if (e >= broken_.size() || !(s >= 0.0 && s <= 1.0))
    throw std::invalid_argument("set_spring_scale: no such spring or scale");
  const double before = scale_[e];
  if (s == before || broken_[e] != 0) return;
  // Its spring's s^2 K and each coupling pair it is in, s s_l M, from the old scale to the new.
  std::vector<std::tuple<int, int, double>> change;
  const double spring_factor = s * s - before * before;
  add_spring_stiffness(model_.springs, e,
                       [&](int r, int c, double v) { change.emplace_back(r, c, spring_factor * v); });
  const TriangleCouplingTerms& c = model_.couplings;
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t t = coupling_triangles_[2 * e + side];
    if (t == kNoTriangle) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId a = c.springs[3 * t + k], b = c.springs[3 * t + (k + 1) % 3];
      if (a != e && b != e) continue;
      const double factor = (s - before) * scale_[a == e ? b : a];
      if (factor != 0.0)
        add_coupling_pair_stiffness(model_.springs, c, t, k, factor,
                                    [&](int r, int q, double v) { change.emplace_back(r, q, v); });
    }
  }
  scale_[e] = s;
  if (s == 0.0) broken_[e] = 1, pieces_current_ = false;
  change_stiffness(change, e, how);
}

void StaticEquilibrium::change_stiffness(const std::vector<std::tuple<int, int, double>>& change, SpringId e,
                                         FactorChange how) {
  for (const auto& [r, c, v] : change) K_.coeffRef(r, c) += v;
  if (how == FactorChange::refactor) {
    factorise();
    updates_since_factorisation_ = 0;
    solve();
    return;
  }
  // The change on the free dofs (at most 4 particles': 8), split by its
  // eigenvalues into C+ C+^T - C- C-^T: the update first, so that the factor
  // stays positive definite between the two.
  std::vector<int> local_dof;
  for (const auto& [r, c, v] : change)
    if (!prescribed_[static_cast<std::size_t>(r)] &&
        std::find(local_dof.begin(), local_dof.end(), r) == local_dof.end())
      local_dof.push_back(r);
  std::sort(local_dof.begin(), local_dof.end());
  const auto local = [&](int d) { return std::find(local_dof.begin(), local_dof.end(), d) - local_dof.begin(); };
  const auto m = static_cast<Eigen::Index>(local_dof.size());
  Eigen::MatrixXd delta = Eigen::MatrixXd::Zero(m, m);
  for (const auto& [r, c, v] : change)
    if (!prescribed_[static_cast<std::size_t>(r)] && !prescribed_[static_cast<std::size_t>(c)])
      delta(local(r), local(c)) += v;
  const std::vector<Eigen::Index> rows(local_dof.begin(), local_dof.end());
  if (m > 0) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> split(delta);
    const Eigen::VectorXd& lambda = split.eigenvalues();
    const double largest = lambda.cwiseAbs().maxCoeff();
    std::vector<Eigen::Index> up, down;
    for (Eigen::Index k = 0; k < m; ++k) {
      // Below 1e-13 of the largest, an eigenvalue is the sum's round-off.
      if (lambda[k] > 1e-13 * largest) up.push_back(k);
      if (lambda[k] < -1e-13 * largest) down.push_back(k);
    }
    const auto columns = [&](const std::vector<Eigen::Index>& which) {
      Eigen::MatrixXd C(m, static_cast<Eigen::Index>(which.size()));
      for (std::size_t j = 0; j < which.size(); ++j)
        C.col(static_cast<Eigen::Index>(j)) =
            std::sqrt(std::abs(lambda[which[j]])) * split.eigenvectors().col(which[j]);
      return C;
    };
    // b = f - K_fp u_p changes where the spring touched a wall's particle.
    std::vector<double> delta_b(rows.size(), 0.0);
    for (const auto& [r, c, v] : change)
      if (!prescribed_[static_cast<std::size_t>(r)] && prescribed_[static_cast<std::size_t>(c)])
        delta_b[static_cast<std::size_t>(local(r))] -= v * prescribed_u_[c];
    if (!factor_->keeps_solution()) factor_->keep_solution_of(b_);
    factor_->update(rows, columns(up), true);
    if (down.empty()) {
      factor_->update(rows, columns(down), false);
      refresh_kept_solution_ = true;  // nothing carried the change of b: solve() keeps the new b's afresh
    } else {
      factor_->update(rows, columns(down), false, delta_b);
    }
    ++updates_;
    ++updates_since_factorisation_;
    if (grounding_ == 0.0 && !(factor_->pivot_ratio() >= 1e-12))
      throw FreeRigidMotion(
          fmt::format("softening or breaking spring {} leaves a rotation or a mechanism free (the stiffness is "
                      "singular)",
                      e));
  }
  solve();
}

std::vector<Vec2> static_equilibrium(const LatticeModel& model, std::span<const RigidWall> walls,
                                     std::span<const NodalLoad> loads, std::span<const SpringId> broken, double t,
                                     double grounding) {
  return StaticEquilibrium(model, walls, loads, broken, t, grounding).displacement();
}

}  // namespace latdem
