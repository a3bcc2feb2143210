#include "latdem/dem/static_equilibrium.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "latdem/dem/linear_statics.hpp"

namespace latdem {

namespace {

/// The model less its broken springs (flags, one a spring): their
/// stiffness, and the couplings and area terms of the triangles they
/// border, set to zero.
LatticeModel without_broken(const LatticeModel& model, const std::vector<std::uint8_t>& broken) {
  LatticeModel m = model;
  m.kinematics = Kinematics::small;
  SpringArrays& s = m.springs;
  const auto is_broken = [&](SpringId e) { return broken[e] != 0; };
  for (std::size_t e = 0; e < s.size(); ++e) {
    if (!is_broken(static_cast<SpringId>(e))) continue;
    s.stiffness_normal[e] = 0.0;
    if (s.has_shear()) s.stiffness_shear[e] = 0.0;
  }
  TriangleCouplingTerms& c = m.couplings;
  for (std::size_t t = 0; t < c.size(); ++t)
    if (is_broken(c.springs[3 * t]) || is_broken(c.springs[3 * t + 1]) || is_broken(c.springs[3 * t + 2]))
      c.coupling[3 * t] = c.coupling[3 * t + 1] = c.coupling[3 * t + 2] = 0.0;
  TriangleAreaTerms& a = m.area;
  for (std::size_t t = 0; t < a.size(); ++t)
    if (is_broken(a.springs[3 * t]) || is_broken(a.springs[3 * t + 1]) || is_broken(a.springs[3 * t + 2]))
      a.stiffness[t] = 0.0;
  return m;
}

}  // namespace

std::vector<Vec2> static_equilibrium(const LatticeModel& model, std::span<const RigidWall> walls,
                                     std::span<const NodalLoad> loads, std::span<const SpringId> broken, double t,
                                     double grounding) {
  const std::size_t n_nodes = model.node_count();
  // The pieces the intact springs hold together (a slit or breaks may cut
  // some free): each is held, or balanced and kept at rest, on its own.
  std::vector<std::uint8_t> is_broken(model.springs.size(), 0);
  for (const SpringId e : broken)
    if (e < is_broken.size()) is_broken[e] = 1;
  std::vector<NodeId> parent(n_nodes);
  for (std::size_t n = 0; n < n_nodes; ++n) parent[n] = static_cast<NodeId>(n);
  const auto root = [&](NodeId n) {
    while (parent[n] != n) n = parent[n] = parent[parent[n]];
    return n;
  };
  for (std::size_t e = 0; e < model.springs.size(); ++e) {
    if (is_broken[e] != 0) continue;
    const NodeId a = root(model.springs.node_i[e]), b = root(model.springs.node_j[e]);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // a piece's root: its lowest particle
  }
  std::vector<PrescribedComponent> prescribed;
  std::vector<std::array<bool, 2>> holds(n_nodes, {false, false});  // per piece's root
  for (const RigidWall& wall : walls) {
    const WallMotion motion = wall_motion_at(wall, t);
    for (const NodeId n : wall.nodes) {
      if (wall.ux) prescribed.push_back({n, 0, motion.value.x});
      if (wall.uy) prescribed.push_back({n, 1, motion.value.y});
      holds[root(n)][0] = holds[root(n)][0] || wall.ux.has_value();
      holds[root(n)][1] = holds[root(n)][1] || wall.uy.has_value();
    }
  }
  std::vector<Vec2> force(n_nodes);
  for (const NodalLoad& load : loads) add_nodal_load(load, t, force);
  // Along a direction no wall holds a piece in (rollers hold no x), the
  // loads on it must balance, and its centre of mass stays where it was, as
  // in a run from rest: its lowest particle is held there for the solve,
  // then the piece is moved back by its mass-weighted mean.
  std::vector<std::array<double, 2>> net(n_nodes, {0.0, 0.0});
  double scale = 0.0;
  for (std::size_t n = 0; n < n_nodes; ++n) {
    net[root(static_cast<NodeId>(n))][0] += force[n].x;
    net[root(static_cast<NodeId>(n))][1] += force[n].y;
    scale += std::abs(force[n].x) + std::abs(force[n].y);
  }
  for (std::size_t r = 0; r < n_nodes; ++r) {
    if (parent[r] != r) continue;
    for (int c = 0; c < 2; ++c) {
      if (holds[r][c]) continue;
      if (std::abs(net[r][c]) > 1e-12 * scale)
        throw FreeRigidMotion(
            fmt::format("no wall holds a {0} component of the piece of particle {1} and the loads push it along {0} "
                        "with {2:.6g} N: there is no equilibrium",
                        c == 0 ? "x" : "y", r, net[r][c]));
      prescribed.push_back({static_cast<NodeId>(r), c, 0.0});
    }
  }
  std::vector<Vec2> u;
  try {
    Eigen::SparseMatrix<double> K = assemble_small_strain_stiffness(without_broken(model, is_broken));
    if (grounding > 0.0) {
      const double ground = grounding * K.diagonal().mean();
      for (Eigen::Index d = 0; d < K.rows(); ++d) K.coeffRef(d, d) += ground;
    }
    u = solve_linear_static(K, prescribed, force);
  } catch (const std::runtime_error&) {
    throw FreeRigidMotion(
        "the walls leave a rotation or a mechanism free (the stiffness is singular): hold the lattice at two points "
        "at least, and every part a slit cuts off");
  }
  std::vector<std::array<double, 3>> moment(n_nodes, {0.0, 0.0, 0.0});  // per piece: m u_x, m u_y, m
  for (std::size_t n = 0; n < n_nodes; ++n) {
    std::array<double, 3>& p = moment[root(static_cast<NodeId>(n))];
    p[0] += model.mass[n] * u[n].x;
    p[1] += model.mass[n] * u[n].y;
    p[2] += model.mass[n];
  }
  for (std::size_t n = 0; n < n_nodes; ++n) {
    const NodeId r = root(static_cast<NodeId>(n));
    if (!holds[r][0]) u[n].x -= moment[r][0] / moment[r][2];
    if (!holds[r][1]) u[n].y -= moment[r][1] / moment[r][2];
  }
  return u;
}

}  // namespace latdem
