#include "latdem/dem/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace latdem {

double max_frequency_squared_bound(const LatticeModel& model) {
  const SpringArrays& s = model.springs;
  const std::size_t n = model.node_count();
  // Per node: the diagonal 2x2 block (summed before taking magnitudes, which
  // is what keeps the bound tight) and the off-diagonal absolute row sums.
  std::vector<std::array<double, 3>> diagonal(n, {0.0, 0.0, 0.0});  // xx, xy, yy
  std::vector<std::array<double, 2>> off_rows(n, {0.0, 0.0});
  for (std::size_t e = 0; e < s.size(); ++e) {
    const Vec2 nn = s.rest_direction[e];
    const Vec2 t = perpendicular(nn);
    const double kn = s.stiffness_normal[e];
    const double ks = s.has_shear() ? std::abs(s.stiffness_shear[e]) : 0.0;
    const double kxx = kn * nn.x * nn.x + ks * t.x * t.x;
    const double kxy = kn * nn.x * nn.y + ks * t.x * t.y;
    const double kyy = kn * nn.y * nn.y + ks * t.y * t.y;
    const NodeId i = s.node_i[e];
    const NodeId j = s.node_j[e];
    const double scale = 1.0 / std::sqrt(model.mass[i] * model.mass[j]);
    for (NodeId a : {i, j}) {
      diagonal[a][0] += kxx;
      diagonal[a][1] += kxy;
      diagonal[a][2] += kyy;
      off_rows[a][0] += scale * (std::abs(kxx) + std::abs(kxy));
      off_rows[a][1] += scale * (std::abs(kxy) + std::abs(kyy));
    }
  }
  double bound = 0.0;
  for (std::size_t a = 0; a < n; ++a) {
    const double inv_m = model.inverse_mass[a];
    const double row_x = inv_m * (std::abs(diagonal[a][0]) + std::abs(diagonal[a][1])) + off_rows[a][0];
    const double row_y = inv_m * (std::abs(diagonal[a][1]) + std::abs(diagonal[a][2])) + off_rows[a][1];
    bound = std::max({bound, row_x, row_y});
  }
  return bound;
}

double critical_time_step(const LatticeModel& model) { return 2.0 / std::sqrt(max_frequency_squared_bound(model)); }

}  // namespace latdem
