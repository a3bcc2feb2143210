// `latdem calibrate CASE`: the virtual tests that define a case's inputs, on
// its own lattice and law, print what they achieve beside what it gives.
// Where the law is exact they must give the input back: triangle_springs
// have the material's E and nu on any lattice, k1 on the hex lattice at
// nu = 1/3 too, and a crack along a straight line takes G_F (the G_F
// calibration, docs/fracture.md).
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "support/cli.hpp"

namespace {

/// The ratio column of the row that starts with `name`.
double ratio(const std::string& output, const std::string& name) {
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(name, 0) != 0) continue;
    std::smatch m;
    if (std::regex_search(line, m, std::regex(R"(\s([0-9]+\.[0-9]{4})   [a-z])"))) return std::stod(m[1]);
  }
  ADD_FAILURE() << "no ratio for " << name << " in\n" << output;
  return 0.0;
}

}  // namespace

TEST(Calibrate, SofteningTriangleSpringsOnARandomLatticeGiveBackTheirElasticityAndGf) {
  const auto r = latdem::test::run_latdem(
      "calibrate cases/direct-tension-softening.toml --set 'fracture.softening=\"linear\"'", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NEAR(ratio(r.output, "E (Pa)"), 1.0, 1e-3);
  EXPECT_NEAR(ratio(r.output, "nu"), 1.0, 1e-3);
  // The random lattice's strength: each spring starts at f_t along it, a
  // crack across the pull must cut springs of every direction (1.05 f_t,
  // docs/benchmarks.md).
  const double ft = ratio(r.output, "f_t (Pa)");
  EXPECT_GE(ft, 1.0);
  EXPECT_LT(ft, 1.1);
  EXPECT_NEAR(ratio(r.output, "G_F (J/m^2)"), 1.0, 0.05);
}

TEST(Calibrate, TheHexLatticeOfK1AtAThirdGivesBackEAndAStraightCrackGf) {
  const auto r =
      latdem::test::run_latdem("calibrate cases/griffith-centre-crack.toml --set lattice.spacing=0.002", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NEAR(ratio(r.output, "E (Pa)"), 1.0, 1e-3);
  EXPECT_NEAR(ratio(r.output, "nu"), 1.0, 1e-3);
  EXPECT_NEAR(ratio(r.output, "G_F (J/m^2)"), 1.0, 0.02);
  // No tensile strength given: the achieved one alone.
  EXPECT_NE(r.output.find("f_t (Pa)                 —"), std::string::npos) << r.output;
}

TEST(Calibrate, ACaseItCannotCalibrateIsRefusedByKey) {
  const auto mesh = latdem::test::run_latdem("calibrate cases/notched-beam-3pb-mesh.toml", LATDEM_SOURCE_DIR);
  EXPECT_EQ(mesh.exit_status, 2) << mesh.output;
  EXPECT_NE(mesh.output.find("lattice.kind: calibrate takes hex and random lattices"), std::string::npos)
      << mesh.output;
  const auto missing = latdem::test::run_latdem("calibrate no-such-case.toml", LATDEM_SOURCE_DIR);
  EXPECT_EQ(missing.exit_status, 2) << missing.output;
}
