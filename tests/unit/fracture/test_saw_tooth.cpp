// Rots' saw-tooth of a softening envelope (fracture/saw_tooth.hpp): the
// teeth take the spring's energy from intact to broken exactly for every
// curve and number of teeth, tooth 0 ends at the onset (the strength is
// kept), the teeth's damages and ends rise, and the saw-tooth's force
// approaches the envelope's everywhere as the teeth grow in number.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "latdem/fracture/saw_tooth.hpp"

using namespace latdem;

namespace {

constexpr SofteningCurveKind kCurves[] = {SofteningCurveKind::linear, SofteningCurveKind::bilinear,
                                          SofteningCurveKind::exponential};

/// A concrete-like spring: K = 3e6 N/m, onset 1e-6 m, energy 40 times what it holds at its onset.
constexpr double kK = 3e6, kOnset = 1e-6, kEnergyOverHeld = 40.0;

SofteningEnvelope envelope_of(SofteningCurveKind kind) {
  return SofteningEnvelope::for_energy(kind, kK, kOnset, kEnergyOverHeld * 0.5 * kK * kOnset * kOnset);
}

/// The saw-tooth's force at eta along the loading path (the largest eta so far).
double saw_tooth_force(const std::vector<SawTooth>& teeth, double eta) {
  for (const SawTooth& tooth : teeth)
    if (eta <= tooth.end) return (1.0 - tooth.damage) * kK * eta;
  return 0.0;
}

}  // namespace

TEST(SawTooth, TakesTheSpringsEnergyExactlyForEveryCurveAndNumberOfTeeth) {
  for (SofteningCurveKind kind : kCurves)
    for (int n : {2, 3, 5, 10, 20, 40}) {
      const SofteningEnvelope envelope = envelope_of(kind);
      const double e = kEnergyOverHeld * 0.5 * kK * kOnset * kOnset;
      const std::vector<SawTooth> teeth = saw_tooth(envelope, kK, n);
      EXPECT_EQ(teeth.size(), static_cast<std::size_t>(n)) << static_cast<int>(kind);
      EXPECT_NEAR(saw_tooth_energy(teeth, kK), e, 1e-12 * e) << static_cast<int>(kind) << " n " << n;
    }
}

TEST(SawTooth, KeepsTheStrengthAndRisesFromToothToTooth) {
  for (SofteningCurveKind kind : kCurves) {
    const std::vector<SawTooth> teeth = saw_tooth(envelope_of(kind), kK, 12);
    EXPECT_EQ(teeth[0].damage, 0.0);
    EXPECT_EQ(teeth[0].end, kOnset);  // the peak force K h_p: f_t
    for (std::size_t i = 1; i < teeth.size(); ++i) {
      EXPECT_GT(teeth[i].damage, teeth[i - 1].damage) << i;
      EXPECT_LT(teeth[i].damage, 1.0);
      EXPECT_GT(teeth[i].end, teeth[i - 1].end) << i;
      // The envelope's own point of that secant damage (the dynamic law's state).
      const SofteningEnvelope envelope = envelope_of(kind);
      EXPECT_EQ(envelope.damage(teeth[i].peak), teeth[i].damage);
      EXPECT_GT(teeth[i].peak, teeth[i - 1].peak);
      // No tooth's peak above the onset force: the strength is the curve's.
      EXPECT_LE((1.0 - teeth[i].damage) * kK * teeth[i].end, kK * kOnset * (1.0 + 1e-6)) << i;
    }
  }
}

TEST(SawTooth, ApproachesTheEnvelopeAsTheTeethGrowInNumber) {
  // The largest gap between the saw-tooth's force and the envelope's over
  // the whole softening range, in units of the peak force: it falls as n
  // grows, and 160 teeth follow the curve within a few per cent.
  for (SofteningCurveKind kind : kCurves) {
    const SofteningEnvelope envelope = envelope_of(kind);
    double last_gap = 2.0;
    for (int n : {5, 20, 80, 160}) {
      const std::vector<SawTooth> teeth = saw_tooth(envelope, kK, n);
      double gap = 0.0;
      for (int k = 1; k < 4000; ++k) {
        const double eta = kOnset + envelope.length * (k / 4000.0);
        const double on_envelope = (1.0 - envelope.damage(eta)) * kK * eta;
        gap = std::max(gap, std::abs(saw_tooth_force(teeth, eta) - on_envelope) / (kK * kOnset));
      }
      EXPECT_LT(gap, last_gap) << static_cast<int>(kind) << " n " << n;
      last_gap = gap;
    }
    EXPECT_LT(last_gap, 0.05) << static_cast<int>(kind);
  }
}

TEST(SawTooth, IsOneToothBreakingAtTheOnsetForABrittleSpring) {
  const SofteningEnvelope brittle{SofteningCurveKind::linear, kOnset, 0.0};
  const std::vector<SawTooth> teeth = saw_tooth(brittle, kK, 10);
  ASSERT_EQ(teeth.size(), 1u);
  EXPECT_EQ(teeth[0].end, kOnset);
  EXPECT_EQ(teeth[0].damage, 0.0);
  EXPECT_DOUBLE_EQ(saw_tooth_energy(teeth, kK), 0.5 * kK * kOnset * kOnset);
  EXPECT_THROW((void)saw_tooth(envelope_of(SofteningCurveKind::linear), kK, 1), std::invalid_argument);
}
