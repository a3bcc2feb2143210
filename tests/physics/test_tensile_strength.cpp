// A tensile strength f_t (fracture.tensile_strength): each spring's
// capacity is R = K l f_t / E', so it reaches R when its strain is the
// uniaxial strain at f_t along it. A bar pulled between rollers (uniaxial
// stress, no corners) therefore first breaks at f_t wherever a spring lies
// along the pull: on random lattices within a fraction of a percent; on the
// hex lattice pulled across its rows, where the springs nearest the pull
// are 30 degrees off it, at f_t / (cos^2 30 - nu sin^2 30) = 1.5 f_t: the
// regular lattice's strength is anisotropic, the calibration is not to
// blame.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include "latdem_io/setup/case_setup.hpp"
#include "support/files.hpp"

using namespace latdem;

namespace {

constexpr double kWidth = 0.05, kThickness = 0.01;  ///< the bar's, m
constexpr double kTensileStrength = 3e6;            ///< f_t, Pa

/// cases/direct-tension.toml (f_t = 3 MPa, rollers at both ends); the
/// stress (top wall's pull over the bar's section) of the last step before
/// the first break, Pa.
double stress_at_first_break(const std::vector<std::string>& overrides, const std::string& lattice = "") {
  std::string text = test::read_file(std::string(LATDEM_SOURCE_DIR) + "/cases/direct-tension.toml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  if (!lattice.empty()) replace("kind = \"random\"\nspacing = 0.002\nseed = 1", lattice);
  std::vector<std::string> o = {"time.end_time=2.5e-3"};
  o.insert(o.end(), overrides.begin(), overrides.end());
  const io::BuiltCase c = io::build_case(io::parse_case(text, "direct-tension.toml", o));
  Simulation sim(c.setup);
  EXPECT_EQ(sim.walls().at(1).name, "top");
  double before = 0.0;
  for (std::int64_t n = 0; n < c.steps; ++n) {
    const double stress = -sim.wall_reaction(1).y / (kWidth * kThickness);
    sim.step();
    if (sim.broken_count() > 0) return stress;
    before = stress;
  }
  ADD_FAILURE() << "nothing broke; the last stress was " << before;
  return 0.0;
}

}  // namespace

TEST(TensileStrength, ARandomLatticeBarBetweenRollersFirstBreaksAtFt) {
  for (int seed : {1, 2, 3}) {
    const double ratio = stress_at_first_break({fmt::format("lattice.seed={}", seed)}) / kTensileStrength;
    RecordProperty(fmt::format("seed_{}", seed), fmt::format("{:.4f}", ratio));
    // Above f_t by the misalignment of the best-aligned spring, below it by
    // the stress wave of the pull (rho c v = 89 kPa, damped).
    EXPECT_NEAR(ratio, 1.0, 0.01) << "seed " << seed;
  }
}

TEST(TensileStrength, AHexLatticePulledAcrossItsRowsFirstBreaksAtOneAndAHalfFt) {
  // k1 at nu = 1/3, the single-spring lattice's own, so the lattice's E is the material's.
  const double ratio = stress_at_first_break({"springs.model=k1", "material.poisson_ratio=0.3333333333333333",
                                              "lattice.boundary=consistent"},
                                             "kind = \"hex\"\nspacing = 0.002") /
                       kTensileStrength;
  RecordProperty("across_rows", fmt::format("{:.4f}", ratio));
  // Measured 1.469: this bar's modulus is 0.993 of E (29.8 GPa from its
  // stress over strain), and the rest is the pull's stress wave.
  EXPECT_NEAR(ratio, 1.5, 0.045);
}
