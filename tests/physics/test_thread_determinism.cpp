// Results do not depend on the number of threads: the step sweeps the bands
// of the lattice (band_schedule.hpp, simulation_sweep.cpp) and adds every
// particle's forces in an order fixed by the lattice, so 1, 2 and 3 threads
// give bitwise the same states, energies, reactions and break logs. The
// lattices here are small, so the tests let the step use threads from the
// first particle on (SimulationSetup::parallel_from_particles = 0).
#include <gtest/gtest.h>

#include <omp.h>

#include "latdem_io/setup/case_setup.hpp"
#include "support/simulation_outcome.hpp"

using namespace latdem;

namespace {

using Outcome = test::SimulationOutcome;

Outcome run_with_threads(int threads, const std::string& case_file, const std::vector<std::string>& overrides,
                         std::int64_t steps) {
  omp_set_num_threads(threads);
  io::BuiltCase c = io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/" + case_file, overrides));
  c.setup.parallel_from_particles = 0;
  Simulation sim(c.setup);
  for (std::int64_t n = 1; n <= steps; ++n) sim.step(n == steps);
  const Outcome o = test::outcome_of(sim);
  omp_set_num_threads(1);
  return o;
}

}  // namespace

TEST(ThreadDeterminism, ElasticPlateIsBitwiseTheSameOnOneTwoAndThreeThreads) {
  // The Section 4 plate: elastic central springs, whose springs across the
  // threads' boundaries each thread computes for its own particles.
  for (const char* kinematics : {"springs.kinematics=small", "springs.kinematics=finite"}) {
    const Outcome one = run_with_threads(1, "plate-elastic.toml", {kinematics}, 2000);
    EXPECT_NE(one.reactions.at(1).x, 0.0);  // the moving wall CD
    test::expect_bitwise_equal(one, run_with_threads(2, "plate-elastic.toml", {kinematics}, 2000));
    test::expect_bitwise_equal(one, run_with_threads(3, "plate-elastic.toml", {kinematics}, 2000));
  }
}

TEST(ThreadDeterminism, FractureRunIsBitwiseTheSameOnOneTwoAndThreeThreads) {
  // The Section 5 lattice, weak enough to break within 3000 steps.
  const std::vector<std::string> o = {"fracture.strength=8e6", "fracture.standard_deviation=0.8e6", "time.safety=0.2"};
  const Outcome one = run_with_threads(1, "plate-fracture-heterogeneous.toml", o, 3000);
  ASSERT_GT(one.breaks.size(), 10u);
  test::expect_bitwise_equal(one, run_with_threads(2, "plate-fracture-heterogeneous.toml", o, 3000));
  test::expect_bitwise_equal(one, run_with_threads(3, "plate-fracture-heterogeneous.toml", o, 3000));
}

TEST(ThreadDeterminism, SpringAreaModelIsBitwiseTheSameOnOneAndTwoThreads) {
  // nx = 340: 99 rows, 100 000 springs.
  const std::vector<std::string> o = {"lattice.subdivisions=340", "springs.model=central_area",
                                      "material.poisson_ratio=0.2", "springs.kinematics=finite", "time.dt=auto"};
  const Outcome one = run_with_threads(1, "plate-elastic.toml", o, 800);
  test::expect_bitwise_equal(one, run_with_threads(2, "plate-elastic.toml", o, 800));
}

TEST(ThreadDeterminism, RandomLatticeIsBitwiseTheSameOnOneTwoAndThreeThreads) {
  // The plate with a hole on a random lattice (triangle_springs: the indexed
  // force pass with its couplings), coarsened.
  const std::vector<std::string> o = {"lattice.spacing=0.005", "time.end_time=2e-5"};
  const Outcome one = run_with_threads(1, "plate-with-hole.toml", o, 400);
  test::expect_bitwise_equal(one, run_with_threads(2, "plate-with-hole.toml", o, 400));
  test::expect_bitwise_equal(one, run_with_threads(3, "plate-with-hole.toml", o, 400));
}
