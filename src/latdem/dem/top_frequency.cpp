#include "latdem/dem/top_frequency.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "latdem/core/counter_rng.hpp"
#include "latdem/dem/stability.hpp"

namespace latdem {

namespace {

/// y = M^-1/2 K M^-1/2 x for x, y of 2 entries per particle (x then y);
/// h and edge_force are scratch of one entry per spring.
void apply_scaled_stiffness(const LatticeModel& model, const std::vector<double>& inverse_root_mass,
                            const std::vector<double>& x, std::vector<double>& y, std::vector<double>& h,
                            std::vector<double>& edge_force) {
  const SpringArrays& s = model.springs;
  const TriangleCouplingTerms& c = model.couplings;
  for (std::size_t e = 0; e < s.size(); ++e) {
    const NodeId i = s.node_i[e], j = s.node_j[e];
    const Vec2 n = s.rest_direction[e];
    const double dx = x[2 * j] * inverse_root_mass[j] - x[2 * i] * inverse_root_mass[i];
    const double dy = x[2 * j + 1] * inverse_root_mass[j] - x[2 * i + 1] * inverse_root_mass[i];
    h[e] = n.x * dx + n.y * dy;
    edge_force[e] = s.stiffness_normal[e] * h[e];
  }
  // Coupling M_kl h_k h_l adds M_kl h_l to edge k's force and M_kl h_k to edge l's.
  for (std::size_t t = 0; t < c.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId a = c.springs[3 * t + k], b = c.springs[3 * t + (k + 1) % 3];
      const double m = c.coupling[3 * t + k];
      edge_force[a] += m * h[b];
      edge_force[b] += m * h[a];
    }
  }
  std::fill(y.begin(), y.end(), 0.0);
  for (std::size_t e = 0; e < s.size(); ++e) {
    const NodeId i = s.node_i[e], j = s.node_j[e];
    const Vec2 n = s.rest_direction[e];
    const double fx = edge_force[e] * n.x, fy = edge_force[e] * n.y;
    y[2 * j] += fx;
    y[2 * j + 1] += fy;
    y[2 * i] -= fx;
    y[2 * i + 1] -= fy;
  }
  for (std::size_t a = 0; a < inverse_root_mass.size(); ++a) {
    y[2 * a] *= inverse_root_mass[a];
    y[2 * a + 1] *= inverse_root_mass[a];
  }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += a[k] * b[k];
  return sum;
}

/// The number of eigenvalues of the symmetric tridiagonal T (diagonal
/// alpha, off-diagonal beta[1..]) below x: the sign changes of its Sturm
/// sequence (the pivots of T - x I's LDL^T).
int eigenvalues_below(const std::vector<double>& alpha, const std::vector<double>& beta, double x) {
  int count = 0;
  double pivot = 1.0;
  for (std::size_t k = 0; k < alpha.size(); ++k) {
    const double b2 = k == 0 ? 0.0 : beta[k] * beta[k];
    pivot = alpha[k] - x - (k == 0 ? 0.0 : b2 / pivot);
    if (pivot == 0.0) pivot = -1e-300;  // x on an eigenvalue of a leading block: count it below
    if (pivot < 0.0) ++count;
  }
  return count;
}

/// T's largest eigenvalue, from above: bisection on Sturm counts to the
/// last bit, the upper end of the final interval.
double largest_eigenvalue(const std::vector<double>& alpha, const std::vector<double>& beta) {
  double lo = 0.0, hi = 0.0;
  for (std::size_t k = 0; k < alpha.size(); ++k) {
    const double radius = (k == 0 ? 0.0 : std::abs(beta[k])) + (k + 1 < alpha.size() ? std::abs(beta[k + 1]) : 0.0);
    hi = std::max(hi, alpha[k] + radius);
    lo = std::min(lo, alpha[k] - radius);
  }
  const int n = static_cast<int>(alpha.size());
  for (int iteration = 0; iteration < 2100; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (eigenvalues_below(alpha, beta, mid) == n ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

int lanczos_steps_for(std::size_t order, double relative_error, double failure_probability) {
  if (!(relative_error > 0.0 && relative_error < 1.0) || !(failure_probability > 0.0 && failure_probability < 1.0))
    throw std::invalid_argument("Lanczos: the relative error and the failure probability must be in (0, 1)");
  // 1.648 sqrt(N) exp(-sqrt(delta) (2 k - 1)) <= p.
  const double exponent = portable_log(1.648 * std::sqrt(static_cast<double>(order)) / failure_probability);
  return static_cast<int>(std::ceil(0.5 * (exponent / std::sqrt(relative_error) + 1.0)));
}

namespace {

/// Lanczos on a matrix of order `order` (2 entries a particle of the whole
/// lattice) that `apply` multiplies a whole vector by.
template <class Apply>
TopFrequencyEstimate lanczos_top(std::size_t order, double relative_error, double failure_probability,
                                 const Apply& apply) {
  const int steps = std::min(lanczos_steps_for(order, relative_error, failure_probability), static_cast<int>(order));
  // A Gaussian start vector (Marsaglia's polar method on the counter generator's uniforms).
  std::vector<double> v(order), previous(order, 0.0), w(order);
  constexpr std::uint64_t kSeed = 0x1a2c705;  // any fixed seed: the estimate's bits are part of a run's
  for (std::size_t k = 0; k < order; k += 2) {
    for (std::uint64_t draw = 0;; draw += 2) {
      const double a = 2.0 * counter_uniform(kSeed, k, draw) - 1.0, b = 2.0 * counter_uniform(kSeed, k, draw + 1) - 1.0;
      const double r2 = a * a + b * b;
      if (r2 >= 1.0 || r2 == 0.0) continue;
      const double scale = std::sqrt(-2.0 * portable_log(r2) / r2);
      v[k] = a * scale;
      if (k + 1 < order) v[k + 1] = b * scale;
      break;
    }
  }
  const double norm0 = std::sqrt(dot(v, v));
  for (double& x : v) x /= norm0;

  std::vector<double> alpha, beta{0.0};
  double beta_k = 0.0;
  for (int k = 0; k < steps; ++k) {
    apply(v, w);
    for (std::size_t a = 0; a < order; ++a) w[a] -= beta_k * previous[a];
    const double alpha_k = dot(w, v);
    for (std::size_t a = 0; a < order; ++a) w[a] -= alpha_k * v[a];
    alpha.push_back(alpha_k);
    beta_k = std::sqrt(dot(w, w));
    // The Krylov space closed (an invariant subspace): T's eigenvalues are A's.
    if (!(beta_k > 1e-14 * std::abs(alpha_k))) break;
    beta.push_back(beta_k);
    for (std::size_t a = 0; a < order; ++a) {
      previous[a] = v[a];
      v[a] = w[a] / beta_k;
    }
  }
  beta.resize(alpha.size());
  TopFrequencyEstimate e;
  e.steps = static_cast<int>(alpha.size());
  e.ritz = largest_eigenvalue(alpha, beta);
  e.bound = e.ritz / (1.0 - relative_error);
  return e;
}

std::vector<double> inverse_root_masses(const LatticeModel& model) {
  if (!is_springs_and_couplings_alone(model))
    throw std::invalid_argument("the Lanczos estimate is for central springs with edge couplings (triangle_springs)");
  std::vector<double> inverse_root_mass(model.node_count());
  for (std::size_t a = 0; a < inverse_root_mass.size(); ++a) inverse_root_mass[a] = 1.0 / std::sqrt(model.mass[a]);
  return inverse_root_mass;
}

}  // namespace

TopFrequencyEstimate estimate_top_frequency_squared(const LatticeModel& model, double relative_error,
                                                    double failure_probability) {
  const std::vector<double> inverse_root_mass = inverse_root_masses(model);
  std::vector<double> h(model.springs.size()), edge_force(model.springs.size());
  return lanczos_top(2 * model.node_count(), relative_error, failure_probability,
                     [&](const std::vector<double>& v, std::vector<double>& w) {
                       apply_scaled_stiffness(model, inverse_root_mass, v, w, h, edge_force);
                     });
}

TopFrequencyEstimate estimate_top_frequency_squared(const LatticeModel& window, const WindowOfWhole& of,
                                                    double relative_error, double failure_probability) {
  const std::vector<double> inverse_root_mass = inverse_root_masses(window);
  const std::size_t held = 2 * window.node_count();
  if (!(of.own_begin <= of.own_end && of.own_end <= window.node_count()) ||
      of.node_begin + window.node_count() > of.whole_nodes)
    throw std::invalid_argument("the Lanczos estimate's window does not lie in the whole lattice");
  std::vector<double> h(window.springs.size()), edge_force(window.springs.size()), x(held), y(held);
  return lanczos_top(2 * of.whole_nodes, relative_error, failure_probability,
                     [&](const std::vector<double>& v, std::vector<double>& w) {
                       const auto first = v.begin() + 2 * static_cast<std::ptrdiff_t>(of.node_begin);
                       std::copy(first, first + static_cast<std::ptrdiff_t>(held), x.begin());
                       apply_scaled_stiffness(window, inverse_root_mass, x, y, h, edge_force);
                       of.gather(std::span<const double>(y).subspan(2 * of.own_begin, 2 * (of.own_end - of.own_begin)),
                                 w);
                     });
}

}  // namespace latdem
