// Rankine's criterion with a Mohr-Coulomb cap on a plane stress state
// (fracture/damage_criterion.hpp), against principal stresses by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/fracture/damage_criterion.hpp"

using namespace latdem;

TEST(DamageCriterion, PrincipalStressesOfAHandComputedState) {
  // sigma = [[3, 1], [1, 1]] MPa: mean 2, radius sqrt(1 + 1).
  const PrincipalStresses p = principal_stresses({3e6, 1e6, 1e6});
  EXPECT_NEAR(p.first, 2e6 + std::sqrt(2.0) * 1e6, 1e-6);
  EXPECT_NEAR(p.second, 2e6 - std::sqrt(2.0) * 1e6, 1e-6);
  // Pure shear tau: +-tau, whatever the axes.
  const PrincipalStresses shear = principal_stresses({0.0, 0.0, 2e6});
  EXPECT_DOUBLE_EQ(shear.first, 2e6);
  EXPECT_DOUBLE_EQ(shear.second, -2e6);
}

TEST(DamageCriterion, RankineIsReachedAtTheTensileStrengthAndNotBelow) {
  const TriangleStress s{3e6, 1e6, 1e6};  // sigma_1 = 3.414 MPa
  EXPECT_TRUE(rankine_mohr_coulomb_reached(s, 3.41e6, 0.0, 1.0));
  EXPECT_FALSE(rankine_mohr_coulomb_reached(s, 3.42e6, 0.0, 1.0));
  // Lateral compression does not lower it (a strain criterion's would).
  EXPECT_FALSE(rankine_mohr_coulomb_reached({2.9e6, -9e6, 0.0}, 3e6, 0.0, 1.0));
  EXPECT_TRUE(rankine_mohr_coulomb_reached({3.0e6, -9e6, 0.0}, 3e6, 0.0, 1.0));
  // Without the cap compression alone never starts it.
  EXPECT_FALSE(rankine_mohr_coulomb_reached({-1e12, 0.0, 0.0}, 3e6, 0.0, 1.0));
}

TEST(DamageCriterion, TheMohrCoulombCapIsReachedInUniaxialCompressionAtFc) {
  const double m = friction_slope(30.0);  // (1 + 1/2) / (1 - 1/2)
  EXPECT_NEAR(m, 3.0, 1e-12);
  EXPECT_NEAR(friction_slope(0.0), 1.0, 1e-15);
  EXPECT_TRUE(rankine_mohr_coulomb_reached({0.0, -30e6, 0.0}, 3e6, 30e6, m));
  EXPECT_FALSE(rankine_mohr_coulomb_reached({0.0, -29.9e6, 0.0}, 3e6, 30e6, m));
  // Lateral confinement raises it: with sigma_1 = -1 MPa, sigma_2 must reach -(30 + 3) MPa.
  EXPECT_FALSE(rankine_mohr_coulomb_reached({-1e6, -32.9e6, 0.0}, 3e6, 30e6, m));
  EXPECT_TRUE(rankine_mohr_coulomb_reached({-1e6, -33.0e6, 0.0}, 3e6, 30e6, m));
}
