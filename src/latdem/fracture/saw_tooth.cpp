#include "latdem/fracture/saw_tooth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace latdem {

namespace {

/// The envelope in units of the onset: elongation eta / h_p, force F / (K h_p).
struct ScaledEnvelope {
  SofteningCurveKind kind;
  double length;  ///< delta / h_p
  [[nodiscard]] double force(double eta) const { return softening_shape(kind, (eta - 1.0) / length); }
  [[nodiscard]] double critical() const { return 1.0 + length; }
};

/// [low, high] halved to the last bit about where `below` turns false (it
/// holds at low, not at high): the last point where it holds, and the first where not.
template <class Below>
std::pair<double, double> bisect(double low, double high, Below&& below) {
  for (int k = 0; k < 200; ++k) {
    const double middle = 0.5 * (low + high);
    if (middle <= low || middle >= high) break;
    (below(middle) ? low : high) = middle;
  }
  return {low, high};
}

/// x >= from where F(x) / x = q, by bisection to the last bit.
double secant_point_by_bisection(const ScaledEnvelope& envelope, double from, double q) {
  return bisect(from, envelope.critical(), [&](double x) { return envelope.force(x) > q * x; }).second;
}

/// The same where the curve is straight lines (linear, bilinear): on a
/// line F = alpha + beta x, F / x = q at x = alpha / (q - beta).
double secant_point_on_lines(const ScaledEnvelope& envelope, double from, double q) {
  using namespace softening_curve_detail;
  const double r = envelope.length;
  // The lines in eta: F = 1 - (1 - F_k) (eta - 1) / (k r) to the kink, then F_k (1 + r - eta) / ((1 - k) r).
  const bool bilinear = envelope.kind == SofteningCurveKind::bilinear;
  const double kink = bilinear ? 1.0 + kBilinearKink * r : envelope.critical();
  const double kink_force = bilinear ? kBilinearKinkStress : 0.0;
  const bool before_kink = from < kink && kink_force <= q * kink;  // F / x at the kink already below q
  double alpha = 0.0, beta = 0.0;
  if (!bilinear) {
    alpha = 1.0 + 1.0 / r, beta = -1.0 / r;
  } else if (before_kink) {
    const double slope = (1.0 - kBilinearKinkStress) / (kBilinearKink * r);
    alpha = 1.0 + slope, beta = -slope;
  } else {
    const double slope = kBilinearKinkStress / ((1.0 - kBilinearKink) * r);
    alpha = slope * (1.0 + r), beta = -slope;
  }
  return std::max(from, std::min(alpha / (q - beta), envelope.critical()));
}

/// The points whose every jump drops the force by rho: from eta_i the next
/// eta where the next point's secant leaves F(eta_i) - rho at eta_i; up to
/// `most` + 1 of them (enough to tell that rho gives too many).
std::vector<double> points_for_drop(const ScaledEnvelope& envelope, double rho, std::size_t most) {
  std::vector<double> points = {1.0};
  while (points.size() <= most) {
    const double eta = points.back(), force = envelope.force(eta);
    if (force <= rho) break;  // the next jump breaks it
    // The next point x: its secant F(x) / x is q = (F(eta) - rho) / eta.
    // F(x) / x falls from F(eta) / eta at x = eta to 0 at the envelope's end.
    const double q = (force - rho) / eta;
    points.push_back(envelope.kind == SofteningCurveKind::exponential ? secant_point_by_bisection(envelope, eta, q)
                                                                      : secant_point_on_lines(envelope, eta, q));
  }
  return points;
}

/// The n (or fewer) points of the least equal drop.
std::vector<double> points_of(const ScaledEnvelope& envelope, std::size_t n) {
  // The count falls as rho grows (rho = 1: one point).
  double low = 0.0, high = 1.0;
  for (int k = 0; k < 60 && high - low > 1e-11 * high; ++k) {
    const double middle = 0.5 * (low + high);
    (points_for_drop(envelope, middle, n).size() <= n ? high : low) = middle;
  }
  return points_for_drop(envelope, high, n);
}

/// What the jumps at the points release, in units of K h_p^2 / 2.
double released_at(const ScaledEnvelope& envelope, const std::vector<double>& points) {
  double released = 0.0, damage = 0.0;  // the intact tooth's
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double next = i + 1 < points.size() ? 1.0 - envelope.force(points[i + 1]) / points[i + 1] : 1.0;
    released += points[i] * points[i] * (next - damage);
    damage = next;
  }
  return released;
}

}  // namespace

