// Results do not depend on the number of threads: the step sweeps the bands
// of the lattice (band_schedule.hpp, simulation_sweep.cpp) and adds every
// particle's forces in an order fixed by the lattice, so 1, 2 and 3 threads
// give bitwise the same states, energies, reactions and break logs. The
// lattices here are small, so the tests let the step use threads from the
// first particle on (SimulationSetup::parallel_from_particles = 0).
#include <gtest/gtest.h>

#include <omp.h>

#include "latdem_io/case_setup.hpp"

using namespace latdem;

namespace {

struct Outcome {
  std::vector<Vec2> u, v;
  std::vector<SpringBreak> breaks;
  double energy = 0.0;
  std::vector<Vec2> reactions;
  double work = 0.0;
};

Outcome run_with_threads(int threads, const std::string& case_file, const std::vector<std::string>& overrides,
                         std::int64_t steps) {
  omp_set_num_threads(threads);
  io::BuiltCase c = io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/" + case_file, overrides));
  c.setup.parallel_from_particles = 0;
  Simulation sim(c.setup);
  for (std::int64_t n = 1; n <= steps; ++n) sim.step(n == steps);
  Outcome o{{sim.displacement().begin(), sim.displacement().end()},
            {sim.velocity().begin(), sim.velocity().end()},
            sim.breaks(),
            sim.elastic_energy()};
  for (std::size_t w = 0; w < sim.walls().size(); ++w) o.reactions.push_back(sim.wall_reaction(w));
  o.work = sim.external_work();
  omp_set_num_threads(1);
  return o;
}

void expect_identical(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.u.size(), b.u.size());
  for (std::size_t n = 0; n < a.u.size(); ++n) {
    ASSERT_EQ(a.u[n].x, b.u[n].x) << n;
    ASSERT_EQ(a.u[n].y, b.u[n].y) << n;
    ASSERT_EQ(a.v[n].x, b.v[n].x) << n;
    ASSERT_EQ(a.v[n].y, b.v[n].y) << n;
  }
  ASSERT_EQ(a.breaks.size(), b.breaks.size());
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    ASSERT_EQ(a.breaks[k].spring, b.breaks[k].spring);
    ASSERT_EQ(a.breaks[k].time, b.breaks[k].time);
    ASSERT_EQ(a.breaks[k].energy, b.breaks[k].energy);
  }
  EXPECT_EQ(a.energy, b.energy);
  ASSERT_EQ(a.reactions.size(), b.reactions.size());
  for (std::size_t w = 0; w < a.reactions.size(); ++w) {
    EXPECT_EQ(a.reactions[w].x, b.reactions[w].x);
    EXPECT_EQ(a.reactions[w].y, b.reactions[w].y);
  }
  EXPECT_EQ(a.work, b.work);
}

}  // namespace

TEST(ThreadDeterminism, ElasticPlateIsBitwiseTheSameOnOneTwoAndThreeThreads) {
  // The Section 4 plate: elastic central springs, whose springs across the
  // threads' boundaries each thread computes for its own particles.
  for (const char* kinematics : {"springs.kinematics=small", "springs.kinematics=finite"}) {
    const Outcome one = run_with_threads(1, "plate-elastic.toml", {kinematics}, 2000);
    EXPECT_NE(one.reactions.at(1).x, 0.0);  // the moving wall CD
    expect_identical(one, run_with_threads(2, "plate-elastic.toml", {kinematics}, 2000));
    expect_identical(one, run_with_threads(3, "plate-elastic.toml", {kinematics}, 2000));
  }
}

TEST(ThreadDeterminism, FractureRunIsBitwiseTheSameOnOneTwoAndThreeThreads) {
  // The Section 5 lattice, weak enough to break within 3000 steps.
  const std::vector<std::string> o = {"fracture.strength=8e6", "fracture.standard_deviation=0.8e6", "time.safety=0.2"};
  const Outcome one = run_with_threads(1, "plate-fracture-heterogeneous.toml", o, 3000);
  ASSERT_GT(one.breaks.size(), 10u);
  expect_identical(one, run_with_threads(2, "plate-fracture-heterogeneous.toml", o, 3000));
  expect_identical(one, run_with_threads(3, "plate-fracture-heterogeneous.toml", o, 3000));
}

TEST(ThreadDeterminism, SpringAreaModelIsBitwiseTheSameOnOneAndTwoThreads) {
  // nx = 340: 99 rows, 100 000 springs.
  const std::vector<std::string> o = {"lattice.subdivisions=340", "springs.model=central_area",
                                      "material.poisson_ratio=0.2", "springs.kinematics=finite", "time.dt=auto"};
  const Outcome one = run_with_threads(1, "plate-elastic.toml", o, 800);
  expect_identical(one, run_with_threads(2, "plate-elastic.toml", o, 800));
}
