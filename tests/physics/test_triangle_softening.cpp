// Softening triangle springs on a random lattice (docs/fracture.md,
// "Softening triangle springs"): a bar pulled apart across a prescribed
// straight crack (every spring outside a band about the line 100 times
// stronger) dissipates G_F per unit area of the crack at any spacing, its
// energy balance closes with the damage's dissipation in the fracture
// account, and the run is bitwise the same on any number of threads and
// across a save and restore.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <omp.h>

#include "latdem_io/setup/case_setup.hpp"
#include "support/simulation_outcome.hpp"
#include "support/softening_bar.hpp"

using namespace latdem;

namespace {

/// The softening bar (support/softening_bar.hpp) at spacing L, pulled at
/// 0.05 m/s between rollers, at 0.3 of the top frequency's dt (the balance's
/// O(dt^2) error: 1.5e-4 of the work at 0.5).
std::string bar(double L, int seed, const std::string& curve, double end_time = 2.4e-3) {
  return test::softening_bar_case(
      {.spacing = L,
       .seed = seed,
       .curve = curve,
       .time = fmt::format("dt = \"auto\"\nsafety = 0.3\nend_time = {}\ndamping = 3000.0\n", end_time)});
}

struct Pulled {
  double fracture_per_area = 0.0;  ///< J/m^2
  double balance = 0.0;            ///< (kinetic + elastic + fracture + damping - work) / work at the end
  /// The pull's mean force over the last tenth of the run over its peak
  /// (once apart, the halves ring about zero: a tenth of the run is a few periods).
  double final_over_peak = 0.0;
};

Pulled pull(double L, int seed, const std::string& curve = "linear", double end_time = 2.4e-3) {
  io::BuiltCase c = io::build_case(io::parse_case(bar(L, seed, curve, end_time), "bar.toml"));
  Simulation sim(c.setup);
  double peak = 0.0, last_tenth = 0.0;
  std::int64_t counted = 0;
  for (std::int64_t n = 1; n <= c.steps; ++n) {
    sim.step(n == c.steps);
    peak = std::max(peak, -sim.wall_reaction(1).y);
    if (10 * n > 9 * c.steps) {
      last_tenth += -sim.wall_reaction(1).y;
      ++counted;
    }
  }
  const EnergyAccounts& a = sim.energy_accounts();
  Pulled p;
  p.fracture_per_area = a.fracture_energy / (test::kBarWidth * test::kBarThickness);
  p.balance = (sim.kinetic_energy() + sim.elastic_energy() + a.fracture_energy + a.damping_work - a.external_work) /
              a.external_work;
  p.final_over_peak = last_tenth / static_cast<double>(counted) / peak;
  return p;
}

}  // namespace

TEST(TriangleSoftening, AStraightCrackTakesGfPerUnitAreaAtLAndHalfL) {
  // To 3 ms: well past the opening w_c = 2 G_F / f_t = 67 um at 0.05 m/s.
  const Pulled coarse = pull(0.002, 1, "linear", 3.0e-3), fine = pull(0.001, 1, "linear", 3.0e-3);
  RecordProperty("G_over_GF_L2mm", fmt::format("{:.4f}", coarse.fracture_per_area / test::kBarFractureEnergy));
  RecordProperty("G_over_GF_L1mm", fmt::format("{:.4f}", fine.fracture_per_area / test::kBarFractureEnergy));
  for (const Pulled& p : {coarse, fine}) {
    EXPECT_LT(p.final_over_peak, 0.02);  // pulled apart
    EXPECT_NEAR(p.fracture_per_area / test::kBarFractureEnergy, 1.0, 0.05);
    EXPECT_LT(std::abs(p.balance), 1e-4);
  }
  EXPECT_NEAR(fine.fracture_per_area / coarse.fracture_per_area, 1.0, 0.05);
}

TEST(TriangleSoftening, EveryCurveTakesGf) {
  // Pulled to 1.5 of the opening at which each curve's stress is gone
  // (3.6 and 5.136 G_F / f_t, against the linear curve's 2).
  for (const auto& [curve, end_time] : {std::pair{"bilinear", 4.0e-3}, std::pair{"exponential", 5.6e-3}}) {
    const Pulled p = pull(0.002, 2, curve, end_time);
    RecordProperty(fmt::format("G_over_GF_{}", curve),
                   fmt::format("{:.4f}", p.fracture_per_area / test::kBarFractureEnergy));
    EXPECT_LT(p.final_over_peak, 0.02) << curve;
    EXPECT_NEAR(p.fracture_per_area / test::kBarFractureEnergy, 1.0, 0.05) << curve;
    EXPECT_LT(std::abs(p.balance), 1e-4) << curve;
  }
}

