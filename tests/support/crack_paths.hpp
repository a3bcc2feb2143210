#pragma once
// Break sequences for crack tests: the springs a straight cut crosses.
#include <algorithm>
#include <utility>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/hex_lattice.hpp"

namespace latdem::test {

/// The springs the segment from a to b crosses, in the order it crosses them.
template <class Lattice>
std::vector<SpringId> springs_along(const Lattice& l, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  std::vector<std::pair<double, SpringId>> hits;
  for (SpringId s = 0; s < l.spring_i.size(); ++s) {
    const Vec2 p = l.position[l.spring_i[s]], e = l.position[l.spring_j[s]] - p;
    const double den = cross(d, e);
    if (den == 0.0) continue;
    const double t = cross(p - a, e) / den, u = cross(p - a, d) / den;
    if (t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0) hits.push_back({t, s});
  }
  std::sort(hits.begin(), hits.end());
  std::vector<SpringId> springs;
  for (const auto& [t, s] : hits) springs.push_back(s);
  return springs;
}

}  // namespace latdem::test
