// The softening curves of docs/fracture.md ("Softening curves"): each falls
// from its onset force to nothing, its area fraction Phi is what the papers
// that define it give (G_F = f_t w_c Phi), and an envelope built for an
// energy e takes exactly e from intact to broken, whatever the curve.
#include <gtest/gtest.h>

#include "latdem/fracture/softening_curve.hpp"

using namespace latdem;

namespace {

constexpr SofteningCurveKind kCurves[] = {SofteningCurveKind::linear, SofteningCurveKind::bilinear,
                                          SofteningCurveKind::exponential};

/// Simpson's rule over [a, b] with n (even) intervals.
template <class F>
double simpson(F&& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int k = 1; k < n; ++k) sum += (k % 2 == 1 ? 4.0 : 2.0) * f(a + k * h);
  return sum * h / 3.0;
}

}  // namespace

TEST(SofteningCurve, EachFallsFromOneToNothingWithoutRising) {
  for (SofteningCurveKind kind : kCurves) {
    EXPECT_EQ(softening_shape(kind, 0.0), 1.0);
    EXPECT_NEAR(softening_shape(kind, 1.0 - 1e-12), 0.0, 1e-9);
    double last = 1.0;
    for (int k = 1; k <= 1000; ++k) {
      const double phi = softening_shape(kind, k / 1000.0);
      EXPECT_LE(phi, last + 1e-15) << static_cast<int>(kind) << " at " << k / 1000.0;
      EXPECT_GE(phi, -1e-15);
      last = phi;
    }
  }
}

TEST(SofteningCurve, AreaFractionsAreThoseOfThePapersThatDefineThem) {
  // Hillerborg's linear law 1/2; Petersson's bilinear G_F = f_t w_c / 3.6;
  // Cornelissen-Hordijk-Reinhardt's w_c = 5.136 G_F / f_t.
  EXPECT_DOUBLE_EQ(softening_area_fraction(SofteningCurveKind::linear), 0.5);
  EXPECT_NEAR(softening_area_fraction(SofteningCurveKind::bilinear), 1.0 / 3.6, 1e-15);
  EXPECT_NEAR(softening_area_fraction(SofteningCurveKind::exponential), 1.0 / 5.136, 1e-4 / 5.136);
  // And the closed forms are the integrals of the shapes.
  for (SofteningCurveKind kind : kCurves) {
    const double area = simpson([&](double x) { return softening_shape(kind, x); }, 0.0, 1.0, 20000);
    EXPECT_NEAR(area, softening_area_fraction(kind), 1e-9) << static_cast<int>(kind);
  }
  // Petersson's kink: f_t / 3 at w = 0.8 G_F / f_t, i.e. x = 0.8 / 3.6.
  EXPECT_NEAR(softening_shape(SofteningCurveKind::bilinear, 0.8 / 3.6), 1.0 / 3.0, 1e-15);
}

TEST(SofteningCurve, AnEnvelopeForAnEnergyTakesThatEnergyFromIntactToBroken) {
  const double K = 2.0e8, h_p = 1.0e-6;  // N/m, m: holds K h_p^2 / 2 = 1e-4 J at its onset
  for (SofteningCurveKind kind : kCurves) {
    for (double e : {2.0e-4, 1.0e-3, 5.0e-2}) {
      const SofteningEnvelope env = SofteningEnvelope::for_energy(kind, K, h_p, e);
      ASSERT_GT(env.length, 0.0);
      // The force on the envelope, (1 - D) K kappa, integrated over kappa to the break.
      const auto force = [&](double kappa) { return (1.0 - env.damage(kappa)) * K * kappa; };
      const double work = simpson(force, 0.0, h_p, 2000) + simpson(force, h_p, env.critical(), 200000);
      EXPECT_NEAR(work / e, 1.0, 1e-6) << static_cast<int>(kind) << " e = " << e;
      EXPECT_FALSE(env.breaks(env.critical() * (1.0 - 1e-12)));
      EXPECT_TRUE(env.breaks(env.critical()));
      // Damage grows with kappa and never reaches 1 before the break.
      double last = 0.0;
      for (int k = 0; k <= 1000; ++k) {
        const double D = env.damage(h_p + (env.critical() - h_p) * k / 1000.0 * (1.0 - 1e-9));
        EXPECT_GE(D, last - 1e-15);
        EXPECT_LT(D, 1.0);
        last = D;
      }
    }
  }
}

TEST(SofteningCurve, ASpringThatHoldsItsEnergyAtItsOnsetBreaksThere) {
  const SofteningEnvelope env = SofteningEnvelope::for_energy(SofteningCurveKind::linear, 1e8, 1e-6, 0.4e-4);
  EXPECT_EQ(env.length, 0.0);
  EXPECT_FALSE(env.breaks(0.999e-6));
  EXPECT_TRUE(env.breaks(1e-6));
}

TEST(SofteningCurve, BelowTheEnvelopeASpringUnloadsAlongItsSecant) {
  // Unloading keeps D(kappa): the force at h < kappa is (1 - D(kappa)) K h,
  // a line through the origin and the envelope's point at kappa.
  const double K = 1e8, h_p = 1e-6;
  const SofteningEnvelope env = SofteningEnvelope::for_energy(SofteningCurveKind::exponential, K, h_p, 1e-3);
  const double kappa = h_p + 0.3 * env.length;
  const double D = env.damage(kappa);
  const double on_envelope = K * h_p * softening_shape(env.kind, 0.3);
  EXPECT_NEAR((1.0 - D) * K * kappa, on_envelope, 1e-12 * on_envelope);
  for (double h : {0.0, 0.25 * kappa, 0.5 * kappa, kappa})
    EXPECT_NEAR((1.0 - D) * K * h, on_envelope * h / kappa, 1e-12 * on_envelope);
}
