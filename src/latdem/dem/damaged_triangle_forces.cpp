#include "latdem/dem/damaged_triangle_forces.hpp"

#include "latdem/dem/edge_elongation.hpp"

namespace latdem {
namespace {

/// The end difference one step back (undoing the drift), or now before any step.
inline Vec2 end_difference_before(const SpringArrays& s, SpringId e, std::span<const Vec2> u, const RuptureState& r) {
  if (r.drift_velocity.empty()) return u[s.node_j[e]] - u[s.node_i[e]];
  return end_difference_before_drift(u.data(), r.drift_velocity, r.dt, s.node_i[e], s.node_j[e]);
}

template <Kinematics kKinematics, BandPart kPart, bool kEnergy>
double spring_pass(const SpringArrays& s, std::span<const Vec2> u, std::span<Vec2> f, RuptureState& r,
                   std::size_t begin, std::size_t end, NodeId node_limit) {
  double energy = 0.0, dissipation = 0.0;
  const bool stepped = !r.drift_velocity.empty();
  for (std::size_t k = begin; k < end; ++k) {
    const auto e = static_cast<SpringId>(k);
    const NodeId i = s.node_i[e], j = s.node_j[e];
    if constexpr (kPart == BandPart::inside) {
      if (j >= node_limit) continue;
    } else if constexpr (kPart == BandPart::crossing) {
      if (j < node_limit) continue;
    }
    Vec2 direction;
    const double h = edge_elongation<kKinematics>(s, e, u[j] - u[i], direction);
    const double K = s.stiffness_normal[e];
    const double a = tension_factor(h, r.tension_scale[e]);
    const double force = (a * a) * (K * h);  // the indexed pass's operations
    const Vec2 force_on_i = force * direction;
    f[i] += force_on_i;
    f[j] -= force_on_i;
    if constexpr (kEnergy) energy += 0.5 * force * h;
    const double before = r.tension_scale_before[e];
    // A damaged edge: the change of its law over the step, of its damage
    // and of its sign (a crack closing or opening), is what the balance needs.
    if (stepped && (before != 1.0 || r.tension_scale[e] != 1.0)) {
      Vec2 unused;
      const double h0 = edge_elongation<kKinematics>(s, e, end_difference_before(s, e, u, r), unused);
      const double a0 = tension_factor(h0, before);
      dissipation += 0.5 * K * h0 * h * (a0 * a0 - a * a);
    }
  }
  r.softening_dissipation += dissipation;
  return energy;
}

template <Kinematics kKinematics, bool kEnergy>
double coupling_pass(const TriangleCouplingTerms& c, const SpringArrays& s, std::span<const Vec2> u, std::span<Vec2> f,
                     RuptureState& r, std::size_t begin, std::size_t end) {
  double energy = 0.0, dissipation = 0.0;
  const bool stepped = !r.drift_velocity.empty();
  for (std::size_t t = begin; t < end; ++t) {
    const SpringId e[3] = {c.springs[3 * t], c.springs[3 * t + 1], c.springs[3 * t + 2]};
    Vec2 direction[3];
    double h[3], a[3], g[3];
    bool damaged = false;
    for (int k = 0; k < 3; ++k) {
      h[k] = edge_elongation<kKinematics>(s, e[k], u[s.node_j[e[k]]] - u[s.node_i[e[k]]], direction[k]);
      a[k] = tension_factor(h[k], r.tension_scale[e[k]]);
      g[k] = a[k] * h[k];
      damaged |= r.tension_scale_before[e[k]] != 1.0 || r.tension_scale[e[k]] != 1.0;
    }
    const double m01 = c.coupling[3 * t], m12 = c.coupling[3 * t + 1], m20 = c.coupling[3 * t + 2];
    const double axial[3] = {a[0] * (m01 * g[1] + m20 * g[2]), a[1] * (m01 * g[0] + m12 * g[2]),
                             a[2] * (m12 * g[1] + m20 * g[0])};
    for (int k = 0; k < 3; ++k) {
      const Vec2 force_on_i = axial[k] * direction[k];
      f[s.node_i[e[k]]] += force_on_i;
      f[s.node_j[e[k]]] -= force_on_i;
    }
    if constexpr (kEnergy) energy += m01 * g[0] * g[1] + m12 * g[1] * g[2] + m20 * g[2] * g[0];
    if (stepped && damaged) {
      // (1/2) sum over pairs M_kl (h0_k h_l + h0_l h_k)(b_k b_l - a_k a_l),
      // b the last step's factors (its scales at its signs).
      double h0[3], b[3];
      for (int k = 0; k < 3; ++k) {
        Vec2 unused;
        h0[k] = edge_elongation<kKinematics>(s, e[k], end_difference_before(s, e[k], u, r), unused);
        b[k] = tension_factor(h0[k], r.tension_scale_before[e[k]]);
      }
      const auto pair = [&](int k, int l, double M) {
        return M * (h0[k] * h[l] + h0[l] * h[k]) * (b[k] * b[l] - a[k] * a[l]);
      };
      dissipation += 0.5 * (pair(0, 1, m01) + pair(1, 2, m12) + pair(2, 0, m20));
    }
  }
  r.softening_dissipation += dissipation;
  return energy;
}

template <BandPart kPart>
double spring_dispatch(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::span<Vec2> f,
                       RuptureState& r, std::size_t begin, std::size_t end, NodeId limit, bool energy) {
  if (kin == Kinematics::small) {
    return energy ? spring_pass<Kinematics::small, kPart, true>(s, u, f, r, begin, end, limit)
                  : spring_pass<Kinematics::small, kPart, false>(s, u, f, r, begin, end, limit);
  }
  return energy ? spring_pass<Kinematics::finite, kPart, true>(s, u, f, r, begin, end, limit)
                : spring_pass<Kinematics::finite, kPart, false>(s, u, f, r, begin, end, limit);
}

}  // namespace

double add_damaged_spring_forces_range(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                                       std::span<Vec2> f, RuptureState& r, std::size_t begin, std::size_t end,
                                       NodeId limit, BandPart part, bool want_energy) {
  switch (part) {
    case BandPart::all:
      return spring_dispatch<BandPart::all>(s, kin, u, f, r, begin, end, limit, want_energy);
    case BandPart::inside:
      return spring_dispatch<BandPart::inside>(s, kin, u, f, r, begin, end, limit, want_energy);
    case BandPart::crossing:
      return spring_dispatch<BandPart::crossing>(s, kin, u, f, r, begin, end, limit, want_energy);
  }
  return 0.0;
}

double add_damaged_coupling_forces_range(const TriangleCouplingTerms& c, const SpringArrays& s, Kinematics kin,
                                         std::span<const Vec2> u, std::span<Vec2> f, RuptureState& r, std::size_t begin,
                                         std::size_t end, bool want_energy) {
  if (c.empty() || begin >= end) return 0.0;
  if (kin == Kinematics::small) {
    return want_energy ? coupling_pass<Kinematics::small, true>(c, s, u, f, r, begin, end)
                       : coupling_pass<Kinematics::small, false>(c, s, u, f, r, begin, end);
  }
  return want_energy ? coupling_pass<Kinematics::finite, true>(c, s, u, f, r, begin, end)
                     : coupling_pass<Kinematics::finite, false>(c, s, u, f, r, begin, end);
}

}  // namespace latdem
