// Plausibility notices (plausibility.hpp): a case whose modulus, strength,
// fracture energy, density or lengths lie orders of magnitude outside any
// real solid's is told so before it runs - the slipped unit (30 for 30 GPa,
// 3 for 3 MPa, lengths in mm) - and the repository's own cases, all real
// materials, are told nothing. A run estimated at over an hour says so.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/case/plausibility.hpp"
#include "latdem_io/setup/case_setup.hpp"

using namespace latdem::io;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = LATDEM_SOURCE_DIR;

std::vector<std::string> notices_of(const std::string& file, const std::vector<std::string>& overrides) {
  return plausibility_notices(load_case(kSource / file, overrides));
}

/// The one notice there is, which must name `key` and `says`.
void expect_one_notice(const std::vector<std::string>& notices, const std::string& key, const std::string& says) {
  ASSERT_EQ(notices.size(), 1u) << (notices.empty() ? "none" : notices.front());
  EXPECT_NE(notices.front().find(key), std::string::npos) << notices.front();
  EXPECT_NE(notices.front().find(says), std::string::npos) << notices.front();
}

}  // namespace

TEST(Plausibility, TheRepositorysCasesAreRealSolidsAndHearNothing) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "cases")) {
    if (entry.path().extension() != ".toml" || entry.path().filename().string().find("study") != std::string::npos)
      continue;
    SCOPED_TRACE(entry.path().filename().string());
    const CaseSpec spec = load_case(entry.path());
    EXPECT_EQ(plausibility_notices(spec), std::vector<std::string>{});
    ++checked;
  }
  EXPECT_GE(checked, 8);
}

TEST(Plausibility, AModulusGivenInGigapascalsAsPascalsIsNoticed) {
  expect_one_notice(notices_of("cases/plate-elastic.toml", {"material.youngs_modulus=30"}),
                    "material.youngs_modulus = 30 Pa", "30 GPa is 30e9");
  expect_one_notice(notices_of("cases/plate-elastic.toml", {"material.youngs_modulus=3e13"}), "material.youngs_modulus",
                    "above any solid's");
}

TEST(Plausibility, AStrengthInMegapascalsAsPascalsOrAboveAtenthOfTheModulusIsNoticed) {
  expect_one_notice(notices_of("cases/plate-fracture-homogeneous.toml", {"fracture.strength=3"}),
                    "fracture.strength = 3 Pa", "3 MPa is 3e6");
  expect_one_notice(notices_of("cases/plate-fracture-homogeneous.toml", {"fracture.strength=5e9"}), "fracture.strength",
                    "a tenth of E");
  // With fracture_energy alone, the distribution's factor about 1 is no stress.
  const auto by_energy =
      notices_of("cases/notched-beam-3pb-fracture.toml", {"fracture.distribution=\"gaussian\"", "fracture.alpha=0.1"});
  EXPECT_EQ(by_energy, std::vector<std::string>{});
}

TEST(Plausibility, AFractureEnergyInNewtonsPerMillimetreIsNoticed) {
  expect_one_notice(notices_of("cases/notched-beam-3pb-fracture.toml", {"fracture.fracture_energy=0.1"}),
                    "fracture.fracture_energy = 0.1 J/m^2", "0.1 N/mm is 100");
}

TEST(Plausibility, ADensityInGramsPerCubicCentimetreIsNoticed) {
  expect_one_notice(notices_of("cases/plate-elastic.toml", {"material.density=2.5"}), "material.density = 2.5",
                    "2.4 g/cm^3 is 2400");
}

TEST(Plausibility, GeometryTypedInMillimetresIsNoticed) {
  // The plate's 400 x 100 mm typed as 400 x 100, its lattice made to fit.
  expect_one_notice(notices_of("cases/plate-elastic.toml", {"plate.length=400", "plate.height=100"}), "400 m x 100 m",
                    "typed in mm");
  expect_one_notice(notices_of("cases/plate-elastic.toml", {"plate.thickness=10"}), "plate.thickness = 10 m",
                    "typed in mm");
}

TEST(Plausibility, ARunOfOverAnHourSaysSoAndThePapersPlateDoesNot) {
  const CaseSpec paper = load_case(kSource / "cases/plate-elastic.toml");
  const auto quick = estimated_run_time(paper, build_case(paper), 1);
  EXPECT_LT(quick.seconds, 60.0);
  EXPECT_TRUE(run_time_notices(quick).empty());
  // The same plate for 10 000 times as long: 441 million steps of 4681 particles.
  const CaseSpec long_run = load_case(kSource / "cases/plate-elastic.toml", {"time.steps=440690000"});
  const auto slow = estimated_run_time(long_run, build_case(long_run), 1);
  EXPECT_GT(slow.seconds, 3600.0);
  const auto notices = run_time_notices(slow);
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices.front().find("this run will take about"), std::string::npos) << notices.front();
  // More threads, less time; the estimate is the particle-steps over the rate.
  const auto two = estimated_run_time(long_run, build_case(long_run), 2);
  EXPECT_NEAR(slow.seconds, 4681.0 * static_cast<double>(build_case(long_run).steps) / slow.particle_steps_per_second,
              1e-9 * slow.seconds);
  EXPECT_LE(two.seconds, slow.seconds) << "below 30000 particles one thread runs the step";
}

TEST(Plausibility, DurationsReadAsAPersonWouldSayThem) {
  EXPECT_EQ(duration_words(3.2), "3.2 s");
  EXPECT_EQ(duration_words(14 * 60.0), "14 min");
  EXPECT_EQ(duration_words(2.5 * 3600), "2.5 h");
  EXPECT_EQ(duration_words(3.1 * 86400), "3.1 days");
}
