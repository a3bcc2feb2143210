// Spring constants of docs/model.md section 3 (the paper's Eqs. 22-24).
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/springs/spring_model.hpp"
#include "latdem/springs/spring_stiffness.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

TEST(SpringStiffness, K1AndK2FollowEquations22And23) {
  const Material m = test::paper_material(0.25);
  const double Es = 17.1e9 * 0.010;
  EXPECT_NEAR(spring_stiffness_k1(m), 0.769800358919501 * Es / (1 - 0.0625), 1e-6 * Es);
  EXPECT_NEAR(spring_stiffness_k2(m), 2.309401076758503 * 0.25 * Es / (1 - 0.0625), 1e-6 * Es);
}

TEST(SpringStiffness, K1EqualsK2OnlyAtOneThird) {
  EXPECT_NEAR(spring_stiffness_k1(test::paper_material(1.0 / 3)), spring_stiffness_k2(test::paper_material(1.0 / 3)),
              1e-9 * spring_stiffness_k1(test::paper_material(1.0 / 3)));
  for (double nu : {0.1, 0.2, 0.25, 0.3, 0.4}) {
    EXPECT_GT(std::abs(spring_stiffness_k1(test::paper_material(nu)) - spring_stiffness_k2(test::paper_material(nu))),
              1e-3 * spring_stiffness_k1(test::paper_material(nu)));
  }
}

TEST(SpringStiffness, NormalShearModelMeetsTheSingleSpringAtOneThirdWithZeroShear) {
  const Material m = test::paper_material(1.0 / 3);
  const auto ns = spring_stiffness_normal_shear(m);
  EXPECT_NEAR(ns.normal, spring_stiffness_k1(m), 1e-9 * ns.normal);
  EXPECT_NEAR(ns.shear, 0.0, 1e-9 * ns.normal);
  EXPECT_LT(spring_stiffness_normal_shear(test::paper_material(0.4)).shear, 0.0);
}

TEST(SpringStiffness, K1LatticeHasTheMaterialsPlaneStressModulusAtOneThird) {
  const Material m = test::paper_material(1.0 / 3);
  const auto lattice = central_lattice_elastic_constants(spring_stiffness_k1(m), m.thickness);
  EXPECT_NEAR(lattice.youngs_modulus, m.youngs_modulus, 1e-9 * m.youngs_modulus);
  EXPECT_DOUBLE_EQ(lattice.poisson_ratio, 1.0 / 3);
}

TEST(SpringStiffness, PlaneStrainUsesTheMappedConstants) {
  Material strain = test::paper_material(0.2);
  strain.plane = PlaneModel::plane_strain;
  Material mapped = test::paper_material(0.2 / 0.8);
  mapped.youngs_modulus = 17.1e9 / (1 - 0.04);
  EXPECT_DOUBLE_EQ(spring_stiffness_k1(strain), spring_stiffness_k1(mapped));
  EXPECT_DOUBLE_EQ(spring_stiffness_k2(strain), spring_stiffness_k2(mapped));
  const auto d = elasticity_matrix(strain);
  // Plane strain D: lambda + 2 mu and lambda.
  const double E = 17.1e9, nu = 0.2;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)), mu = E / (2 * (1 + nu));
  EXPECT_NEAR(d.d11, lambda + 2 * mu, 1e-6 * d.d11);
  EXPECT_NEAR(d.d12, lambda, 1e-6 * d.d11);
  EXPECT_NEAR(d.d33, mu, 1e-6 * d.d11);
}

TEST(SpringModels, AreRegisteredUnderTheirCaseFileNames) {
  EXPECT_EQ(find_spring_model("k1"), SpringModel::k1);
  EXPECT_EQ(find_spring_model("k2"), SpringModel::k2);
  EXPECT_EQ(find_spring_model("normal_shear"), SpringModel::normal_shear);
  EXPECT_FALSE(find_spring_model("K1").has_value());
  for (const auto& info : spring_models()) EXPECT_EQ(spring_model_name(info.model), info.name);
}

