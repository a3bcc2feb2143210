#include "latdem/dem/coupling_forces.hpp"

#include "latdem/dem/edge_elongation.hpp"

namespace latdem {
namespace {

template <Kinematics kKinematics, bool kRupture, bool kEnergy>
double coupling_pass(const TriangleCouplingTerms& c, const SpringArrays& s, std::span<const Vec2> u, std::span<Vec2> f,
                     std::span<const std::uint8_t> broken, std::size_t begin, std::size_t end) {
  double energy = 0.0;
  for (std::size_t t = begin; t < end; ++t) {
    const SpringId e[3] = {c.springs[3 * t], c.springs[3 * t + 1], c.springs[3 * t + 2]};
    if constexpr (kRupture) {
      if (broken[e[0]] | broken[e[1]] | broken[e[2]]) continue;
    }
    Vec2 direction[3];
    double h[3];
    for (int k = 0; k < 3; ++k)
      h[k] = edge_elongation<kKinematics>(s, e[k], u[s.node_j[e[k]]] - u[s.node_i[e[k]]], direction[k]);
    const double m01 = c.coupling[3 * t], m12 = c.coupling[3 * t + 1], m20 = c.coupling[3 * t + 2];
    const double axial[3] = {m01 * h[1] + m20 * h[2], m01 * h[0] + m12 * h[2], m12 * h[1] + m20 * h[0]};
    for (int k = 0; k < 3; ++k) {
      // Tension (axial > 0) pulls node i toward node j.
      const Vec2 force_on_i = axial[k] * direction[k];
      f[s.node_i[e[k]]] += force_on_i;
      f[s.node_j[e[k]]] -= force_on_i;
    }
    if constexpr (kEnergy) energy += m01 * h[0] * h[1] + m12 * h[1] * h[2] + m20 * h[2] * h[0];
  }
  return energy;
}

template <bool kRupture, bool kEnergy>
double dispatch(const TriangleCouplingTerms& c, const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                std::span<Vec2> f, std::span<const std::uint8_t> broken, std::size_t begin, std::size_t end) {
  return kin == Kinematics::small
             ? coupling_pass<Kinematics::small, kRupture, kEnergy>(c, s, u, f, broken, begin, end)
             : coupling_pass<Kinematics::finite, kRupture, kEnergy>(c, s, u, f, broken, begin, end);
}

}  // namespace

double add_coupling_forces_range(const TriangleCouplingTerms& c, const SpringArrays& s, Kinematics kin,
                                 std::span<const Vec2> u, std::span<Vec2> f, std::span<const std::uint8_t> broken,
                                 std::size_t begin, std::size_t end, bool want_energy) {
  if (c.empty() || begin >= end) return 0.0;
  if (broken.empty()) {
    return want_energy ? dispatch<false, true>(c, s, kin, u, f, broken, begin, end)
                       : dispatch<false, false>(c, s, kin, u, f, broken, begin, end);
  }
  return want_energy ? dispatch<true, true>(c, s, kin, u, f, broken, begin, end)
                     : dispatch<true, false>(c, s, kin, u, f, broken, begin, end);
}

}  // namespace latdem
