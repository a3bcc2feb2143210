// The run form of the springs (spring_runs.hpp) is the same discrete system
// as the spring arrays: every spring once, with its own ends, direction,
// length and stiffness, and the vectorised run pass gives the forces,
// energies and breaks of the one-spring-at-a-time pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/spring_runs.hpp"
#include "latdem/lattice/lattice_defects.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

double max_norm(const std::vector<Vec2>& f) {
  double m = 0.0;
  for (Vec2 x : f) m = std::max(m, norm(x));
  return m;
}

/// A lattice of 300 springs per row: long runs, several chunks each.
LatticeModel wide_model(SpringModel spring_model, Kinematics kinematics, bool with_hole = false) {
  HexLattice lattice = test::small_lattice(300, 9);
  if (with_hole)
    lattice = without_nodes(lattice, nodes_in_circle(lattice, {1.5, 0.04}, 0.025, lattice.geometry.spacing));
  return build_lattice_model(lattice, test::paper_material(0.25),
                             {spring_model, kinematics, BoundaryTreatment::consistent});
}

/// The run pass over all bands, in band order.
double run_pass(const LatticeModel& m, const SpringRuns& runs, std::span<const Vec2> u, std::vector<Vec2>& f,
                RunRuptureState* rupture, bool want_energy) {
  std::fill(f.begin(), f.end(), Vec2{});
  return add_spring_run_forces(runs, m.kinematics, u, f, rupture, 0, runs.runs.size(), want_energy);
}

}  // namespace

