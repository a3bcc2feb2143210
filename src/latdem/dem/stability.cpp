#include "latdem/dem/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace latdem {

double max_frequency_squared_bound(const LatticeModel& model) {
  return max_frequency_squared_bound(model, 0, static_cast<NodeId>(model.node_count()));
}

double max_frequency_squared_bound(const LatticeModel& model, NodeId begin, NodeId end) {
  const SpringArrays& s = model.springs;
  // Edge couplings: 2 M_kl h_k h_l <= |M_kl| (h_k^2 + h_l^2), so they weigh
  // on the bound as springs of |M_kl| on both edges.
  std::vector<double> coupling_extra(s.size(), 0.0);
  const TriangleCouplingTerms& couplings = model.couplings;
  for (std::size_t t = 0; t < couplings.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      const double m = std::abs(couplings.coupling[3 * t + k]);
      coupling_extra[couplings.springs[3 * t + k]] += m;
      coupling_extra[couplings.springs[3 * t + (k + 1) % 3]] += m;
    }
  }
  std::vector<std::array<double, 3>> block(model.node_count(), {0.0, 0.0, 0.0});  // xx, xy, yy
  for (std::size_t e = 0; e < s.size(); ++e) {
    const Vec2 n = s.rest_direction[e];
    const Vec2 t = perpendicular(n);
    const double kn = std::abs(s.stiffness_normal[e]) + coupling_extra[e];
    const double ks = s.has_shear() ? std::abs(s.stiffness_shear[e]) : 0.0;
    const std::array<double, 3> k = {kn * n.x * n.x + ks * t.x * t.x, kn * n.x * n.y + ks * t.x * t.y,
                                     kn * n.y * n.y + ks * t.y * t.y};
    for (NodeId a : {s.node_i[e], s.node_j[e]})
      for (int c = 0; c < 3; ++c) block[a][c] += 2.0 * k[c];
  }
  // Area terms: u^T K_A u = (C / A0) (sum_a g_a . u_a)^2 <= 3 (C / A0) sum_a |g_a|^2 |u_a|^2
  // (Cauchy-Schwarz) when C > 0; a negative C only lowers the spectrum.
  std::vector<double> area_extra(model.node_count(), 0.0);
  const TriangleAreaTerms& area = model.area;
  for (std::size_t t = 0; t < area.size(); ++t) {
    if (area.stiffness[t] <= 0.0) continue;
    const NodeId n[3] = {area.nodes[3 * t], area.nodes[3 * t + 1], area.nodes[3 * t + 2]};
    for (int k = 0; k < 3; ++k) {
      const Vec2 opposite = model.reference_position[n[(k + 2) % 3]] - model.reference_position[n[(k + 1) % 3]];
      const double g2 = 0.25 * dot(opposite, opposite);
      area_extra[n[k]] += 3.0 * area.stiffness[t] / area.rest_area[t] * g2;
    }
  }
  double bound = 0.0;
  for (std::size_t a = begin; a < end; ++a) {
    const auto [xx, xy, yy] = block[a];
    const double largest = 0.5 * (xx + yy) + std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
    bound = std::max(bound, (largest + area_extra[a]) * model.inverse_mass[a]);
  }
  return bound;
}

double critical_time_step(const LatticeModel& model) {
  return 2.0 / std::sqrt(max_frequency_squared_bound(model));
}

}  // namespace latdem
