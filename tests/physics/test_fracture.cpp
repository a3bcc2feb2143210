// Brittle fracture (docs/model.md section 5): a spring breaks at its capacity and
// not a step before, re-contacts in compression only, random strengths are
// reproducible by seed, a symmetric plate breaks in mirror pairs, and the
// energy balance gains the released energy and still closes.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>

#include "latdem/dem/spring_forces.hpp"
#include "latdem/lattice/lattice_defects.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/energy_balance.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

/// One spring along x between a fixed particle and one driven by a wall.
Simulation single_spring(double stiffness, double capacity, TimeFunction pull, double dt) {
  LatticeModel m;
  m.reference_position = {{0.0, 0.0}, {0.01, 0.0}};
  m.mass = {1e-3, 1e-3};
  m.inverse_mass = {1e3, 1e3};
  m.springs.node_i = {0};
  m.springs.node_j = {1};
  m.springs.rest_direction = {{1.0, 0.0}};
  m.springs.rest_length = {0.01};
  m.springs.stiffness_normal = {stiffness};
  m.springs.capacity = {capacity};
  m.kinematics = Kinematics::finite;
  return Simulation(SimulationSetup{m,
                                    {{"fixed", {0}, TimeFunction::constant(0.0), TimeFunction::constant(0.0)},
                                     {"pull", {1}, pull, TimeFunction::constant(0.0)}},
                                    {},
                                    dt});
}

/// The Section 5 case shrunk to nx = 60 (19 rows, the hole scaled with L),
/// strength low enough that it breaks within 2.5 ms.
io::BuiltCase reduced_fracture_case(const std::string& which, std::vector<std::string> extra = {}) {
  std::vector<std::string> o = {"lattice.subdivisions=60",  "lattice.rows=19",
                                "defects[0].radius=0.0167", "defects[0].centre=[0.2, 0.05196152422706632]",
                                "fracture.strength=40e6",   "time.end_time=2.5e-3"};
  if (which == "heterogeneous") o.push_back("fracture.standard_deviation=4e6");
  o.insert(o.end(), extra.begin(), extra.end());
  return io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/plate-fracture-" + which + ".toml", o));
}

std::vector<SpringBreak> run_to_end(const io::BuiltCase& c) {
  Simulation sim(c.setup);
  for (std::int64_t n = 0; n < c.steps; ++n) sim.step();
  return sim.breaks();
}

}  // namespace

TEST(Rupture, ASpringBreaksAtItsCapacityAndNotAStepBefore) {
  const double K = 1e8, R = 1234.5, v = 0.1, dt = 1e-8;
  Simulation sim = single_spring(K, R, TimeFunction::ramp(v, 1.0), dt);
  // Elongation after step n is v n dt exactly: the first n with K v n dt >= R.
  const auto expected = static_cast<std::int64_t>(std::ceil(R / (K * v * dt)));
  std::int64_t broke_at = -1;
  for (std::int64_t n = 1; n <= expected + 5; ++n) {
    sim.step();
    if (broke_at < 0 && sim.broken_count() == 1) broke_at = n;
    if (n < expected) {
      ASSERT_EQ(sim.broken_count(), 0u) << "step " << n;
      // Intact: the wall feels K h.
      ASSERT_NEAR(sim.wall_reaction(1).x, -K * v * static_cast<double>(n) * dt, 1e-9 * R);
    }
  }
  EXPECT_EQ(broke_at, expected);
  ASSERT_EQ(sim.breaks().size(), 1u);
  EXPECT_GE(sim.breaks()[0].force, R);
  EXPECT_LT(sim.breaks()[0].force, R + K * v * dt);
  EXPECT_DOUBLE_EQ(sim.breaks()[0].time, static_cast<double>(expected) * dt);
  EXPECT_EQ(sim.wall_reaction(1).x, 0.0);  // no tension after the break
}

TEST(Rupture, ABrokenSpringPushesBackInCompressionOnlyAndNeverPullsAgain) {
  const double K = 1e8, R = 500.0, dt = 1e-8;
  // Pull past the capacity, then push the ends together, then pull again.
  const TimeFunction motion = TimeFunction::table({0.0, 1e-5, 2e-5, 3e-5}, {0.0, 2e-5, -1e-5, 2e-5});
  Simulation sim = single_spring(K, R, motion, dt);
  while (sim.time() < 3e-5 - 0.5 * dt) {
    sim.step();
    const double h = motion.value(sim.time());
    if (sim.broken_count() == 0) continue;
    const double expected = h <= 0.0 ? K * h : 0.0;  // force of the spring on the pulled particle, -x is tension
    ASSERT_NEAR(-sim.wall_reaction(1).x, expected, 1e-6 * K * 1e-5) << "t = " << sim.time() << ", h = " << h;
  }
  EXPECT_EQ(sim.breaks().size(), 1u);
}

