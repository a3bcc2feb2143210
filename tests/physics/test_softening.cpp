// Linear softening springs (linear_softening.hpp, docs/fracture.md
// "Softening springs"): past its capacity R a spring's tension falls along
// the envelope R (h_c - h) / (h_c - h_p) to nothing at h_c, it unloads and
// reloads along its secant without dissipating, it is intact in
// compression, and from first damage to its break it dissipates R h_c / 2:
// the break energy e that fracture_energy calibrates. On a lattice the
// energy balance still closes, and the results stay bitwise the same on any
// thread count and across a checkpoint.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <omp.h>
#include <cmath>

#include "latdem/fracture/linear_softening.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/energy_balance.hpp"
#include "support/simulation_outcome.hpp"

using namespace latdem;

namespace {

constexpr double kL = 0.01;  ///< rest length, m

/// One spring along x between a fixed particle and one a wall moves by
/// `pull` (both prescribed: the spring's elongation is the wall's position).
Simulation softening_spring(double K, double R, double h_c, TimeFunction pull, double dt) {
  LatticeModel m;
  m.reference_position = {{0.0, 0.0}, {kL, 0.0}};
  m.mass = {1e-3, 1e-3};
  m.inverse_mass = {1e3, 1e3};
  m.springs.node_i = {0};
  m.springs.node_j = {1};
  m.springs.rest_direction = {{1.0, 0.0}};
  m.springs.rest_length = {kL};
  m.springs.stiffness_normal = {K};
  m.springs.capacity = {R};
  m.springs.critical_elongation = {h_c};
  m.kinematics = Kinematics::small;
  return Simulation(SimulationSetup{m,
                                    {{"fixed", {0}, TimeFunction::constant(0.0), TimeFunction::constant(0.0)},
                                     {"pull", {1}, pull, TimeFunction::constant(0.0)}},
                                    {},
                                    dt});
}

/// The tension the envelope allows at the largest elongation kappa, N.
double envelope(double K, double R, double h_c, double kappa) {
  const double h_p = R / K;
  return kappa <= h_p ? K * kappa : R * (h_c - kappa) / (h_c - h_p);
}

}  // namespace

TEST(LinearSoftening, DamageKeepsTheSecantForceOnTheEnvelope) {
  const LinearSoftening law{1e-5, 4e-5};
  const double K = 1e8, R = K * law.peak_elongation;
  EXPECT_EQ(law.damage(0.0), 0.0);
  EXPECT_EQ(law.damage(law.peak_elongation), 0.0);
  for (double kappa : {1.2e-5, 2e-5, 3.3e-5, 3.99e-5}) {
    const double on_envelope = R * (law.critical_elongation - kappa) / (law.critical_elongation - law.peak_elongation);
    EXPECT_NEAR(softened_force(K, law.damage(kappa), kappa), on_envelope, 1e-12 * R) << kappa;
  }
  EXPECT_NEAR(law.damage(law.critical_elongation), 1.0, 1e-15);
  EXPECT_FALSE(law.breaks(3.99e-5));
  EXPECT_TRUE(law.breaks(4e-5));
  // Compression sees the intact spring, damaged or not.
  EXPECT_EQ(softened_force(K, 0.7, -1e-6), -K * 1e-6);
  // h_c = 2 e / R: the area under the envelope, R h_c / 2, is e.
  EXPECT_DOUBLE_EQ(0.5 * R * critical_elongation_for_energy(R, 0.02), 0.02);
}

TEST(SofteningSpring, PulledThroughItsEnvelopeItDissipatesRHcOverTwoAndTheBalanceCloses) {
  const double K = 1e8, R = 1000.0, h_c = 4e-5, v = 0.1, dt = 1e-8;  // h_p = 1e-5; 1e-9 m a step
  Simulation sim = softening_spring(K, R, h_c, TimeFunction::ramp(v, 1.0), dt);
  const auto steps_to_break = static_cast<std::int64_t>(std::ceil(h_c / (v * dt)));
  for (std::int64_t n = 1; n < steps_to_break; ++n) {
    sim.step();
    const double h = v * static_cast<double>(n) * dt;
    // The wall holds the spring's tension, the envelope's at the elongation reached.
    ASSERT_NEAR(-sim.wall_reaction(1).x, envelope(K, R, h_c, h), 1e-6 * R) << "step " << n;
    ASSERT_EQ(sim.broken_count(), 0u) << "step " << n;
  }
  for (int n = 0; n < 5; ++n) sim.step(true);
  ASSERT_EQ(sim.broken_count(), 1u);
  EXPECT_EQ(sim.spring_damage(0), 1.0);
  EXPECT_EQ(sim.wall_reaction(1).x, 0.0);
  EXPECT_EQ(sim.elastic_energy(), 0.0);
  const double e = 0.5 * R * h_c;
  RecordProperty("dissipated_over_e", fmt::format("{:.6f}", sim.fracture_energy() / e));
  EXPECT_NEAR(sim.fracture_energy(), e, 1e-4 * e);
  // All the wall's work went into the damage: the trapezoid rule of the
  // work and the dissipation's (1/2) K h0 h1 dD are the same sum.
  EXPECT_NEAR(sim.external_work(), sim.fracture_energy(), 1e-9 * e);
}

