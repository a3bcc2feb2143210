// Loads and prescribed wall motions: a damped run settles on the static
// solution of the same loads, a tabulated wall motion is followed exactly,
// and the work of loads and walls is what the plate stores.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem/dem/stability.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

struct Strip {
  HexLattice lattice = test::small_lattice(20, 7);
  LatticeModel model = build_lattice_model(lattice, test::paper_material(), {});
  NodeSet left = edge_nodes(lattice, LatticeEdge::left);
  NodeSet right = edge_nodes(lattice, LatticeEdge::right);
};

}  // namespace

TEST(Loading, DampedRunUnderNodalLoadsSettlesOnTheStaticSolution) {
  Strip s;
  // Cantilever: left end clamped, a downward and a pulling load on the right end.
  const Vec2 force{200.0, -50.0};  // N per node
  SimulationSetup setup{s.model,
                        {{"clamp", s.left, TimeFunction::constant(0.0), TimeFunction::constant(0.0)}},
                        {{"tip", s.right, force}},
                        0.5 * critical_time_step(s.model),
                        /*damping=*/4000.0};
  Simulation sim(setup);
  for (int n = 0; n < 60000; ++n) sim.step();

  std::vector<PrescribedComponent> clamp;
  for (NodeId n : s.left) clamp.insert(clamp.end(), {{n, 0, 0.0}, {n, 1, 0.0}});
  std::vector<Vec2> f_ext(s.model.node_count());
  for (NodeId n : s.right) f_ext[n] = force;
  const auto u_static = solve_linear_static(s.model, clamp, f_ext);
  double worst = 0.0, largest = 0.0;
  for (std::size_t n = 0; n < u_static.size(); ++n) {
    worst = std::max(worst, norm(sim.displacement()[n] - u_static[n]));
    largest = std::max(largest, norm(u_static[n]));
  }
  EXPECT_LT(worst, 1e-6 * largest);
  // In equilibrium the clamp holds the load: reaction = -(sum of loads).
  const Vec2 r = sim.wall_reaction(0);
  const double total_x = force.x * static_cast<double>(s.right.size());
  const double total_y = force.y * static_cast<double>(s.right.size());
  EXPECT_NEAR(r.x, total_x, 1e-6 * std::abs(total_x));  // springs pull the clamp toward the load
  EXPECT_NEAR(r.y, total_y, 1e-6 * std::abs(total_x));
}

TEST(Loading, TabulatedWallMotionIsFollowedAndItsWorkIsStored) {
  Strip s;
  const TimeFunction table = TimeFunction::table({0.0, 1e-4, 2e-4, 3e-4}, {0.0, 2e-5, 2e-5, -1e-5});
  SimulationSetup setup{s.model,
                        {{"fixed", s.left, TimeFunction::constant(0.0), TimeFunction::constant(0.0)},
                         {"driven", s.right, table, std::nullopt}},
                        {{"side", edge_nodes(s.lattice, LatticeEdge::top), {0.0, 30.0}, TimeFunction::ramp(1e4, 1.0)}},
                        0.1 * critical_time_step(s.model),
                        0.0};
  Simulation sim(setup);
  double worst_balance = 0.0;
  while (sim.time() < 4e-4) {
    sim.step(true);
    for (NodeId n : s.right) ASSERT_DOUBLE_EQ(sim.displacement()[n].x, table.value(sim.time()));
    worst_balance =
        std::max(worst_balance, std::abs(sim.kinetic_energy() + sim.elastic_energy() - sim.external_work()));
  }
  EXPECT_DOUBLE_EQ(sim.displacement()[s.right[0]].x, -1e-5);  // held after the last row
  EXPECT_GT(sim.external_work(), 0.0);
  // The kinks excite the lattice's top modes, whose Verlet energy oscillates
  // by ~(omega dt)^2 / 8 = 5e-3 of theirs: the balance closes to that level,
  // 5e-5 of the work here (a rate-based work rule missed it by 1e-3).
  EXPECT_LT(worst_balance, 1e-4 * sim.external_work());
}

TEST(TimeFunction, RampTableAndConstantGiveValueAndRate) {
  const TimeFunction ramp = TimeFunction::ramp(-1.0, -2e-3);
  EXPECT_DOUBLE_EQ(ramp.value(1e-3), -1e-3);
  EXPECT_DOUBLE_EQ(ramp.rate_at(1e-3), -1.0);
  EXPECT_DOUBLE_EQ(ramp.value(5e-3), -2e-3);
  EXPECT_DOUBLE_EQ(ramp.rate_at(5e-3), 0.0);
  const TimeFunction table = TimeFunction::table({0.0, 1.0, 3.0}, {0.0, 2.0, 1.0});
  EXPECT_DOUBLE_EQ(table.value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(table.value(2.0), 1.5);
  EXPECT_DOUBLE_EQ(table.rate_at(2.0), -0.5);
  EXPECT_DOUBLE_EQ(table.value(10.0), 1.0);
  EXPECT_DOUBLE_EQ(table.rate_at(10.0), 0.0);
  EXPECT_DOUBLE_EQ(TimeFunction::constant(3.0).value(7.0), 3.0);
}

TEST(Loading, AnInitialVelocityGivesTheMomentumAndEnergyItShould) {
  // The whole strip launched at v, no wall: it translates rigidly (every
  // spring keeps its length, so no force), with momentum M v and kinetic
  // energy M v^2 / 2 for ever. A clamped end keeps its wall's zero velocity.
  Strip s;
  const Vec2 v{2.0, -1.0};
  double mass = 0.0;
  for (double m : s.model.mass) mass += m;
  SimulationSetup free_flight{s.model, {}, {}, 0.2 * critical_time_step(s.model), 0.0};
  free_flight.initial_velocities = {{all_nodes(s.lattice), v}};
  Simulation sim(free_flight);
  EXPECT_NEAR(sim.kinetic_energy(), 0.5 * mass * dot(v, v), 1e-12 * mass);
  for (int n = 0; n < 500; ++n) sim.step();
  for (std::size_t k = 0; k < s.lattice.node_count(); ++k) {
    EXPECT_NEAR(sim.displacement()[k].x, v.x * sim.time(), 1e-15);
    EXPECT_NEAR(sim.displacement()[k].y, v.y * sim.time(), 1e-15);
  }
  EXPECT_NEAR(sim.kinetic_energy(), 0.5 * mass * dot(v, v), 1e-12 * mass);

  SimulationSetup clamped{s.model,
                          {{"clamp", s.left, TimeFunction::constant(0.0), TimeFunction::constant(0.0)}},
                          {},
                          0.2 * critical_time_step(s.model),
                          0.0};
  clamped.initial_velocities = {{all_nodes(s.lattice), v}};
  const Simulation held(clamped);
  for (NodeId k : s.left) EXPECT_EQ(norm(held.velocity()[k]), 0.0);
  EXPECT_EQ(held.velocity()[s.right.front()].x, v.x);
}