TEST(SpringRuns, HoldEverySpringOnceWithItsOwnEndsDirectionLengthAndStiffness) {
  for (bool hole : {false, true}) {
    const LatticeModel m = wide_model(SpringModel::k1, Kinematics::small, hole);
    const SpringRuns runs = build_spring_runs(m.springs, m.schedule);
    ASSERT_EQ(runs.slots(), m.springs.size());
    std::vector<int> seen(m.springs.size(), 0);
    for (const SpringRun& run : runs.runs) {
      for (std::uint32_t k = 0; k < run.count; ++k) {
        const SpringId e = runs.spring_of_slot[run.first_slot + k];
        ++seen[e];
        EXPECT_EQ(m.springs.node_i[e], run.first_i + k);
        EXPECT_EQ(m.springs.node_j[e], run.first_i + k + run.offset);
        EXPECT_EQ(m.springs.rest_direction[e].x, run.rest_direction.x);
        EXPECT_EQ(m.springs.rest_direction[e].y, run.rest_direction.y);
        EXPECT_EQ(m.springs.rest_length[e], run.rest_length);
        EXPECT_EQ(m.springs.stiffness_normal[e], runs.stiffness_normal[run.first_slot + k]);
      }
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
    // The regular lattice: three runs a row (along it, up-right, up-left);
    // the hole (radius 2.5 L, so it spans at most 7 rows) cuts each run it
    // crosses in two.
    const std::size_t rows = 9, rows_with_hole = 7;
    EXPECT_LE(runs.runs.size(), 3 * rows + (hole ? 3 * rows_with_hole : 0));
    EXPECT_GT(runs.runs.size(), hole ? 3 * rows : 0);
  }
}

TEST(SpringRuns, CrossingRunsAreExactlyTheSpringsIntoTheNextBand) {
  const LatticeModel m = wide_model(SpringModel::k1, Kinematics::small);
  const SpringRuns runs = build_spring_runs(m.springs, m.schedule);
  ASSERT_GT(m.schedule.bands(), 2u);
  for (std::size_t b = 0; b < m.schedule.bands(); ++b) {
    for (std::size_t r = runs.band_run_begin[b]; r < runs.band_run_begin[b + 1]; ++r) {
      const SpringRun& run = runs.runs[r];
      const bool crossing = r >= runs.band_run_crossing[b];
      EXPECT_GE(run.first_i, m.schedule.node_begin[b]);
      EXPECT_LT(run.first_i + run.count - 1, m.schedule.node_begin[b + 1]);
      const NodeId last_j = run.first_i + run.count - 1 + run.offset;
      EXPECT_EQ(crossing, run.first_i + run.offset >= m.schedule.node_begin[b + 1]) << r;
      EXPECT_EQ(crossing, last_j >= m.schedule.node_begin[b + 1]) << r;
    }
  }
}

TEST(SpringRuns, GiveTheForcesAndEnergyOfTheOneSpringAtATimePass) {
  struct Case {
    SpringModel model;
    Kinematics kinematics;
  };
  for (const Case c : {Case{SpringModel::k1, Kinematics::small}, Case{SpringModel::k1, Kinematics::finite},
                       Case{SpringModel::normal_shear, Kinematics::small}}) {
    for (bool hole : {false, true}) {
      const LatticeModel m = wide_model(c.model, c.kinematics, hole);
      const SpringRuns runs = build_spring_runs(m.springs, m.schedule);
      // 5 % of L: finite kinematics is really nonlinear.
      const auto u = test::random_displacement(m.node_count(), 5e-4, 7);
      std::vector<Vec2> f_one(m.node_count()), f_runs(m.node_count());
      const double e_one = compute_spring_forces_and_energy(m.springs, m.kinematics, u, f_one);
      const double e_runs = run_pass(m, runs, u, f_runs, nullptr, true);
      // Each spring's force is the same; only the order of the sums differs.
      const double scale = max_norm(f_one);
      for (std::size_t n = 0; n < f_one.size(); ++n) {
        ASSERT_NEAR(f_runs[n].x, f_one[n].x, 1e-13 * scale) << n;
        ASSERT_NEAR(f_runs[n].y, f_one[n].y, 1e-13 * scale) << n;
      }
      EXPECT_NEAR(e_runs, e_one, 1e-12 * e_one);
      std::vector<Vec2> f_no_energy(m.node_count());
      EXPECT_EQ(run_pass(m, runs, u, f_no_energy, nullptr, false), 0.0);
      for (std::size_t n = 0; n < f_runs.size(); ++n) ASSERT_EQ(f_no_energy[n].x, f_runs[n].x);
    }
  }
}

TEST(SpringRuns, BreakTheSpringsTheOneSpringAtATimePassBreaksAndPushBackOnlyInCompression) {
  for (Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    LatticeModel m = wide_model(SpringModel::k1, kinematics, true);
    // Capacities that a random field of 5 % of L breaks about a third of.
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    m.springs.capacity.resize(m.springs.size());
    for (std::size_t e = 0; e < m.springs.size(); ++e) {
      m.springs.capacity[e] = m.springs.stiffness_normal[e] * 2e-4 * (0.5 + uni(gen));
    }
    const SpringRuns runs = build_spring_runs(m.springs, m.schedule);
    const auto u = test::random_displacement(m.node_count(), 5e-4, 11);
    const auto v = test::random_displacement(m.node_count(), 1.0, 12);

    std::vector<std::uint8_t> broken_one(m.springs.size(), 0), broken_runs(m.springs.size(), 0);
    std::vector<SpringBreak> breaks_one, breaks_runs;
    RuptureState one{m.springs.capacity, broken_one, &breaks_one, v, 1e-6};
    std::vector<double> broken_slot;
    gather_slots(runs, broken_runs, broken_slot);
    RunRuptureState in_runs{runs.capacity, broken_slot, broken_runs, &breaks_runs, v, 1e-6};

    std::vector<Vec2> f_one(m.node_count()), f_runs(m.node_count());
    for (int pass = 0; pass < 2; ++pass) {  // the second pass sees the broken springs
      const double e_one = compute_spring_forces_and_energy(m.springs, m.kinematics, u, f_one, &one);
      const double e_runs = run_pass(m, runs, u, f_runs, &in_runs, true);
      EXPECT_NEAR(e_runs, e_one, 1e-12 * e_one);
      const double scale = max_norm(f_one);
      for (std::size_t n = 0; n < f_one.size(); ++n) ASSERT_NEAR(f_runs[n].x, f_one[n].x, 1e-13 * scale) << n;
    }
    ASSERT_GT(breaks_one.size(), m.springs.size() / 10);
    EXPECT_EQ(broken_runs, broken_one);
    std::vector<double> slot_state;
    gather_slots(runs, broken_runs, slot_state);
    EXPECT_EQ(slot_state, broken_slot);
    std::sort(breaks_runs.begin(), breaks_runs.end(), [](auto& a, auto& b) { return a.spring < b.spring; });
    ASSERT_EQ(breaks_runs.size(), breaks_one.size());
    for (std::size_t k = 0; k < breaks_one.size(); ++k) {
      EXPECT_EQ(breaks_runs[k].spring, breaks_one[k].spring);
      EXPECT_EQ(breaks_runs[k].force, breaks_one[k].force);
      EXPECT_EQ(breaks_runs[k].energy, breaks_one[k].energy);
    }
  }
}

TEST(SpringRuns, AnIrregularLatticeMakesShortRunsThatAreStillExact) {
  // Perturbed rest geometry: no two springs share n0 bitwise, so every run
  // holds one spring, and the pass still gives the same forces.
  LatticeModel m = wide_model(SpringModel::k1, Kinematics::finite);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> uni(-1e-3, 1e-3);
  for (std::size_t e = 0; e < m.springs.size(); ++e) {
    m.springs.rest_length[e] *= 1.0 + uni(gen);
    const Vec2 d = m.springs.rest_direction[e] + Vec2{uni(gen), uni(gen)};
    m.springs.rest_direction[e] = (1.0 / norm(d)) * d;
  }
  const SpringRuns runs = build_spring_runs(m.springs, m.schedule);
  EXPECT_EQ(runs.runs.size(), m.springs.size());
  const auto u = test::random_displacement(m.node_count(), 5e-4, 9);
  std::vector<Vec2> f_one(m.node_count()), f_runs(m.node_count());
  compute_spring_forces(m.springs, m.kinematics, u, f_one);
  run_pass(m, runs, u, f_runs, nullptr, false);
  const double scale = max_norm(f_one);
  for (std::size_t n = 0; n < f_one.size(); ++n) ASSERT_NEAR(f_runs[n].y, f_one[n].y, 1e-13 * scale) << n;
}