TEST(Rupture, RecontactForceIsKhInCompressionAndZeroInTension) {
  LatticeModel m =
      build_lattice_model(test::small_lattice(3, 2), test::paper_material(), {SpringModel::k1, Kinematics::small});
  std::vector<Vec2> u(m.node_count());
  const NodeId j = m.springs.node_j[0];
  const double K = m.springs.stiffness_normal[0];
  for (double h : {-2e-6, -1e-7, 0.0, 1e-7, 2e-6}) {
    u[j] = h * m.springs.rest_direction[0];
    const Vec2 f = spring_force_on_i(m.springs, m.kinematics, u, 0, /*broken=*/true);
    EXPECT_NEAR(dot(f, m.springs.rest_direction[0]), h <= 0 ? K * h : 0.0, 1e-9 * K * 2e-6) << h;
    EXPECT_NEAR(spring_energy(m.springs, m.kinematics, u, 0, true), h <= 0 ? 0.5 * K * h * h : 0.0, 1e-20) << h;
  }
}

TEST(Fracture, EqualSeedsGiveIdenticalBreakLogsAndDifferentSeedsDifferentOnes) {
  const auto a = run_to_end(reduced_fracture_case("heterogeneous"));
  const auto b = run_to_end(reduced_fracture_case("heterogeneous"));
  const auto c = run_to_end(reduced_fracture_case("heterogeneous", {"fracture.seed=2008"}));
  ASSERT_GT(a.size(), 100u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].spring, b[k].spring) << k;
    ASSERT_EQ(a[k].time, b[k].time) << k;
    ASSERT_EQ(a[k].force, b[k].force) << k;
  }
  std::size_t same = 0;
  while (same < std::min(a.size(), c.size()) && a[same].spring == c[same].spring && a[same].time == c[same].time)
    ++same;
  EXPECT_LT(same, 10u) << "a different seed should change the break log early";
}

TEST(Fracture, HomogeneousPlateBreaksInMirrorPairsAboutItsLongAxis) {
  const io::BuiltCase c = reduced_fracture_case("homogeneous");
  const auto breaks = run_to_end(c);
  const Triangulation& lat = c.lattice;
  const double axis = 9 * c.spacing * std::sqrt(3.0) / 2;  // row 9 of 19
  const auto mirror_of = [&](const SpringBreak& b) {
    const Vec2 m = 0.5 * (lat.position[lat.spring_i[b.spring]] + lat.position[lat.spring_j[b.spring]]);
    return Vec2{m.x, 2 * axis - m.y};
  };
  // Walk the log step by step: each break's mirror image breaks in the same step.
  std::size_t paired = 0;
  for (std::size_t k = 0; k < breaks.size(); ++k) {
    const Vec2 target = mirror_of(breaks[k]);
    bool found = false;
    for (std::size_t q = 0; q < breaks.size() && breaks[q].time <= breaks[k].time; ++q) {
      if (breaks[q].time != breaks[k].time) continue;
      const Vec2 m =
          0.5 * (lat.position[lat.spring_i[breaks[q].spring]] + lat.position[lat.spring_j[breaks[q].spring]]);
      if (norm(m - target) < 1e-9) found = true;
    }
    if (!found) break;
    ++paired;
  }
  RecordProperty("breaks", static_cast<int>(breaks.size()));
  RecordProperty("mirror_paired_breaks", static_cast<int>(paired));
  ASSERT_GT(breaks.size(), 100u);
  // Measured: the first 427 of 989 breaks pair up. Then round-off decides:
  // mirror springs sum their forces in a different order, and once two of
  // them straddle their capacity within an ulp, one breaks a step earlier.
  EXPECT_GE(paired, 200u);
}

TEST(Fracture, EnergyBalanceWithReleasedEnergyClosesToOneMillionthOfTheWork) {
  // Velocity Verlet's balance error is O(dt^2) through the breaks and the
  // re-contacts (measured: 9e-5 at 0.1 of the bound, 2.3e-5 at 0.05); at
  // 0.01 of the bound it is below 1e-6.
  const io::BuiltCase c = reduced_fracture_case("heterogeneous", {"time.safety=0.01"});
  Simulation sim(c.setup);
  const double worst = test::worst_energy_balance(sim, c.steps, 200);
  ASSERT_GT(sim.broken_count(), 500u);
  ASSERT_GT(sim.fracture_energy(), 1e-3 * sim.external_work());
  RecordProperty("balance", fmt::format("{:.3e}", worst / sim.external_work()));
  EXPECT_LT(worst, 1e-6 * sim.external_work());
}

