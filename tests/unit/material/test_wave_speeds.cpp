// The elastic wave speeds (wave_speeds.hpp): c_P and c_S of the plane-stress
// and plane-strain continuum, and c_R the root of the Rayleigh equation:
// exact for the Poisson solid, within 0.5 % of the classical approximation
// (0.87 + 1.12 nu) / (1 + nu) over the Poisson's ratios of solids, plane stress the plane-strain formula at
// nu' = nu / (1 + nu), and bitwise pinned, as it is IEEE arithmetic only.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "latdem/material/wave_speeds.hpp"

using namespace latdem;

namespace {

Material plate(double nu, PlaneModel plane) {
  return {17.1e9, nu, 2500.0, 0.010, plane};
}

double speed_ratio(double nu, PlaneModel plane) {
  const ElasticWaveSpeeds c = elastic_wave_speeds(plate(nu, plane));
  return c.rayleigh / c.s;
}

}  // namespace

TEST(WaveSpeeds, PAndSWavesAreThoseOfThePlaneModel) {
  const double E = 17.1e9, rho = 2500.0, nu = 0.3;
  const ElasticWaveSpeeds stress = elastic_wave_speeds(plate(nu, PlaneModel::plane_stress));
  const ElasticWaveSpeeds strain = elastic_wave_speeds(plate(nu, PlaneModel::plane_strain));
  EXPECT_NEAR(stress.p, std::sqrt(E / ((1.0 - nu * nu) * rho)), 1e-12 * stress.p);
  EXPECT_NEAR(strain.p, std::sqrt(E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu) * rho)), 1e-12 * strain.p);
  // Shear does not see the plane model.
  EXPECT_NEAR(stress.s, std::sqrt(E / (2.0 * (1.0 + nu) * rho)), 1e-12 * stress.s);
  EXPECT_NEAR(strain.s, stress.s, 1e-12 * stress.s);
  EXPECT_LT(stress.rayleigh, stress.s);
  EXPECT_LT(stress.s, stress.p);
}

TEST(WaveSpeeds, RayleighSpeedOfThePoissonSolidIsExact) {
  // nu = 1/4 in plane strain: k^2 = 1/3, x = 2 - 2/sqrt(3).
  EXPECT_NEAR(speed_ratio(0.25, PlaneModel::plane_strain), std::sqrt(2.0 - 2.0 / std::sqrt(3.0)), 4e-16);
}

TEST(WaveSpeeds, RayleighSpeedSolvesTheUnsquaredRayleighEquation) {
  for (double k2 = 0.05; k2 < 0.99; k2 += 0.05) {
    const double r = rayleigh_speed_over_shear_speed(k2), x = r * r;
    EXPECT_GT(x, 0.0);
    EXPECT_LT(x, 1.0);
    EXPECT_NEAR((2.0 - x) * (2.0 - x), 4.0 * std::sqrt(1.0 - k2 * x) * std::sqrt(1.0 - x), 1e-14) << k2;
  }
}

TEST(WaveSpeeds, RayleighSpeedIsWithinHalfAPerCentOfTheClassicalApproximationInPlaneStrain) {
  // (0.87 + 1.12 nu) / (1 + nu): Bergmann's (1948), the one in Viktorov's
  // "Rayleigh and Lamb waves" (1967).
  for (int i = 0; i <= 9; ++i) {
    const double nu = 0.05 * i;
    const double classical = (0.87 + 1.12 * nu) / (1.0 + nu);
    EXPECT_NEAR(speed_ratio(nu, PlaneModel::plane_strain), classical, 0.005 * classical) << "nu = " << nu;
  }
}

TEST(WaveSpeeds, TheApproximationWith0862HoldsToHalfAPerCentOnlyFromNuOfAboutPointOneFive) {
  // (0.862 + 1.14 nu) / (1 + nu), often quoted for c_R / c_S, is 1.4 % low
  // at nu = 0 (0.862 against 0.8740) and within 0.5 % from nu = 0.15 on.
  const auto approximation = [](double nu) { return (0.862 + 1.14 * nu) / (1.0 + nu); };
  EXPECT_NEAR(speed_ratio(0.0, PlaneModel::plane_strain), 0.87403, 1e-5);
  EXPECT_NEAR(approximation(0.0) / speed_ratio(0.0, PlaneModel::plane_strain), 1.0 - 0.0138, 0.0005);
  for (int i = 3; i <= 9; ++i) {
    const double nu = 0.05 * i;
    EXPECT_NEAR(speed_ratio(nu, PlaneModel::plane_strain), approximation(nu), 0.005 * approximation(nu))
        << "nu = " << nu;
  }
}

TEST(WaveSpeeds, PlaneStressIsPlaneStrainAtNuOverOnePlusNu) {
  for (int i = 0; i <= 9; ++i) {
    const double nu = 0.05 * i, equivalent = nu / (1.0 + nu);
    EXPECT_NEAR(speed_ratio(nu, PlaneModel::plane_stress), speed_ratio(equivalent, PlaneModel::plane_strain), 1e-15)
        << "nu = " << nu;
    const double classical = (0.87 + 1.12 * equivalent) / (1.0 + equivalent);
    EXPECT_NEAR(speed_ratio(nu, PlaneModel::plane_stress), classical, 0.005 * classical) << "nu = " << nu;
  }
}

TEST(WaveSpeeds, SameBitsOnAnyMachine) {
  // The paper's plate (17.1 GPa, 2500 kg/m^3, nu = 0.33, plane stress):
  // c_P = 2770.54, c_S = 1603.57, c_R = 1473.83 m/s, from +, -, *, / and
  // sqrt, each correctly rounded by IEEE 754.
  const ElasticWaveSpeeds c = elastic_wave_speeds(plate(0.33, PlaneModel::plane_stress));
  EXPECT_EQ(c.p, 0x1.5a515ccf2227cp+11);
  EXPECT_EQ(c.s, 0x1.90e4511ffd4f9p+10);
  EXPECT_EQ(c.rayleigh, 0x1.7074efb1d0d48p+10);
  EXPECT_EQ(rayleigh_speed_over_shear_speed(0.375), 0x1.d26e0dad0f1a4p-1);
}

TEST(WaveSpeeds, RefusesAMaterialWithoutWaves) {
  EXPECT_THROW(elastic_wave_speeds(plate(0.5, PlaneModel::plane_strain)), std::invalid_argument);
  EXPECT_THROW(elastic_wave_speeds({0.0, 0.3, 2500.0, 0.01, PlaneModel::plane_stress}), std::invalid_argument);
  EXPECT_THROW(elastic_wave_speeds({17.1e9, 0.3, 0.0, 0.01, PlaneModel::plane_stress}), std::invalid_argument);
  EXPECT_THROW(rayleigh_speed_over_shear_speed(1.0), std::invalid_argument);
}