TEST(SofteningSpring, UnloadsAndReloadsAlongItsSecantWithoutDissipatingAndIsIntactInCompression) {
  const double K = 1e8, R = 1000.0, h_c = 4e-5, dt = 1e-8;
  // Up to 2.5e-5 (half way down the envelope), back to -1e-5, up to 3e-5.
  const TimeFunction pull = TimeFunction::table({0.0, 2.5e-4, 6e-4, 1e-3}, {0.0, 2.5e-5, -1e-5, 3e-5});
  Simulation sim = softening_spring(K, R, h_c, pull, dt);
  const auto steps_at = [&](double t) { return static_cast<std::int64_t>(std::llround(t / dt)); };
  while (sim.steps_done() < steps_at(2.5e-4)) sim.step();
  const double kappa = 2.5e-5;
  const double secant = envelope(K, R, h_c, kappa) / kappa;  // (1 - D) K
  const double dissipated = sim.fracture_energy();
  EXPECT_GT(dissipated, 0.0);
  EXPECT_NEAR(sim.spring_damage(0), 1.0 - secant / K, 1e-9);  // what the VTU's damage fields show
  // Unloading: on the secant, nothing more dissipated, down to zero force at h = 0.
  while (sim.steps_done() < steps_at(6e-4)) {
    sim.step();
    const double h = pull.value(sim.time());
    ASSERT_NEAR(-sim.wall_reaction(1).x, h > 0.0 ? secant * h : K * h, 1e-6 * R) << sim.time();
    ASSERT_EQ(sim.fracture_energy(), dissipated) << sim.time();
  }
  // Reloading: the secant again until the elongation passes kappa, then the envelope.
  while (sim.steps_done() < steps_at(1e-3)) {
    sim.step();
    const double h = pull.value(sim.time());
    const double expected = h <= 0.0 ? K * h : (h <= kappa ? secant * h : envelope(K, R, h_c, h));
    ASSERT_NEAR(-sim.wall_reaction(1).x, expected, 1e-6 * R) << sim.time();
    if (h <= kappa) ASSERT_EQ(sim.fracture_energy(), dissipated) << sim.time();
  }
  EXPECT_GT(sim.fracture_energy(), dissipated);
  EXPECT_EQ(sim.broken_count(), 0u);
  // Work in = elastic + dissipated, with the damage the spring has.
  sim.step(true);
  EXPECT_NEAR(sim.external_work(), sim.elastic_energy() + sim.fracture_energy(), 1e-8 * 0.5 * R * h_c);
}

namespace {

/// The paper's Section 5 plate shrunk to nx = 60 (as test_fracture.cpp's),
/// its springs softening to G_F on a row crack's calibration.
io::BuiltCase softening_plate(std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"lattice.subdivisions=60",      "lattice.rows=19",
                                "defects[0].radius=0.0167",     "defects[0].centre=[0.2, 0.05196152422706632]",
                                "fracture.strength=40e6",       "fracture.softening=linear",
                                "fracture.fracture_energy=600", "fracture.standard_deviation=4e6",
                                "time.end_time=2.5e-3"};
  o.insert(o.end(), extra.begin(), extra.end());
  return io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/plate-fracture-heterogeneous.toml", o));
}

}  // namespace

TEST(SofteningPlate, EnergyBalanceClosesWithTheDamageDissipated) {
  const io::BuiltCase c = softening_plate({"time.safety=0.05"});
  Simulation sim(c.setup);
  const double worst = test::worst_energy_balance(sim, c.steps, 200);
  ASSERT_GT(sim.broken_count(), 100u);
  ASSERT_GT(sim.fracture_energy(), 1e-2 * sim.external_work());
  // The break log's energies are only the last steps of each spring: the
  // damage before took the rest.
  double at_breaks = 0.0;
  for (const SpringBreak& b : sim.breaks()) at_breaks += b.energy;
  EXPECT_LT(at_breaks, 0.5 * sim.fracture_energy());
  RecordProperty("balance", fmt::format("{:.3e}", worst / sim.external_work()));
  EXPECT_LT(worst, 1e-5 * sim.external_work());
}

TEST(SofteningPlate, IsBitwiseTheSameOnOneAndTwoThreadsAndAcrossASavedState) {
  const auto run = [](int threads, std::int64_t steps, const SimulationState* from) {
    omp_set_num_threads(threads);
    io::BuiltCase c = softening_plate({"time.safety=0.2"});
    c.setup.parallel_from_particles = 0;
    Simulation sim(c.setup);
    if (from != nullptr) sim.restore(*from);
    while (sim.steps_done() < steps) sim.step(sim.steps_done() + 1 == steps);
    omp_set_num_threads(1);
    return std::pair{test::outcome_of(sim), sim.state()};
  };
  const auto [one, one_state] = run(1, 3000, nullptr);
  ASSERT_GT(one.breaks.size(), 10u);
  test::expect_bitwise_equal(one, run(2, 3000, nullptr).first);
  // Stopped half way and continued from the saved state (peak elongations included).
  const SimulationState half = run(1, 1500, nullptr).second;
  test::expect_bitwise_equal(one, run(1, 3000, &half).first);
}