TEST(Defects, AHoleRemovesTheParticlesInsideAndTheirSpringsAndTriangles) {
  const HexLattice lat = test::small_lattice(20, 15);
  const Vec2 centre{0.1, 0.06};
  const NodeSet inside = nodes_in_circle(lat, centre, 0.025, lat.geometry.spacing);
  const HexLattice holed = without_nodes(lat, inside);
  EXPECT_EQ(holed.node_count(), lat.node_count() - inside.size());
  for (const Vec2& p : holed.position) EXPECT_GT(norm(p - centre), 0.025);
  for (std::size_t e = 0; e < holed.spring_count(); ++e) {
    EXPECT_NEAR(norm(holed.position[holed.spring_j[e]] - holed.position[holed.spring_i[e]]), 0.01, 1e-12);
    EXPECT_TRUE(holed.spring_triangles[e] == 1 || holed.spring_triangles[e] == 2);
  }
  // Springs around the hole border one triangle now.
  std::size_t on_free_edges = 0, before = 0;
  for (auto k : holed.spring_triangles) on_free_edges += k == 1;
  for (auto k : lat.spring_triangles) before += k == 1;
  EXPECT_GT(on_free_edges, before);
}

TEST(Defects, ASlitAcrossTheStripSeparatesItUnderTension) {
  // A slit from bottom to top at mid-length: the springs it crosses start
  // broken, so pulling the right end away never reaches the left half.
  const HexLattice lat = test::small_lattice(20, 7);
  const auto cut = springs_crossing(lat, {0.1025, -0.01}, {0.1025, 0.1});
  ASSERT_FALSE(cut.empty());
  for (SpringId e : cut) {
    const double xi = lat.position[lat.spring_i[e]].x, xj = lat.position[lat.spring_j[e]].x;
    EXPECT_LT(std::min(xi, xj), 0.1025);
    EXPECT_GT(std::max(xi, xj), 0.1025);
  }
  LatticeModel m = build_lattice_model(lat, test::paper_material(), {SpringModel::k1, Kinematics::finite});
  SimulationSetup setup{m,
                        {{"left", edge_nodes(lat, LatticeEdge::left), TimeFunction::constant(0.0), std::nullopt},
                         {"right", edge_nodes(lat, LatticeEdge::right), TimeFunction::ramp(0.1, 1.0), std::nullopt}},
                        {},
                        1e-8};
  setup.initially_broken = cut;
  Simulation sim(setup);
  for (int n = 0; n < 2000; ++n) sim.step();
  EXPECT_EQ(sim.broken_count(), cut.size());
  EXPECT_TRUE(sim.breaks().empty());                 // started broken: not breaks
  EXPECT_GT(std::abs(sim.wall_reaction(1).x), 1.0);  // the right half is being pulled
  // The left half never feels it (to round-off of |d| - L at h = 0, 1e-19 m).
  EXPECT_LT(std::abs(sim.wall_reaction(0).x), 1e-12);
  for (NodeId n = 0; n < lat.node_count(); ++n)
    if (lat.position[n].x < 0.1) EXPECT_LT(norm(sim.displacement()[n]), 1e-15) << n;
}

TEST(Defects, AWeakZoneScalesTheCapacityOfTheSpringsInside) {
  const io::BuiltCase plain =
      io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/plate-fracture-homogeneous.toml",
                                   {"lattice.subdivisions=60", "lattice.rows=19", "defects[0].radius=0.0167"}));
  const io::BuiltCase weak = io::build_case(io::load_case(
      std::string(LATDEM_SOURCE_DIR) + "/cases/plate-fracture-homogeneous.toml",
      {"lattice.subdivisions=60", "lattice.rows=19",
       "defects[0]={ kind = \"weak_zone\", factor = 0.25, circle = { centre = [0.2, 0.05], radius = 0.02 } }"}));
  const auto inside = springs_in_circle(weak.lattice, {0.2, 0.05}, 0.02);
  ASSERT_FALSE(inside.empty());
  const double full = 250e6 * effective_area(weak.spacing, 0.01);
  const auto& cap = weak.setup.model.springs.capacity;
  std::size_t weakened = 0;
  for (std::size_t e = 0; e < cap.size(); ++e) {
    const bool in = std::binary_search(inside.begin(), inside.end(), static_cast<SpringId>(e));
    EXPECT_DOUBLE_EQ(cap[e], in ? 0.25 * full : full);
    weakened += in;
  }
  EXPECT_EQ(weakened, inside.size());
  EXPECT_LT(plain.lattice.node_count(), weak.lattice.node_count());  // the hole removed particles, the weak zone none
}
