#include "latdem/dem/area_forces.hpp"

namespace latdem {
namespace {

/// dA/dx of the three corners of the counter-clockwise triangle (p0, p1, p2).
inline void area_gradients(Vec2 p0, Vec2 p1, Vec2 p2, Vec2 g[3]) {
  g[0] = {0.5 * (p1.y - p2.y), 0.5 * (p2.x - p1.x)};
  g[1] = {0.5 * (p2.y - p0.y), 0.5 * (p0.x - p2.x)};
  g[2] = {0.5 * (p0.y - p1.y), 0.5 * (p1.x - p0.x)};
}

template <Kinematics kKinematics, bool kRupture, bool kEnergy>
double area_pass(const TriangleAreaTerms& a, const std::vector<Vec2>& X, std::span<const Vec2> u, std::span<Vec2> f,
                 std::span<const std::uint8_t> broken, std::size_t begin, std::size_t end) {
  double energy = 0.0;
  for (std::size_t t = begin; t < end; ++t) {
    if constexpr (kRupture) {
      if (broken[a.springs[3 * t]] | broken[a.springs[3 * t + 1]] | broken[a.springs[3 * t + 2]]) continue;
    }
    const NodeId n0 = a.nodes[3 * t], n1 = a.nodes[3 * t + 1], n2 = a.nodes[3 * t + 2];
    Vec2 g[3];
    double dA;
    if constexpr (kKinematics == Kinematics::small) {
      area_gradients(X[n0], X[n1], X[n2], g);
      dA = dot(g[0], u[n0]) + dot(g[1], u[n1]) + dot(g[2], u[n2]);
    } else {
      const Vec2 p0 = X[n0] + u[n0], p1 = X[n1] + u[n1], p2 = X[n2] + u[n2];
      area_gradients(p0, p1, p2, g);
      dA = 0.5 * cross(p1 - p0, p2 - p0) - a.rest_area[t];
    }
    const double scale = -a.stiffness[t] * dA / a.rest_area[t];
    f[n0] += scale * g[0];
    f[n1] += scale * g[1];
    f[n2] += scale * g[2];
    if constexpr (kEnergy) energy += 0.5 * a.stiffness[t] * dA * dA / a.rest_area[t];
  }
  return energy;
}

template <bool kRupture, bool kEnergy>
double dispatch(const TriangleAreaTerms& a, const std::vector<Vec2>& X, Kinematics kin, std::span<const Vec2> u,
                std::span<Vec2> f, std::span<const std::uint8_t> broken, std::size_t begin, std::size_t end) {
  return kin == Kinematics::small ? area_pass<Kinematics::small, kRupture, kEnergy>(a, X, u, f, broken, begin, end)
                                  : area_pass<Kinematics::finite, kRupture, kEnergy>(a, X, u, f, broken, begin, end);
}

}  // namespace

double add_area_forces_range(const TriangleAreaTerms& a, const std::vector<Vec2>& X, Kinematics kin,
                             std::span<const Vec2> u, std::span<Vec2> f, std::span<const std::uint8_t> broken,
                             std::size_t begin, std::size_t end, bool want_energy) {
  if (a.empty() || begin >= end) return 0.0;
  if (broken.empty()) {
    return want_energy ? dispatch<false, true>(a, X, kin, u, f, broken, begin, end)
                       : dispatch<false, false>(a, X, kin, u, f, broken, begin, end);
  }
  return want_energy ? dispatch<true, true>(a, X, kin, u, f, broken, begin, end)
                     : dispatch<true, false>(a, X, kin, u, f, broken, begin, end);
}

double add_area_forces(const TriangleAreaTerms& a, const std::vector<Vec2>& X, Kinematics kin, std::span<const Vec2> u,
                       std::span<Vec2> f, std::span<const std::uint8_t> broken, bool want_energy) {
  return add_area_forces_range(a, X, kin, u, f, broken, 0, a.size(), want_energy);
}

}  // namespace latdem
