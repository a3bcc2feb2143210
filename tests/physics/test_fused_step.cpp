// The fused step (one sweep over the bands: Simulation::step_by_sweep) is the
// velocity-Verlet step of separate passes over the whole arrays, to the bit:
// same kicks, same forces added in the same order at every particle, same
// walls, loads, reactions and work, on one thread or several.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include "latdem/dem/simulation.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/param_names.hpp"
#include "support/simulation_outcome.hpp"

using namespace latdem;

namespace {

struct Options {
  Kinematics kinematics = Kinematics::small;
  SpringModel spring_model = SpringModel::k1;
  bool fracture = false;
};

std::string options_label(const Options& o) {
  return std::string(spring_model_name(o.spring_model)) + "_" + kinematics_label(o.kinematics) +
         (o.fracture ? "_fracture" : "");
}
void PrintTo(const Options& o, std::ostream* os) {
  *os << options_label(o);
}

/// Capacities that break springs within a run, unequal so that they break
/// one by one: K times `elongation` (m) times 1 to 3.2.
void give_weak_capacities(LatticeModel& model, double elongation) {
  model.springs.capacity.resize(model.springs.size());
  for (std::size_t e = 0; e < model.springs.size(); ++e)
    model.springs.capacity[e] =
        model.springs.stiffness_normal[e] * elongation * (1.0 + 0.37 * static_cast<double>(e % 7));
}

/// A strip with everything the step handles: a clamped end, an end pushed
/// in x and free in y, a load with a table factor (also on wall particles),
/// damping, the consistent boundary (masses and stiffnesses that vary).
SimulationSetup strip_setup(const Options& o) {
  const HexLattice lattice = test::small_lattice(60, 23);
  LatticeModel model = build_lattice_model(lattice, test::paper_material(0.25),
                                           {o.spring_model, o.kinematics, BoundaryTreatment::consistent});
  if (o.fracture) give_weak_capacities(model, 2e-6);
  const NodeSet left = edge_nodes(lattice, LatticeEdge::left), right = edge_nodes(lattice, LatticeEdge::right);
  NodeSet loaded = nodes_in_box(lattice, {0.2, 0.0}, {0.6, 0.05}, lattice.geometry.spacing);
  loaded.push_back(left[3]);  // a load on a clamped particle goes into the wall
  SimulationSetup setup{std::move(model),
                        {{"clamp", left, TimeFunction::constant(0.0), TimeFunction::constant(0.0)},
                         {"push", right, TimeFunction::ramp(-2.0, -1e-4), std::nullopt}},
                        {{"table", loaded, {150.0, -400.0}, TimeFunction::table({0.0, 2e-5, 6e-5}, {0.0, 1.0, -0.5})}},
                        0.0,
                        /*damping=*/300.0};
  setup.dt = 0.4 * critical_time_step(setup.model);
  setup.parallel_from_particles = 0;
  return setup;
}

using Outcome = test::SimulationOutcome;

/// Runs `steps` steps of the setup on `threads` threads, fused or by passes
/// (the energy every 50 steps), and returns where it ends.
Outcome run_setup(SimulationSetup setup, bool fused, int threads, int steps) {
  omp_set_num_threads(threads);
  setup.fused_step = fused;
  Simulation sim(setup);
  for (int n = 1; n <= steps; ++n) sim.step(n % 50 == 0);
  const Outcome out = test::outcome_of(sim);
  omp_set_num_threads(1);
  return out;
}

Outcome run(const Options& o, bool fused, int threads, int steps) {
  return run_setup(strip_setup(o), fused, threads, steps);
}

class FusedStep : public testing::TestWithParam<Options> {};

}  // namespace

TEST_P(FusedStep, IsBitwiseTheStepBySeparatePassesOnOneAndSeveralThreads) {
  const Outcome passes = run(GetParam(), false, 1, 400);
  EXPECT_GT(std::abs(passes.external_work), 0.0);
  if (GetParam().fracture) EXPECT_GT(passes.breaks.size(), 10u);
  test::expect_bitwise_equal(passes, run(GetParam(), true, 1, 400));
  test::expect_bitwise_equal(passes, run(GetParam(), true, 2, 400));
  test::expect_bitwise_equal(passes, run(GetParam(), true, 3, 400));
}

INSTANTIATE_TEST_SUITE_P(Models, FusedStep,
                         testing::Values(Options{Kinematics::small, SpringModel::k1, false},
                                         Options{Kinematics::finite, SpringModel::k1, false},
                                         Options{Kinematics::small, SpringModel::normal_shear, false},
                                         Options{Kinematics::finite, SpringModel::central_area, false},
                                         Options{Kinematics::small, SpringModel::k1, true},
                                         Options{Kinematics::finite, SpringModel::k2, true},
                                         Options{Kinematics::finite, SpringModel::triangle_springs, false},
                                         Options{Kinematics::small, SpringModel::triangle_springs, true}),
                         [](const testing::TestParamInfo<Options>& p) { return options_label(p.param); });

