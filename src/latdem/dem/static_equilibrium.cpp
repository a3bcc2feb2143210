#include "latdem/dem/static_equilibrium.hpp"

#include <fmt/format.h>

#include <cmath>

#include "latdem/dem/linear_statics.hpp"

namespace latdem {

namespace {

/// The model less its broken springs: their stiffness, and the couplings
/// and area terms of the triangles they border, set to zero.
LatticeModel without_broken(const LatticeModel& model, std::span<const SpringId> broken_springs) {
  LatticeModel m = model;
  m.kinematics = Kinematics::small;
  SpringArrays& s = m.springs;
  std::vector<std::uint8_t> broken(s.size(), 0);
  for (const SpringId e : broken_springs)
    if (e < broken.size()) broken[e] = 1;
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
                                     std::span<const NodalLoad> loads, std::span<const SpringId> broken, double t) {
  std::vector<PrescribedComponent> prescribed;
  bool holds[2] = {false, false};
  for (const RigidWall& wall : walls) {
    const WallMotion motion = wall_motion_at(wall, t);
    for (const NodeId n : wall.nodes) {
      if (wall.ux) prescribed.push_back({n, 0, motion.value.x});
      if (wall.uy) prescribed.push_back({n, 1, motion.value.y});
    }
    holds[0] = holds[0] || (wall.ux && !wall.nodes.empty());
    holds[1] = holds[1] || (wall.uy && !wall.nodes.empty());
  }
  std::vector<Vec2> force(model.node_count());
  for (const NodalLoad& load : loads) add_nodal_load(load, t, force);
  // A direction no wall holds: the loads must be in balance along it, and
  // the centre of mass stays where it was, as it does in a run from rest.
  // Particle 0 is held there for the solve, then the lattice is moved back.
  double net[2] = {0.0, 0.0}, scale = 0.0;
  for (const Vec2& f : force) {
    net[0] += f.x;
    net[1] += f.y;
    scale += std::abs(f.x) + std::abs(f.y);
  }
  for (int c = 0; c < 2; ++c) {
    if (holds[c]) continue;
    if (std::abs(net[c]) > 1e-12 * scale)
      throw FreeRigidMotion(
          fmt::format("no wall holds a {0} component and the loads push the lattice along {0} "
                      "with {1:.6g} N: there is no equilibrium",
                      c == 0 ? "x" : "y", net[c]));
    if (model.node_count() > 0) prescribed.push_back({0, c, 0.0});
  }
  std::vector<Vec2> u;
  try {
    u = solve_linear_static(without_broken(model, broken), prescribed, force);
  } catch (const std::runtime_error&) {
    throw FreeRigidMotion(
        "the walls leave a rotation or a mechanism free (the stiffness is singular): hold the lattice at two points "
        "at least, and every part a slit cuts off");
  }
  for (int c = 0; c < 2; ++c) {
    if (holds[c]) continue;
    double moment = 0.0, mass = 0.0;
    for (std::size_t n = 0; n < u.size(); ++n) {
      moment += model.mass[n] * (c == 0 ? u[n].x : u[n].y);
      mass += model.mass[n];
    }
    const double shift = moment / mass;
    for (Vec2& x : u) (c == 0 ? x.x : x.y) -= shift;
  }
  return u;
}

}  // namespace latdem
