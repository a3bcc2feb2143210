// The Lanczos estimate of a lattice's top frequency (dem/top_frequency.hpp)
// against the exact spectrum, and the explicit step at the dt it gives:
// stable at it, unstable 10 % above it.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/stability.hpp"
#include "latdem/dem/top_frequency.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/spectrum.hpp"

using namespace latdem;

namespace {

/// Seed s's specimen: a random lattice of 150-400 particles, its aspect,
/// spacing and Poisson's ratio varying with s.
LatticeModel specimen(unsigned seed, Kinematics kinematics) {
  const double length = 0.05 + 0.002 * (seed % 7), height = 0.03 + 0.003 * (seed % 5);
  const Triangulation t = build_random_lattice({length, height, 0.004 - 0.0001 * (seed % 4), seed});
  const double nu = 0.02 * static_cast<double>(seed % 23);  // 0 ... 0.44
  return build_lattice_model(t, test::paper_material(nu), {SpringModel::triangle_springs, kinematics});
}

}  // namespace

TEST(TopFrequency, TheStepsAreKuczynskiWozniakowskisForTheRelativeErrorAndItsProbability) {
  // 1.648 sqrt(N) exp(-sqrt(delta) (2 k - 1)) <= p at k, not at k - 1.
  for (const std::size_t order : {std::size_t{500}, std::size_t{2'000'000}}) {
    const int k = lanczos_steps_for(order, 0.05, 1e-12);
    const auto failure = [&](int steps) {
      return 1.648 * std::sqrt(static_cast<double>(order)) * std::exp(-std::sqrt(0.05) * (2.0 * steps - 1.0));
    };
    EXPECT_LE(failure(k), 1e-12);
    EXPECT_GT(failure(k - 1), 1e-12);
  }
  EXPECT_EQ(lanczos_steps_for(2'000'000, 0.05, 1e-12), 80);
}

TEST(TopFrequency, OnTwentyRandomLatticesTheEstimateBoundsTheTopWithinFivePerCent) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const LatticeModel model = specimen(seed, Kinematics::small);
    const double exact = test::exact_max_frequency_squared(model);
    const TopFrequencyEstimate e = estimate_top_frequency_squared(model);
    EXPECT_LE(e.ritz, exact * (1.0 + 1e-12)) << seed;  // a Ritz value: from below
    EXPECT_GE(e.bound, exact) << seed;
    EXPECT_LE(e.bound, exact / 0.95 * (1.0 + 1e-12)) << seed;
    EXPECT_LT(e.bound, 0.5 * max_frequency_squared_bound(model)) << seed << ": the bounds are that loose";
  }
}

TEST(TopFrequency, OnALargerLatticeItsStepsHaveConvergedAsFourTimesAsManyWould) {
  // 1.6e4 particles, too many for the exact spectrum: the estimate's 77
  // steps against 322 (the steps for a failure probability of 1e-60).
  const Triangulation t = build_random_lattice({0.4, 0.1, 0.0025, 5});
  const LatticeModel model =
      build_lattice_model(t, test::paper_material(0.2), {SpringModel::triangle_springs, Kinematics::small});
  const TopFrequencyEstimate usual = estimate_top_frequency_squared(model);
  const TopFrequencyEstimate longer = estimate_top_frequency_squared(model, 0.05, 1e-60);
  EXPECT_GT(longer.steps, 4 * usual.steps - 10);
  EXPECT_LE(usual.ritz, longer.ritz * (1.0 + 1e-12));
  EXPECT_GT(usual.ritz, 0.99 * longer.ritz);
}

TEST(TopFrequency, RunsAreStableAtItsDtAndBlowUpTenPerCentAbove) {
  // Twenty random lattices, small and finite kinematics: at 0.97 of
  // 2 / omega from the estimate the energy stays bounded (velocity Verlet's
  // oscillates by up to 1 / (1 - (omega dt / 2)^2), it does not grow); at
  // 1.1 of it the top mode grows by orders of magnitude.
  for (unsigned seed = 1; seed <= 20; ++seed) {
    for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
      const LatticeModel model = specimen(seed, kinematics);
      const double dt = 2.0 / std::sqrt(estimate_top_frequency_squared(model).bound);
      EXPECT_LT(test::kicked_energy_growth(model, 0.97 * dt, 3000, 1e-6), 50.0) << seed;
      EXPECT_FALSE(test::kicked_energy_growth(model, 1.1 * dt, 3000, 1e-6) < 1e6) << seed;
    }
  }
}

TEST(TopFrequency, IsForTriangleSpringsAlone) {
  const LatticeModel hex = build_lattice_model(test::small_lattice(6, 5), test::paper_material(), {});
  EXPECT_THROW((void)estimate_top_frequency_squared(hex), std::invalid_argument);
}