namespace {

/// A random lattice (slabs of y by connectivity) with a clamped end, a pushed
/// end, a traction-like weighted load, damping and, optionally, weak springs.
const Triangulation& random_plate() {
  static const Triangulation t = build_random_lattice({0.3, 0.08, 0.004, 3});
  return t;
}

LatticeModel random_plate_model(Kinematics kinematics) {
  return build_lattice_model(random_plate(), test::paper_material(0.3),
                             {SpringModel::triangle_springs, kinematics, BoundaryTreatment::consistent});
}

Outcome run_random(bool fracture, bool fused, int threads, int steps) {
  const Triangulation& t = random_plate();
  LatticeModel model = random_plate_model(Kinematics::finite);
  if (fracture) give_weak_capacities(model, 1e-6);
  NodeSet left, right, loaded;
  for (NodeId n = 0; n < t.node_count(); ++n) {
    if (t.position[n].x == 0.0) left.push_back(n);
    if (t.position[n].x == 0.3) right.push_back(n);
    if (t.position[n].y == 0.08 && t.position[n].x > 0.1 && t.position[n].x < 0.2) loaded.push_back(n);
  }
  std::vector<double> weight(loaded.size());
  for (std::size_t k = 0; k < weight.size(); ++k) weight[k] = 0.5 + 0.1 * static_cast<double>(k % 5);
  SimulationSetup setup{std::move(model),
                        {{"clamp", left, TimeFunction::constant(0.0), TimeFunction::constant(0.0)},
                         {"push", right, TimeFunction::ramp(-2.0, -1e-4), std::nullopt}},
                        {{"press", loaded, {0.0, -300.0}, TimeFunction::constant(1.0), weight}},
                        0.0,
                        /*damping=*/300.0};
  setup.dt = 0.4 * critical_time_step(setup.model);
  setup.parallel_from_particles = 0;
  return run_setup(std::move(setup), fused, threads, steps);
}

}  // namespace

TEST(FusedStepOnARandomLattice, HasSeveralBandsAndIsBitwiseTheStepByPassesOnOneAndSeveralThreads) {
  const LatticeModel model = random_plate_model(Kinematics::finite);
  EXPECT_GE(model.schedule.bands(), 4u) << "slabs of y";
  // Every spring joins its band or the next, as the passes need.
  const auto band_of = [&](NodeId n) {
    return static_cast<std::size_t>(
               std::upper_bound(model.schedule.node_begin.begin(), model.schedule.node_begin.end(), n) -
               model.schedule.node_begin.begin()) -
           1;
  };
  for (std::size_t e = 0; e < model.springs.size(); ++e)
    EXPECT_LE(band_of(model.springs.node_j[e]) - band_of(model.springs.node_i[e]), 1u) << e;
  for (const bool fracture : {false, true}) {
    const Outcome passes = run_random(fracture, false, 1, 300);
    EXPECT_GT(std::abs(passes.external_work), 0.0);
    if (fracture) EXPECT_GT(passes.breaks.size(), 10u);
    test::expect_bitwise_equal(passes, run_random(fracture, true, 1, 300));
    test::expect_bitwise_equal(passes, run_random(fracture, true, 2, 300));
    test::expect_bitwise_equal(passes, run_random(fracture, true, 3, 300));
    test::expect_bitwise_equal(passes, run_random(fracture, false, 2, 300));
  }
}

namespace {

/// The random lattice of run_random in small kinematics, with springs broken
/// before the start (a slit: contact only) and, optionally, weak springs:
/// the triangles' elements' re-contact law and dropped couplings, each edge
/// breaking on its own.
Outcome run_random_small(bool fracture, bool fused, int threads, int steps) {
  const Triangulation& t = random_plate();
  LatticeModel model = random_plate_model(Kinematics::small);
  if (fracture) give_weak_capacities(model, 1e-6);
  NodeSet left, right;
  for (NodeId n = 0; n < t.node_count(); ++n) {
    if (t.position[n].x == 0.0) left.push_back(n);
    if (t.position[n].x == 0.3) right.push_back(n);
  }
  SimulationSetup setup{std::move(model),
                        {{"clamp", left, TimeFunction::constant(0.0), TimeFunction::constant(0.0)},
                         {"pull", right, TimeFunction::ramp(2.0, 1e-4), std::nullopt}},
                        {},
                        0.0,
                        /*damping=*/0.0};
  for (SpringId e = 0; e < setup.model.springs.size(); e += 13) setup.initially_broken.push_back(e);
  setup.dt = 0.4 * critical_time_step(setup.model);
  setup.parallel_from_particles = 0;
  const Simulation probe(setup);
  EXPECT_TRUE(!probe.layout().elements.empty() && probe.layout().elements.front().breakable()) << "the elements";
  return run_setup(std::move(setup), fused, threads, steps);
}

}  // namespace

TEST(FusedStepOnARandomLattice, WithBrokenSpringsInSmallKinematicsIsBitwiseTheStepByPassesOnOneAndSeveralThreads) {
  for (const bool fracture : {false, true}) {
    const Outcome passes = run_random_small(fracture, false, 1, 300);
    EXPECT_GT(std::abs(passes.external_work), 0.0);
    if (fracture) EXPECT_GT(passes.breaks.size(), 10u);
    test::expect_bitwise_equal(passes, run_random_small(fracture, true, 1, 300));
    test::expect_bitwise_equal(passes, run_random_small(fracture, true, 2, 300));
    test::expect_bitwise_equal(passes, run_random_small(fracture, true, 3, 300));
    test::expect_bitwise_equal(passes, run_random_small(fracture, false, 3, 300));
  }
}
