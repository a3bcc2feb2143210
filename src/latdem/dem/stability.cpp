#include "latdem/dem/stability.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace latdem {

double node_frequency_squared_bound(const LatticeModel& model, NodeId begin, NodeId end) {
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

double max_frequency_squared_bound(const LatticeModel& model) {
  const auto all = static_cast<NodeId>(model.node_count());
  return std::min(node_frequency_squared_bound(model, 0, all), triangle_element_frequency_squared_bound(model, 0, all));
}

double triangle_frequency_squared(const std::array<double, 3>& spring, const std::array<double, 3>& coupling,
                                  const std::array<Vec2, 3>& n, const std::array<std::array<NodeId, 2>, 3>& nodes,
                                  double mu) {
  // K_t = G^T M G with G the gradient of the edges' elongations, D_t = mu I:
  // its eigenvalues are those of A = M Q, Q = G G^T / mu (3 x 3), Q_kk = 2 / mu,
  // Q_kl = (g_k . g_l) / mu at the corner the edges share (g = -n at node_i, +n at node_j).
  std::array<std::array<double, 3>, 3> M{}, Q{}, A{};
  for (std::size_t k = 0; k < 3; ++k) {
    M[k][k] = spring[k];
    const std::size_t l = (k + 1) % 3;
    M[k][l] = M[l][k] = coupling[k];
  }
  for (std::size_t k = 0; k < 3; ++k) {
    Q[k][k] = 2.0 / mu;
    for (std::size_t l = 0; l < 3; ++l) {
      if (l == k) continue;
      double q = 0.0;
      for (std::size_t a = 0; a < 2; ++a)
        for (std::size_t b = 0; b < 2; ++b)
          if (nodes[k][a] == nodes[l][b]) q += (a == b ? 1.0 : -1.0) * dot(n[k], n[l]);
      Q[k][l] = q / mu;
    }
  }
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) A[r][c] = M[r][0] * Q[0][c] + M[r][1] * Q[1][c] + M[r][2] * Q[2][c];
  // p(x) = x^3 - c1 x^2 + c2 x - c3, all its roots real (A is similar to the
  // symmetric Q^1/2 M Q^1/2): from above the largest, Newton's iterates
  // decrease to it.
  const double c1 = A[0][0] + A[1][1] + A[2][2];
  const double c2 = A[0][0] * A[1][1] - A[0][1] * A[1][0] + A[1][1] * A[2][2] - A[1][2] * A[2][1] + A[0][0] * A[2][2] -
                    A[0][2] * A[2][0];
  const double c3 = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
                    A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                    A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  double squares = 0.0;  // tr A^2 = the sum of the eigenvalues' squares
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) squares += A[r][c] * A[c][r];
  double x = std::sqrt(std::max(squares, 0.0));
  for (int iteration = 0; iteration < 200 && x > 0.0; ++iteration) {
    const double p = ((x - c1) * x + c2) * x - c3;
    const double slope = (3.0 * x - 2.0 * c1) * x + c2;
    if (!(p > 0.0) || !(slope > 0.0)) break;  // at the root, to rounding
    const double next = x - p / slope;
    if (!(next < x)) break;
    x = next;
  }
  return x * (1.0 + 1e-6);
}

bool is_springs_and_couplings_alone(const LatticeModel& model) {
  const SpringModelTerms terms = model.terms();
  return terms.couplings && !terms.area && !model.springs.has_shear();
}

double triangle_element_frequency_squared_bound(const LatticeModel& model, NodeId begin, NodeId end) {
  constexpr double none = std::numeric_limits<double>::infinity();
  const SpringArrays& s = model.springs;
  const TriangleCouplingTerms& c = model.couplings;
  if (!is_springs_and_couplings_alone(model) || c.empty() || c.edge_stiffness.size() != 3 * c.size() ||
      c.corner_mass.size() != c.size())
    return none;
  double bound = 0.0;
  for (std::size_t t = 0; t < c.size(); ++t) {
    std::array<double, 3> spring{}, coupling{};
    std::array<Vec2, 3> direction{};
    std::array<std::array<NodeId, 2>, 3> nodes{};
    bool touches = false;
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId e = c.springs[3 * t + k];
      spring[k] = c.edge_stiffness[3 * t + k];
      coupling[k] = c.coupling[3 * t + k];
      direction[k] = s.rest_direction[e];
      nodes[k] = {s.node_i[e], s.node_j[e]};
      touches = touches || (s.node_i[e] >= begin && s.node_i[e] < end) || (s.node_j[e] >= begin && s.node_j[e] < end);
    }
    if (touches)
      bound = std::max(bound, triangle_frequency_squared(spring, coupling, direction, nodes, c.corner_mass[t]));
  }
  return bound;
}

double critical_time_step(const LatticeModel& model) {
  return 2.0 / std::sqrt(max_frequency_squared_bound(model));
}

}  // namespace latdem
