#include "latdem/dem/spring_forces.hpp"

#include <vector>

#include "latdem/springs/spring_laws.hpp"

namespace latdem {
namespace {

/// Force on node i and energy of one spring. Small kinematics: elongation
/// h = n0.(u_j - u_i) (Eq. 5) and shear slip g = t0.(u_j - u_i), forces along
/// the fixed directions n0, t0. Finite: h = |L n0 + u_j - u_i| - L along the
/// current line.
template <Kinematics kKinematics, bool kShear>
struct SpringEvaluation {
  Vec2 force_on_i;
  double energy;
};

template <Kinematics kKinematics, bool kShear>
inline SpringEvaluation<kKinematics, kShear> evaluate(const SpringArrays& s, std::size_t e, Vec2 du) {
  const Vec2 n0 = s.rest_direction[e];
  const LinearSpring normal{s.stiffness_normal[e]};
  if constexpr (kKinematics == Kinematics::small) {
    const double h = dot(n0, du);
    Vec2 force = normal.force(h) * n0;
    double energy = normal.energy(h);
    if constexpr (kShear) {
      const Vec2 t0 = perpendicular(n0);
      const LinearSpring shear{s.stiffness_shear[e]};
      const double g = dot(t0, du);
      force += shear.force(g) * t0;
      energy += shear.energy(g);
    }
    return {force, energy};
  } else {
    const double L = s.rest_length[e];
    const Vec2 d = L * n0 + du;
    const double len = norm(d);
    const double h = len - L;
    return {(normal.force(h) / len) * d, normal.energy(h)};
  }
}

template <Kinematics kKinematics, bool kShear, bool kEnergy>
double force_pass(const SpringArrays& s, std::span<const Vec2> u, std::span<Vec2> f) {
  for (Vec2& fi : f) fi = {};
  double energy = 0.0;
  const std::size_t n = s.size();
  const NodeId* node_i = s.node_i.data();
  const NodeId* node_j = s.node_j.data();
  for (std::size_t e = 0; e < n; ++e) {
    const NodeId i = node_i[e];
    const NodeId j = node_j[e];
    const auto r = evaluate<kKinematics, kShear>(s, e, u[j] - u[i]);
    f[i] += r.force_on_i;
    f[j] -= r.force_on_i;
    if constexpr (kEnergy) energy += r.energy;
  }
  return energy;
}

template <bool kEnergy>
double dispatch(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::span<Vec2> f) {
  if (kin == Kinematics::small) {
    return s.has_shear() ? force_pass<Kinematics::small, true, kEnergy>(s, u, f)
                         : force_pass<Kinematics::small, false, kEnergy>(s, u, f);
  }
  // build_lattice_model refuses shear springs with finite kinematics.
  return force_pass<Kinematics::finite, false, kEnergy>(s, u, f);
}

}  // namespace

void compute_spring_forces(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::span<Vec2> f) {
  dispatch<false>(s, kin, u, f);
}

double compute_spring_forces_and_energy(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                                        std::span<Vec2> f) {
  return dispatch<true>(s, kin, u, f);
}

double elastic_energy(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u) {
  std::vector<Vec2> scratch(u.size());
  return dispatch<true>(s, kin, u, scratch);
}

Vec2 spring_force_on_i(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::size_t e) {
  const Vec2 du = u[s.node_j[e]] - u[s.node_i[e]];
  if (kin == Kinematics::small) {
    return s.has_shear() ? evaluate<Kinematics::small, true>(s, e, du).force_on_i
                         : evaluate<Kinematics::small, false>(s, e, du).force_on_i;
  }
  return evaluate<Kinematics::finite, false>(s, e, du).force_on_i;
}

}  // namespace latdem