std::vector<SawTooth> saw_tooth(const SofteningEnvelope& envelope, double K, int teeth) {
  const double h_p = envelope.onset;
  if (!(envelope.length > 0.0) || !(h_p > 0.0)) return {SawTooth{h_p, 0.0, 0.0}};
  if (teeth < 2) throw std::invalid_argument("a softening saw-tooth needs 2 teeth at least: one breaks at the onset");
  const auto n = static_cast<std::size_t>(teeth);
  // The stretch: the least delta' >= delta whose teeth release e, by the
  // Illinois rule on a bracket the released energy (rising with delta')
  // crosses e in; each try a fixed sequence of IEEE operations.
  const double wanted = 1.0 + 2.0 * (envelope.length / h_p) * softening_area_fraction(envelope.kind);
  const auto miss = [&](double length) {
    const ScaledEnvelope stretched{envelope.kind, length};
    return released_at(stretched, points_of(stretched, n)) - wanted;
  };
  double a = envelope.length / h_p, b = 2.0 * a;
  double fa = miss(a), fb = miss(b);
  for (int k = 0; k < 60 && fb < 0.0; ++k) a = b, fa = fb, b *= 2.0, fb = miss(b);
  double length = b;
  if (fa < 0.0) {
    int side = 0;
    for (int k = 0; k < 100; ++k) {
      const double c = b - fb * (b - a) / (fb - fa);
      const double fc = miss(c);
      length = c;
      // The last tooth takes up what is left of e below: the stretch needs
      // only to be near, and the released energy's own round-off is 1e-13.
      if (std::abs(fc) <= 1e-10 * wanted || std::abs(b - a) <= 1e-12 * b) break;
      if ((fc < 0.0) == (fb < 0.0)) {
        b = c, fb = fc;
        if (side == -1) fa *= 0.5;
        side = -1;
      } else {
        a = c, fa = fc;
        if (side == 1) fb *= 0.5;
        side = 1;
      }
    }
  } else {
    length = a;  // the curve's own teeth take e already (a tooth breaking at once)
  }
  const ScaledEnvelope stretched{envelope.kind, length};
  const std::vector<double> points = points_of(stretched, n);
  std::vector<SawTooth> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    out[i].end = h_p * points[i];
    if (i == 0) continue;
    // The envelope's own elongation of the same secant damage: its damage
    // rises from 0 at h_p to 1 at its end.
    const double wanted_damage = 1.0 - stretched.force(points[i]) / points[i];
    out[i].peak =
        bisect(h_p, envelope.critical(), [&](double eta) { return envelope.damage(eta) < wanted_damage; }).first;
    out[i].damage = envelope.damage(out[i].peak);
  }
  // The last tooth's end takes up what the root leaves of e, to round-off.
  const std::size_t last = out.size() - 1;
  double before_last = 0.0;
  for (std::size_t i = 0; i < last; ++i) before_last += saw_tooth_jump(out, i, K);
  const double energy = 0.5 * K * h_p * h_p * wanted;
  if (energy > before_last) out[last].end = std::sqrt((energy - before_last) / (0.5 * K * (1.0 - out[last].damage)));
  return out;
}

double saw_tooth_jump(std::span<const SawTooth> teeth, std::size_t i, double K) {
  const double next = i + 1 < teeth.size() ? teeth[i + 1].damage : 1.0;
  return 0.5 * K * teeth[i].end * teeth[i].end * (next - teeth[i].damage);
}

double saw_tooth_energy(std::span<const SawTooth> teeth, double K) {
  double energy = 0.0;
  for (std::size_t i = 0; i < teeth.size(); ++i) energy += saw_tooth_jump(teeth, i, K);
  return energy;
}

}  // namespace latdem
