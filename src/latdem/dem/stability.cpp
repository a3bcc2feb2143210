#include "latdem/dem/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace latdem {

double max_frequency_squared_bound(const LatticeModel& model) {
  const SpringArrays& s = model.springs;
  std::vector<std::array<double, 3>> block(model.node_count(), {0.0, 0.0, 0.0});  // xx, xy, yy
  for (std::size_t e = 0; e < s.size(); ++e) {
    const Vec2 n = s.rest_direction[e];
    const Vec2 t = perpendicular(n);
    const double kn = s.stiffness_normal[e];
    const double ks = s.has_shear() ? std::abs(s.stiffness_shear[e]) : 0.0;
    const std::array<double, 3> k = {kn * n.x * n.x + ks * t.x * t.x, kn * n.x * n.y + ks * t.x * t.y,
                                     kn * n.y * n.y + ks * t.y * t.y};
    for (NodeId a : {s.node_i[e], s.node_j[e]})
      for (int c = 0; c < 3; ++c) block[a][c] += 2.0 * k[c];
  }
  double bound = 0.0;
  for (std::size_t a = 0; a < block.size(); ++a) {
    const auto [xx, xy, yy] = block[a];
    const double largest = 0.5 * (xx + yy) + std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
    bound = std::max(bound, largest * model.inverse_mass[a]);
  }
  return bound;
}

double critical_time_step(const LatticeModel& model) { return 2.0 / std::sqrt(max_frequency_squared_bound(model)); }

}  // namespace latdem
