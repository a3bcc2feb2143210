// The Brazilian test (docs/benchmarks.md), the regression test of its
// benchmark: a random-lattice disc of calibrated tensile strength f_t,
// pressed by a rising pressure on the arcs within 10 degrees of its poles,
// splits along the loaded diameter. Its springs break at the uniaxial
// strain of f_t (a maximum-principal-strain criterion), and on the
// diameter the compression along it adds nu |sigma_y| / E to the strain
// across it, |sigma_y| = 3 sigma_x at the centre: the disc splits at
// 2P/(pi D t) = f_t / (1 + 3 nu) there, and a little sooner where
// sigma_x - nu sigma_y peaks, about 30 mm out (0.59 f_t measured on five
// seeds).
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <numbers>

#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

TEST(BrazilianDisc, APressedDiscSplitsOnItsLoadedDiameterAtTheStrainCriterionsStress) {
  constexpr double kD = 0.1, kT = 0.01, kFt = 3e6, kNu = 0.2;
  const io::BuiltCase c =
      io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/brazilian-disc-traction.toml"));
  ASSERT_EQ(c.setup.loads.at(0).name, "press_top");
  Simulation sim(c.setup);
  // The top arc's total push at time t, N.
  const auto push = [&](double t) {
    const NodalLoad& load = c.setup.loads[0];
    double p = 0.0;
    for (std::size_t k = 0; k < load.nodes.size(); ++k) p -= load.on(k, load.force_at(t)).y;
    return p;
  };
  for (std::int64_t n = 0; n < c.steps && sim.broken_count() == 0; ++n) sim.step();
  ASSERT_EQ(sim.breaks().size(), 1u) << "the first break should come alone";
  const SpringBreak& first = sim.breaks()[0];
  const auto& s = sim.model().springs;
  const Vec2 at = 0.5 * (sim.model().reference_position[s.node_i[first.spring]] +
                         sim.model().reference_position[s.node_j[first.spring]]);
  const double splitting = 2.0 * push(first.time) / (std::numbers::pi * kD * kT) / kFt;
  RecordProperty("splitting_over_ft", fmt::format("{:.4f}", splitting));
  RecordProperty("first_break", fmt::format("({:.1f}, {:.1f}) mm", 1e3 * at.x, 1e3 * at.y));
  // On the loaded diameter, away from the loads and from the centre.
  EXPECT_LT(std::abs(at.x), 0.005);
  EXPECT_GT(std::abs(at.y), 0.02);
  EXPECT_LT(std::abs(at.y), 0.04);
  // Below the centre's f_t / (1 + 3 nu), well above what rigid platens give (0.30-0.56).
  EXPECT_LT(splitting, 1.0 / (1.0 + 3.0 * kNu));
  EXPECT_GT(splitting, 0.55);
  // And it runs: the load is controlled, so the first break is the failure.
  for (int n = 0; n < 2000; ++n) sim.step();
  EXPECT_GT(sim.broken_count(), 100u);
}