TEST(SpringModels, RefuseMaterialsTheyCannotRepresent) {
  EXPECT_FALSE(spring_model_refusal(SpringModel::k1, test::paper_material(0.45)).has_value());
  EXPECT_TRUE(spring_model_refusal(SpringModel::k2, test::paper_material(0.0)).has_value());
  EXPECT_FALSE(spring_model_refusal(SpringModel::normal_shear, test::paper_material(1.0 / 3)).has_value());
  const auto why = spring_model_refusal(SpringModel::normal_shear, test::paper_material(0.34));
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("1/3"), std::string::npos);
  Material strain = test::paper_material(0.3);  // nu/(1-nu) = 0.43 > 1/3
  strain.plane = PlaneModel::plane_strain;
  EXPECT_TRUE(spring_model_refusal(SpringModel::normal_shear, strain).has_value());
  strain.poisson_ratio = 0.25;  // exactly 1/3 after mapping
  EXPECT_FALSE(spring_model_refusal(SpringModel::normal_shear, strain).has_value());
}

TEST(SpringModels, ASingleSpringLatticeAwayFromItsPoissonRatioReportsItsRealConstants) {
  // K1 at nu = 0.25: the lattice is the isotropic solid of nu = 1/3 and
  // E = 2 K1 / (sqrt(3) s) = 8 E / (9 (1 - nu^2)) (docs/model.md section 3).
  const Material quarter = test::paper_material(0.25);
  const auto k1 = spring_model_mismatch(SpringModel::k1, quarter);
  ASSERT_TRUE(k1.has_value());
  EXPECT_NEAR(k1->lattice_poisson_ratio, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(k1->lattice_youngs_modulus, 8.0 * 17.1e9 / (9.0 * (1.0 - 0.0625)), 1e-6 * 17.1e9);
  // K2 = 4 nu E s / (sqrt(3)(1 - nu^2)): E_lattice = 8 nu E / (3 (1 - nu^2)).
  const auto k2 = spring_model_mismatch(SpringModel::k2, quarter);
  ASSERT_TRUE(k2.has_value());
  EXPECT_NEAR(k2->lattice_youngs_modulus, 8.0 * 0.25 * 17.1e9 / (3.0 * (1.0 - 0.0625)), 1e-6 * 17.1e9);
  // The models that honour nu have nothing to report.
  EXPECT_FALSE(spring_model_mismatch(SpringModel::central_area, quarter));
  EXPECT_FALSE(spring_model_mismatch(SpringModel::normal_shear, quarter));
  // The paper's 0.33 is 1/3 within the tolerance; 1/3 itself exactly.
  EXPECT_FALSE(spring_model_mismatch(SpringModel::k1, test::paper_material(0.33)));
  EXPECT_FALSE(spring_model_mismatch(SpringModel::k1, test::paper_material(1.0 / 3.0)));
  // Plane strain maps nu -> nu / (1 - nu): the lattice's 1/3 is a plane-strain
  // nu of 1/4, with E = E' (1 - 1/16). At nu = 0.25 the lattice is right.
  Material strain = quarter;
  strain.plane = PlaneModel::plane_strain;
  EXPECT_FALSE(spring_model_mismatch(SpringModel::k1, strain));
  strain.poisson_ratio = 0.3;
  const auto off = spring_model_mismatch(SpringModel::k1, strain);
  ASSERT_TRUE(off.has_value());
  EXPECT_NEAR(off->lattice_poisson_ratio, 0.25, 1e-15);
  const double e_prime = 8.0 * (17.1e9 / (1.0 - 0.09)) / (9.0 * (1.0 - std::pow(0.3 / 0.7, 2)));
  EXPECT_NEAR(off->lattice_youngs_modulus, e_prime * (1.0 - 0.0625), 1e-6 * 17.1e9);
}
