// `latdem check` tells what a case means before anything runs: the material
// and its wave speeds, what the spring capacities stand for - the tensile
// strength and the fracture energy their formulas invert to, so a case given
// f_t or G_F reads back the value it gave - the run's estimated time, and the
// spring law a lattice got by default.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/cli.hpp"

using latdem::test::run_latdem;

namespace {

/// The number after `label` in `text` (its first occurrence).
double number_after(const std::string& text, const std::string& label) {
  const auto at = text.find(label);
  EXPECT_NE(at, std::string::npos) << label << " in\n" << text;
  return at == std::string::npos ? NAN : std::stod(text.substr(at + label.size()));
}

}  // namespace

TEST(CheckCommand, SaysTheMaterialAndItsWaveSpeeds) {
  const auto r = run_latdem("check cases/plate-elastic.toml", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("material    E = 1.71e+10 Pa, nu = 0.33, rho = 2500 kg/m^3, plane stress"), std::string::npos)
      << r.output;
  // Plane stress: c_P = sqrt(E / (rho (1 - nu^2))), c_S = sqrt(E / (2 rho (1 + nu))).
  const double c_p = std::sqrt(17.1e9 / (2500.0 * (1 - 0.33 * 0.33)));
  const double c_s = std::sqrt(17.1e9 / (2 * 2500.0 * 1.33));
  EXPECT_NEAR(number_after(r.output, "c_P = "), c_p, 1e-4 * c_p);
  EXPECT_NEAR(number_after(r.output, "c_S = "), c_s, 1e-4 * c_s);
  EXPECT_NE(r.output.find("estimate    about "), std::string::npos) << r.output;
}

TEST(CheckCommand, ATensileStrengthReadsBackAsTheStrengthTheCapacitiesStandFor) {
  // R = K l f_t / E' inverts to f_t exactly, spring by spring.
  const auto r = run_latdem("check cases/direct-tension.toml", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("fracture    brittle springs, capacities R = "), std::string::npos) << r.output;
  EXPECT_NEAR(number_after(r.output, "tensile strength f_t = "), 3.0, 1e-9) << r.output;
  EXPECT_NE(r.output.find("fracture energy G_F = "), std::string::npos) << r.output;
}

TEST(CheckCommand, AFractureEnergyReadsBackAsTheEnergyTheCapacitiesStandFor) {
  // R = sqrt(2 K e) with e G_F's share: R^2 / (2 K e1) is G_F again, every spring alike.
  const auto r = run_latdem("check cases/notched-beam-3pb-fracture.toml", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NEAR(number_after(r.output, "fracture energy G_F = "), 100.0, 1e-9 * 100.0) << r.output;
}

TEST(CheckCommand, ASpringStrengthOnThePapersLatticeStandsForTwoThirdsOfItAsATensileStrength) {
  // On the paper's lattice at nu = 1/3, K1 = 4 sqrt(3) E s / (9 (1 - nu^2)) =
  // sqrt(3) E s / 2 (docs/model.md) and A_eff = sqrt(3)/3 L s (Eq. 27): a
  // spring along a uniaxial stress sigma holds K L sigma / E, which reaches
  // R = sigma_0 A_eff at sigma = sigma_0 A_eff E / (K L) = (2/3) sigma_0. The
  // paper's spring strength is 1.5 times the tensile strength it stands for.
  const auto r = run_latdem(
      "check cases/plate-fracture-homogeneous.toml --set material.poisson_ratio=0.3333333333333333 "
      "--set fracture.strength=40e6",
      LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NEAR(number_after(r.output, "tensile strength f_t = "), 40.0 * 2.0 / 3.0, 0.005)
      << r.output;  // 4 digits printed
}

TEST(CheckCommand, RanksSaysWhatEachRankHoldsAndRefusesMoreRanksThanBands) {
  // The plate (18 bands) on 3 ranks: a line a rank, whose owned particles
  // add up to the lattice's 4681, each holding its window, less than the whole.
  const auto r = run_latdem("check cases/plate-elastic.toml --ranks 3", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("ranks       3 over MPI: each builds and holds only its window"), std::string::npos)
      << r.output;
  double owned = 0.0;
  for (int rank = 0; rank < 3; ++rank) {
    const auto at = r.output.find(fmt::format("  rank {:<4} bands ", rank));
    ASSERT_NE(at, std::string::npos) << "rank " << rank << " in\n" << r.output;
    const std::string line = r.output.substr(at, r.output.find('\n', at) - at);
    owned += number_after(line, "owns ");
    EXPECT_LT(number_after(line, "holds "), 4681.0) << line;
  }
  EXPECT_EQ(owned, 4681.0) << r.output;
  // More ranks than bands: refused by the option, with a non-zero exit.
  const auto too_many = run_latdem("check cases/plate-elastic.toml --ranks 40", LATDEM_SOURCE_DIR);
  EXPECT_NE(too_many.exit_status, 0);
  EXPECT_NE(too_many.output.find("--ranks: 40 ranks for a lattice of 18 slabs"), std::string::npos) << too_many.output;
}
