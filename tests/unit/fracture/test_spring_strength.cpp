// Random strengths (docs/model.md section 5): the counter-based generator is a pure
// function of (seed, spring id), bitwise the same everywhere, and the drawn
// strengths have the mean, deviation and bounds asked for.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/core/counter_rng.hpp"
#include "latdem/fracture/spring_strength.hpp"

using namespace latdem;

namespace {

struct Moments {
  double mean = 0.0, sd = 0.0, min = 1e300, max = -1e300;
};

Moments moments(const std::vector<double>& x) {
  Moments m;
  for (double v : x) {
    m.mean += v;
    m.min = std::min(m.min, v);
    m.max = std::max(m.max, v);
  }
  m.mean /= static_cast<double>(x.size());
  for (double v : x) m.sd += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(m.sd / static_cast<double>(x.size() - 1));
  return m;
}

}  // namespace

TEST(PortableMath, LogAndExpAgreeWithTheLibraryToAFewUlp) {
  for (double x = 1e-300; x < 1e300; x *= 1.37) {
    EXPECT_NEAR(portable_log(x), std::log(x), 4.5e-16 * std::max(1.0, std::abs(std::log(x)))) << x;
  }
  for (double x = -700; x < 700; x += 0.731) {
    EXPECT_NEAR(portable_exp(x), std::exp(x), 1e-15 * std::exp(x)) << x;
  }
}

TEST(CounterRng, IsAPureFunctionOfSeedIdAndDraw) {
  EXPECT_EQ(counter_draw(3, 17, 0), counter_draw(3, 17, 0));
  EXPECT_NE(counter_draw(3, 17, 0), counter_draw(4, 17, 0));
  EXPECT_NE(counter_draw(3, 17, 0), counter_draw(3, 18, 0));
  EXPECT_NE(counter_draw(3, 17, 0), counter_draw(3, 17, 1));
  // Uniforms fill (0, 1) evenly: chi-square of 10 bins of 1e5 draws below
  // its 0.1 % point for 9 degrees of freedom.
  std::vector<int> bins(10, 0);
  for (std::uint64_t id = 0; id < 100000; ++id) {
    const double u = counter_uniform(11, id, 0);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
    ++bins[static_cast<std::size_t>(u * 10)];
  }
  double chi2 = 0.0;
  for (int b : bins) chi2 += (b - 10000.0) * (b - 10000.0) / 10000.0;
  EXPECT_LT(chi2, 27.88);
}

TEST(SpringStrength, SameSeedGivesBitwiseTheSameStrengthsOnAnyMachine) {
  // Pinned values: a compiler, library or platform that draws differently fails here.
  const StrengthSpec gaussian{StrengthDistribution::gaussian, 250e6, 25e6, 0.2, 0.0, 7};
  const StrengthSpec weibull{StrengthDistribution::weibull, 250e6, 0.0, 0.0, 8.0, 7};
  EXPECT_EQ(spring_strength(gaussian, 0), 0x1.a65321cca54d6p+27);
  EXPECT_EQ(spring_strength(gaussian, 1), 0x1.02dc5be4f74e3p+28);
  EXPECT_EQ(spring_strength(gaussian, 2), 0x1.b7586bd6bcb24p+27);
  EXPECT_EQ(spring_strength(weibull, 0), 0x1.978c8d990fbf2p+27);
  EXPECT_EQ(spring_strength(weibull, 1), 0x1.fe3099822f084p+27);
  EXPECT_EQ(spring_strength(weibull, 2), 0x1.6e95ef34b6a97p+27);
  // Order of evaluation does not matter: spring 5 alone is spring 5 of the batch.
  EXPECT_EQ(spring_strength(gaussian, 5), spring_strengths(gaussian, 10)[5]);
}

TEST(SpringStrength, HomogeneousIsTheMeanEverywhere) {
  for (double s : spring_strengths({StrengthDistribution::homogeneous, 250e6}, 100)) EXPECT_EQ(s, 250e6);
}

TEST(SpringStrength, TruncatedGaussianHasTheRightMeanDeviationAndBounds) {
  const double mean = 250e6, alpha = 0.2, sd = 25e6;  // band = +-2 sd
  const auto x = spring_strengths({StrengthDistribution::gaussian, mean, sd, alpha, 0.0, 2007}, 200000);
  const Moments m = moments(x);
  EXPECT_GE(m.min, (1 - alpha) * mean);
  EXPECT_LE(m.max, (1 + alpha) * mean);
  EXPECT_NEAR(m.mean / mean, 1.0, 1e-3);
  // Normal truncated at +-2 sd: sd' = sd sqrt(1 - 2 * 2 phi(2) / (Phi(2) - Phi(-2))) = 0.87963 sd.
  const double phi2 = std::exp(-2.0) / std::sqrt(2 * M_PI);
  const double mass = std::erf(2.0 / std::sqrt(2.0));
  EXPECT_NEAR(m.sd / (sd * std::sqrt(1 - 4 * phi2 / mass)), 1.0, 1e-2);
  // Both ends of the band are reached.
  EXPECT_LT(m.min, (1 - 0.99 * alpha) * mean);
  EXPECT_GT(m.max, (1 + 0.99 * alpha) * mean);
}

TEST(SpringStrength, WeibullHasTheMeanOfItsShapeAndScale) {
  const double scale = 250e6, m = 8.0;
  const auto x = spring_strengths({StrengthDistribution::weibull, scale, 0.0, 0.0, m, 3}, 200000);
  const Moments s = moments(x);
  EXPECT_NEAR(s.mean / (scale * std::tgamma(1 + 1 / m)), 1.0, 2e-3);
  const double variance = scale * scale * (std::tgamma(1 + 2 / m) - std::pow(std::tgamma(1 + 1 / m), 2));
  EXPECT_NEAR(s.sd / std::sqrt(variance), 1.0, 1e-2);
  EXPECT_GT(s.min, 0.0);
}

TEST(SpringStrength, DifferentSeedsGiveDifferentStrengths) {
  const auto a = spring_strengths({StrengthDistribution::gaussian, 250e6, 25e6, 0.2, 0.0, 1}, 1000);
  const auto b = spring_strengths({StrengthDistribution::gaussian, 250e6, 25e6, 0.2, 0.0, 2}, 1000);
  int same = 0;
  for (std::size_t k = 0; k < a.size(); ++k) same += a[k] == b[k];
  EXPECT_EQ(same, 0);
}

TEST(SpringStrength, EffectiveAreaIsEquation27) {
  EXPECT_DOUBLE_EQ(effective_area(1.6667e-3, 0.01), std::sqrt(3.0) / 3 * 1.6667e-3 * 0.01);
}
