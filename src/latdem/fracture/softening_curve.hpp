#pragma once
// The softening curves of a damaged connection element (docs/fracture.md,
// "Softening curves"): past its onset a spring's tension follows an
// envelope that falls from its onset force to nothing, in the equivalent
// elongation eta that drives its damage (dem/triangle_damage.hpp),
//
//   F(eta) = K eta                            for eta <= h_p,
//   F(eta) = K h_p phi((eta - h_p) / delta)   for h_p <= eta <= h_p + delta,
//
// phi(0) = 1, phi(1) = 0, and below the envelope the spring unloads and
// reloads along its secant, F = (1 - D) K eta, with the damage
// D(kappa) = 1 - F(kappa) / (K kappa) a function of the largest eta reached
// (so damage never heals). The energy a spring takes from intact to broken
// is the area under the whole envelope,
//
//   e = K h_p^2 / 2 + K h_p delta Phi,   Phi = integral of phi over [0, 1],
//
// which sets delta for a spring given its share e of G_F
// (fracture_energy.hpp): delta = (e - K h_p^2 / 2) / (K h_p Phi).
//
// The curves, in the crack opening w they are written in for concrete
// (w_c the opening where the stress is gone, x = w / w_c):
// - linear: phi = 1 - x, Phi = 1/2 (Hillerborg, Modeer & Petersson 1976);
// - bilinear (Petersson 1981): from f_t down to f_t / 3 at x = 2/9
//   (w = 0.8 G_F / f_t), then to nothing at x = 1 (w_c = 3.6 G_F / f_t):
//   Phi = 1 / 3.6;
// - exponential (Cornelissen, Hordijk & Reinhardt 1986):
//   phi = (1 + (c1 x)^3) exp(-c2 x) - x (1 + c1^3) exp(-c2), c1 = 3,
//   c2 = 6.93: Phi = 1 / 5.136 (w_c = 5.136 G_F / f_t).
// Each is written with IEEE basic operations and core/counter_rng.hpp's
// exp alone, so a damage is the same bits on every machine.
#include <stdexcept>

#include "latdem/core/counter_rng.hpp"

namespace latdem {

enum class SofteningCurveKind { linear, bilinear, exponential };

namespace softening_curve_detail {
inline constexpr double kBilinearKink = 2.0 / 9.0;  ///< x of Petersson's kink
inline constexpr double kBilinearKinkStress = 1.0 / 3.0;
inline constexpr double kC1 = 3.0, kC2 = 6.93;  ///< Cornelissen, Hordijk & Reinhardt
}  // namespace softening_curve_detail

/// phi(x) for x in [0, 1]: the envelope's force over its onset force.
inline double softening_shape(SofteningCurveKind kind, double x) {
  using namespace softening_curve_detail;
  if (x <= 0.0) return 1.0;
  if (x >= 1.0) return 0.0;
  switch (kind) {
    case SofteningCurveKind::linear:
      return 1.0 - x;
    case SofteningCurveKind::bilinear:
      return x <= kBilinearKink ? 1.0 - (1.0 - kBilinearKinkStress) * (x / kBilinearKink)
                                : kBilinearKinkStress * ((1.0 - x) / (1.0 - kBilinearKink));
    case SofteningCurveKind::exponential: {
      const double c1x = kC1 * x;
      return (1.0 + c1x * c1x * c1x) * portable_exp(-kC2 * x) - x * (1.0 + kC1 * kC1 * kC1) * portable_exp(-kC2);
    }
  }
  throw std::logic_error("unknown softening curve");
}

/// Phi, the integral of phi over [0, 1], in closed form.
inline double softening_area_fraction(SofteningCurveKind kind) {
  using namespace softening_curve_detail;
  switch (kind) {
    case SofteningCurveKind::linear:
      return 0.5;
    case SofteningCurveKind::bilinear:
      return 0.5 * kBilinearKink * (1.0 + kBilinearKinkStress) + 0.5 * (1.0 - kBilinearKink) * kBilinearKinkStress;
    case SofteningCurveKind::exponential: {
      // int_0^1 e^{-c x} = (1 - e^{-c}) / c; int_0^1 x^3 e^{-c x} = (6 - e^{-c}(c^3 + 3c^2 + 6c + 6)) / c^4.
      const double c = kC2, ec = portable_exp(-c);
      const double cubic = (6.0 - ec * (((c + 3.0) * c + 6.0) * c + 6.0)) / (c * c * c * c);
      return (1.0 - ec) / c + kC1 * kC1 * kC1 * cubic - 0.5 * (1.0 + kC1 * kC1 * kC1) * ec;
    }
  }
  throw std::logic_error("unknown softening curve");
}

/// One spring's envelope: its curve, onset h_p and softening length delta.
struct SofteningEnvelope {
  SofteningCurveKind kind = SofteningCurveKind::linear;
  double onset = 0.0;   ///< h_p, m: where damage starts
  double length = 0.0;  ///< delta, m: from h_p to where the force is gone (0: brittle at the onset)

  /// The envelope of a spring of stiffness K (N/m) that starts to soften at
  /// h_p (m) and takes e (J) from intact to broken. delta is 0 where e is
  /// no more than the K h_p^2 / 2 it holds at its onset: it breaks there.
  static SofteningEnvelope for_energy(SofteningCurveKind kind, double stiffness, double onset, double energy) {
    const double held = 0.5 * stiffness * onset * onset;
    const double length = energy > held ? (energy - held) / (stiffness * onset * softening_area_fraction(kind)) : 0.0;
    return {kind, onset, length};
  }
  [[nodiscard]] double critical() const { return onset + length; }
  /// D(kappa) in [0, 1): 0 up to h_p, then (1 - D) K kappa on the envelope.
  /// Callers break the spring at kappa >= critical() instead.
  [[nodiscard]] double damage(double kappa) const {
    if (kappa <= onset) return 0.0;
    return 1.0 - (onset / kappa) * softening_shape(kind, (kappa - onset) / length);
  }
  [[nodiscard]] bool breaks(double kappa) const { return length <= 0.0 ? kappa >= onset : kappa >= critical(); }
};

}  // namespace latdem