TEST(TriangleSoftening, RunsAreBitwiseTheSameOnOneAndTwoThreadsAndAcrossARestore) {
  const auto run = [](int threads, std::int64_t steps, const SimulationState* from) {
    omp_set_num_threads(threads);
    io::BuiltCase c = io::build_case(io::parse_case(bar(0.002, 3, "linear"), "bar.toml"));
    c.setup.parallel_from_particles = 0;
    Simulation sim(c.setup);
    if (from != nullptr) sim.restore(*from);
    for (std::int64_t n = 1; n <= steps; ++n) sim.step(n == steps);
    omp_set_num_threads(1);
    return std::pair{test::outcome_of(sim), sim.state()};
  };
  const auto [one, one_state] = run(1, 16000, nullptr);
  ASSERT_GT(one.breaks.size(), 5u);
  test::expect_bitwise_equal(one, run(2, 16000, nullptr).first);
  // Half way, saved and restored into a fresh run, then on.
  const auto [half, half_state] = run(1, 8000, nullptr);
  const auto [resumed, resumed_state] = run(2, 8000, &half_state);
  test::expect_bitwise_equal(one, resumed);
  EXPECT_EQ(resumed_state.peak_elongation, one_state.peak_elongation);
  EXPECT_EQ(resumed_state.softening_onset, one_state.softening_onset);
  EXPECT_EQ(resumed_state.energy.fracture_energy, one_state.energy.fracture_energy);
}

namespace {

/// A 20 x 40 mm bar between rollers pushed at 0.1 m/s (compression); the
/// peak stress, Pa, and how many springs softened.
std::pair<double, std::size_t> push(const std::string& cap) {
  const std::string text = fmt::format(
      "[plate]\nlength = 0.02\nheight = 0.04\nthickness = 0.01\n"
      "[lattice]\nkind = \"random\"\nspacing = 0.002\nseed = 4\n"
      "[material]\nyoungs_modulus = 30e9\npoisson_ratio = 0.2\ndensity = 2400.0\n"
      "[springs]\nmodel = \"triangle_springs\"\n"
      "[time]\ndt = \"auto\"\nend_time = 1.0e-3\ndamping = 3000.0\n"
      "[fracture]\ntensile_strength = 3e6\nfracture_energy = 100.0\nsoftening = \"linear\"\n{}"
      "[[walls]]\nname = \"bottom\"\nnodes = \"bottom\"\nux = \"free\"\nuy = \"fixed\"\n"
      "[[walls]]\nname = \"top\"\nnodes = \"top\"\nux = \"free\"\n"
      "uy = {{ velocity = -0.1, end_displacement = -1.0 }}\n",
      cap);
  io::BuiltCase c = io::build_case(io::parse_case(text, "push.toml"));
  Simulation sim(c.setup);
  double peak = 0.0;
  for (std::int64_t n = 1; n <= c.steps; ++n) {
    sim.step();
    peak = std::max(peak, sim.wall_reaction(1).y / (0.02 * 0.01));
  }
  std::size_t softened = 0;
  for (SpringId e = 0; e < sim.model().springs.size(); ++e) softened += sim.spring_damage(e) > 0.0;
  return {peak, softened};
}

}  // namespace

TEST(TriangleSoftening, TheMohrCoulombCapCrushesABarInCompressionAndRankineAloneDoesNot) {
  // Rankine alone: compression never starts a spring softening; the bar is
  // pushed intact far past f_c = 30 MPa (to a strain of 2.5e-3, 75 MPa).
  const auto [rankine_peak, rankine_softened] = push("");
  EXPECT_EQ(rankine_softened, 0u);
  EXPECT_GT(rankine_peak, 50e6);
  // With the cap, it gives way near f_c: the springs the lateral expansion
  // stretches soften (m sigma_1 - sigma_2 >= f_c, here sigma_1 ~ 0).
  const auto [capped_peak, capped_softened] = push("compressive_strength = 30e6\nfriction_angle = 30.0\n");
  RecordProperty("capped_peak_over_fc", fmt::format("{:.3f}", capped_peak / 30e6));
  EXPECT_GT(capped_softened, 20u);
  EXPECT_GT(capped_peak, 0.9 * 30e6);
  EXPECT_LT(capped_peak, 1.5 * 30e6);
}
