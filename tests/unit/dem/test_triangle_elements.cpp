// The triangle_springs law triangle by triangle (dem/triangle_elements.hpp):
// the same forces and energy as the springs-and-couplings pass to
// round-off on random and regular lattices, the same forces to the bit with
// and without the energy, exact for a uniform strain (the linear
// triangle's patch test: no force inside, the whole in balance), and
// refused for what it does not model; as the step's pass, band by band
// (ForceLayout::elements), the reference forces to round-off and the same
// bits on any number of threads; with brittle rupture, the reference
// pass's breaks (the same springs, tensions and energies, each once), its
// forces to round-off, and the same bits on any number of threads.
#include "latdem/dem/triangle_elements.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "latdem/core/threads.hpp"
#include "latdem/dem/force_layout.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

LatticeModel triangle_model(const Triangulation& t, Kinematics kinematics = Kinematics::small) {
  return build_lattice_model(t, test::paper_material(0.3),
                             {SpringModel::triangle_springs, kinematics, BoundaryTreatment::consistent});
}

double max_norm(const std::vector<Vec2>& f) {
  double m = 0.0;
  for (const Vec2 x : f) m = std::max(m, norm(x));
  return m;
}

/// The elements' forces at u, and the reference pass's: each component of
/// theirs within `tolerance` of the largest reference force, the energies
/// within `tolerance` of the reference's. Returns that largest force.
double expect_reference_forces(const LatticeModel& model, const TriangleElements& elements, std::span<const Vec2> u,
                               double tolerance) {
  std::vector<Vec2> f(model.node_count()), f_ref(model.node_count());
  std::vector<double> corner;
  const double energy = compute_triangle_element_forces(elements, u, f, corner, true);
  const double energy_ref = compute_lattice_forces(model, u, f_ref, nullptr, true);
  const double scale = max_norm(f_ref);
  EXPECT_GT(scale, 0.0);
  double worst = 0.0;
  for (std::size_t n = 0; n < f.size(); ++n)
    worst = std::max({worst, std::abs(f[n].x - f_ref[n].x), std::abs(f[n].y - f_ref[n].y)});
  EXPECT_LE(worst, tolerance * scale);
  EXPECT_NEAR(energy, energy_ref, tolerance * energy_ref);
  return scale;
}

}  // namespace

TEST(TriangleElements, GiveTheForcesAndEnergyOfTheSpringsAndCouplingsPassToRoundOff) {
  std::vector<LatticeModel> models;
  for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    models.push_back(triangle_model(build_random_lattice({0.3, 0.08, 0.004, 3}), kinematics));
    models.push_back(triangle_model(build_random_lattice({0.2, 0.1, 0.003, 8}), kinematics));
    models.push_back(build_lattice_model(test::small_lattice(40, 17), test::paper_material(0.25),
                                         {SpringModel::triangle_springs, kinematics, BoundaryTreatment::consistent}));
  }
  for (const LatticeModel& model : models) {
    SCOPED_TRACE(model.kinematics == Kinematics::small ? "small" : "finite");
    const TriangleElements elements = build_triangle_elements(model);
    EXPECT_EQ(elements.triangles, model.couplings.size());
    for (const unsigned seed : {7u, 8u}) {
      const auto u = test::random_displacement(model.node_count(), 2e-5, seed);
      expect_reference_forces(model, elements, u, 1e-13);
      std::vector<Vec2> f(model.node_count());
      std::vector<double> corner;
      const double energy = compute_triangle_element_forces(elements, u, f, corner, true);
      // u^T K u = 2 E: the energy is the quadratic form of the assembled stiffness.
      EXPECT_NEAR(energy, lattice_elastic_energy(model, u), 1e-12 * energy);
      // Without the energy, the same forces to the bit.
      std::vector<Vec2> again(model.node_count());
      EXPECT_EQ(compute_triangle_element_forces(elements, u, again, corner, false), 0.0);
      for (std::size_t n = 0; n < f.size(); ++n) ASSERT_TRUE(again[n].x == f[n].x && again[n].y == f[n].y) << n;
    }
  }
}

TEST(TriangleElements, AUniformStrainLeavesNoForceInsideAndTheEdgeForcesBalance) {
  // u = eps X: every linear triangle carries the same stress, so the
  // interior particles' corner forces cancel (to round-off of the edge
  // forces) and the forces on the whole balance, in x, y and moment.
  const Triangulation t = build_random_lattice({0.2, 0.1, 0.004, 5});
  const LatticeModel model = triangle_model(t);
  const TriangleElements elements = build_triangle_elements(model);
  const double exx = 1e-4, eyy = -3e-5, exy = 2e-5;
  std::vector<Vec2> u(model.node_count()), f(model.node_count());
  for (std::size_t n = 0; n < u.size(); ++n) {
    const Vec2 X = model.reference_position[n];
    u[n] = {exx * X.x + exy * X.y, exy * X.x + eyy * X.y};
  }
  std::vector<double> corner;
  compute_triangle_element_forces(elements, u, f, corner, false);
  const double scale = max_norm(f);
  ASSERT_GT(scale, 0.0);
  Vec2 total{0.0, 0.0};
  double moment = 0.0;
  std::size_t inside = 0;
  for (std::size_t n = 0; n < f.size(); ++n) {
    const Vec2 X = model.reference_position[n];
    total += f[n];
    moment += X.x * f[n].y - X.y * f[n].x;
    const bool interior = X.x > 0.01 && X.x < 0.19 && X.y > 0.01 && X.y < 0.09;
    if (!interior) continue;
    ++inside;
    ASSERT_LT(norm(f[n]), 1e-12 * scale) << n;
  }
  EXPECT_GT(inside, model.node_count() / 2);
  EXPECT_LT(norm(total), 1e-12 * scale * static_cast<double>(f.size()));
  EXPECT_LT(std::abs(moment), 1e-12 * scale * 0.2 * static_cast<double>(f.size()));
}

TEST(TriangleElements, InFiniteKinematicsARigidRotationLeavesNoForceAndTheyFollowTheReferenceThroughIt) {
  // Frame invariance: turned 0.4 rad as a rigid body the lattice holds no
  // force (to round-off of the edges' lengths); turned and strained, the
  // reference pass's forces along the edges' current directions.
  const LatticeModel model = triangle_model(build_random_lattice({0.2, 0.1, 0.003, 9}), Kinematics::finite);
  const TriangleElements elements = build_triangle_elements(model);
  const double c = std::cos(0.4), s = std::sin(0.4);
  const auto noise = test::random_displacement(model.node_count(), 2e-5, 3);
  std::vector<Vec2> turned(model.node_count()), strained(model.node_count());
  for (std::size_t n = 0; n < turned.size(); ++n) {
    const Vec2 X = model.reference_position[n];
    turned[n] = Vec2{c * X.x - s * X.y - X.x, s * X.x + c * X.y - X.y};
    strained[n] = turned[n] + noise[n];
  }
  const double scale = expect_reference_forces(model, elements, strained, 1e-12);
  std::vector<Vec2> f(model.node_count());
  std::vector<double> corner;
  compute_triangle_element_forces(elements, turned, f, corner, false);
  EXPECT_LT(max_norm(f), 1e-10 * scale);
}

TEST(TriangleElements, RefuseWhatTheyDoNotModel) {
  const Triangulation t = build_random_lattice({0.1, 0.05, 0.005, 2});
  const TriangleElements finite = build_triangle_elements(triangle_model(t, Kinematics::finite));
  EXPECT_EQ(finite.kinematics, Kinematics::finite);
  EXPECT_EQ(finite.rest_length.size(), 3 * kTriangleBlock * finite.blocks());
  LatticeModel stiffened = triangle_model(t);
  stiffened.springs.stiffness_normal[3] *= 2.0;  // a spring stiffer than its triangles
  EXPECT_THROW(build_triangle_elements(stiffened), std::invalid_argument);
  const LatticeModel paper = build_lattice_model(test::small_lattice(20, 9), test::paper_material(0.25),
                                                 {SpringModel::k1, Kinematics::small, BoundaryTreatment::paper});
  EXPECT_THROW(build_triangle_elements(paper), std::invalid_argument);
}

TEST(TriangleElements, AsTheStepsPassBandByBandGiveTheReferenceForcesAndTheSameBitsOnAnyThreads) {
  // A random lattice large enough for the pass to take threads, in its
  // bands: each band's triangles, then each boundary's, every particle's
  // corners in a fixed order, whoever computes them.
  const LatticeModel model = triangle_model(build_random_lattice({0.3, 0.1, 0.0011, 4}));
  ASSERT_GE(model.node_count(), kThreadsPayFromParticles);
  ASSERT_GT(model.schedule.bands(), 8u);
  const ForceLayout layout = build_force_layout(model, false, false);
  ASSERT_EQ(layout.elements.size(), 2 * model.schedule.bands());
  EXPECT_TRUE(layout.indexed.empty() && layout.runs.empty());
  std::size_t triangles = 0;
  for (const TriangleElements& e : layout.elements) triangles += e.triangles;
  EXPECT_EQ(triangles, model.couplings.size());
  // What can break takes them too, each edge with its spring, and so does
  // finite kinematics, and softening (damage).
  const ForceLayout breakable = build_force_layout(model, false, true);
  ASSERT_EQ(breakable.elements.size(), layout.elements.size());
  EXPECT_TRUE(breakable.elements.front().breakable());
  EXPECT_FALSE(layout.elements.front().breakable());
  EXPECT_TRUE(build_force_layout(model, false, true, true).elements.front().breakable());
  EXPECT_FALSE(
      build_force_layout(triangle_model(build_random_lattice({0.1, 0.05, 0.005, 2}), Kinematics::finite), false, false)
          .elements.empty());

  const auto u = test::random_displacement(model.node_count(), 2e-5, 11);
  std::vector<Vec2> f_ref(model.node_count());
  const double energy_ref = compute_lattice_forces(model, u, f_ref, nullptr, true);
  const double scale = max_norm(f_ref);
  const int threads_before = omp_get_max_threads();
  std::vector<Vec2> first;
  double first_energy = 0.0;
  for (const int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    ForceWorkspace workspace;
    std::vector<Vec2> f(model.node_count());
    const double energy = compute_lattice_forces(model, u, f, nullptr, true, &workspace, &layout);
    for (std::size_t n = 0; n < f.size(); ++n) {
      ASSERT_NEAR(f[n].x, f_ref[n].x, 1e-13 * scale) << n;
      ASSERT_NEAR(f[n].y, f_ref[n].y, 1e-13 * scale) << n;
    }
    EXPECT_NEAR(energy, energy_ref, 1e-13 * energy_ref);
    if (first.empty()) {
      first = f;
      first_energy = energy;
      continue;
    }
    EXPECT_EQ(std::bit_cast<std::uint64_t>(energy), std::bit_cast<std::uint64_t>(first_energy)) << threads;
    for (std::size_t n = 0; n < f.size(); ++n)
      ASSERT_TRUE(std::bit_cast<std::uint64_t>(f[n].x) == std::bit_cast<std::uint64_t>(first[n].x) &&
                  std::bit_cast<std::uint64_t>(f[n].y) == std::bit_cast<std::uint64_t>(first[n].y))
          << n << " on " << threads << " threads";
  }
  omp_set_num_threads(threads_before);
}

TEST(TriangleElements, BreakOnsetIsTheLeastElongationWhoseTensionReachesTheCapacity) {
  // h >= break_onset(K, R) exactly when the double K h >= R: the kernel's
  // test is the law's, bit for bit.
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> exponent(-3.0, 12.0), unit(0.5, 1.0);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 20000; ++trial) {
    const double K = unit(gen) * std::pow(10.0, exponent(gen));
    const double R = trial % 100 == 0 ? kInf : unit(gen) * std::pow(10.0, exponent(gen) - 6.0);
    const double h = break_onset(K, R);
    ASSERT_TRUE(K * h >= R) << K << " " << R;
    ASSERT_FALSE(K * std::nextafter(h, -kInf) >= R) << K << " " << R;
  }
  EXPECT_EQ(break_onset(1e6, -kInf), -kInf);  // everything reaches it
  EXPECT_EQ(break_onset(0.0, 1.0), kInf);     // nothing does
}

namespace {

struct BrokenRun {
  std::vector<Vec2> f;
  double energy = 0.0;
  std::vector<std::uint8_t> broken;
  std::vector<SpringBreak> breaks;
  std::size_t first_breaks = 0;  ///< of the first evaluation
};

/// Two force evaluations with rupture from `broken` (a drift that led to u
/// for the first), the second at u2: what breaks, the flags and forces after.
BrokenRun break_twice(const LatticeModel& model, const ForceLayout* layout, std::span<const Vec2> u,
                      std::span<const Vec2> u2, std::span<const Vec2> drift, std::vector<std::uint8_t> broken) {
  BrokenRun run;
  run.f.resize(model.node_count());
  ForceWorkspace workspace;
  RuptureState state;
  state.capacity = model.springs.capacity;
  state.broken = broken;
  state.breaks = &run.breaks;
  state.drift_velocity = drift;
  state.dt = 1e-7;
  compute_lattice_forces(model, u, run.f, &state, true, &workspace, layout);
  run.first_breaks = run.breaks.size();
  state.drift_velocity = {};
  run.energy = compute_lattice_forces(model, u2, run.f, &state, true, &workspace, layout);
  run.broken = broken;
  return run;
}

}  // namespace

TEST(TriangleElements, BreakTheSpringsTheReferencePassBreaksEachOnceAndGiveItsForcesOnAnyThreads) {
  // A random lattice stretched along x with noise on top, springs of
  // random capacities, some broken from the start (a slit), so that a few
  // per cent break in the first evaluation and more in the second: the
  // elements must break exactly the springs the reference pass breaks,
  // record each once with its K h and the energy it held, and then give
  // the reference forces to round-off (re-contact in compression, broken
  // triangles without couplings), the same bits on 1, 2 and 3 threads; in
  // small and in finite kinematics.
  for (const Kinematics kinematics : {Kinematics::small, Kinematics::finite}) {
    SCOPED_TRACE(kinematics == Kinematics::small ? "small" : "finite");
    LatticeModel model = triangle_model(build_random_lattice({0.3, 0.1, 0.0011, 6}), kinematics);
    ASSERT_GE(model.node_count(), kThreadsPayFromParticles);
    const std::size_t springs = model.springs.size();
    std::mt19937 gen(3);
    std::uniform_real_distribution<double> spread(0.6, 1.4);
    const double strain = 2e-4;
    model.springs.capacity.resize(springs);
    for (std::size_t e = 0; e < springs; ++e) {
      const double L = model.springs.rest_length[e];
      model.springs.capacity[e] = spread(gen) * model.springs.stiffness_normal[e] * L * strain;
    }
    std::vector<std::uint8_t> broken(springs, 0);
    for (std::size_t e = 0; e < springs; e += 97) broken[e] = 1;
    const auto noise = test::random_displacement(model.node_count(), 2e-8, 4);
    const auto noise2 = test::random_displacement(model.node_count(), 2e-8, 5);
    const auto drift = test::random_displacement(model.node_count(), 1e-1, 6);
    std::vector<Vec2> u(model.node_count()), u2(model.node_count());
    for (std::size_t n = 0; n < u.size(); ++n) {
      const Vec2 X = model.reference_position[n];
      u[n] = Vec2{0.8 * strain * X.x, -0.2 * strain * X.y} + noise[n];
      u2[n] = Vec2{1.1 * strain * X.x, -0.3 * strain * X.y} + noise2[n];
    }
    const ForceLayout layout = build_force_layout(model, false, true);
    ASSERT_FALSE(layout.elements.empty());
    const BrokenRun ref = break_twice(model, nullptr, u, u2, drift, broken);
    ASSERT_GT(ref.first_breaks, springs / 100);
    ASSERT_GT(ref.breaks.size() - ref.first_breaks, springs / 100);
    ASSERT_LT(ref.breaks.size(), springs / 3);
    const double scale = max_norm(ref.f);
    const int threads_before = omp_get_max_threads();
    std::vector<Vec2> first;
    for (const int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      const BrokenRun run = break_twice(model, &layout, u, u2, drift, broken);
      ASSERT_EQ(run.breaks.size(), ref.breaks.size()) << threads;
      EXPECT_EQ(run.first_breaks, ref.first_breaks);
      for (std::size_t k = 0; k < run.breaks.size(); ++k) {
        ASSERT_EQ(run.breaks[k].spring, ref.breaks[k].spring) << k;
        EXPECT_EQ(run.breaks[k].force, ref.breaks[k].force) << k;
        EXPECT_EQ(run.breaks[k].energy, ref.breaks[k].energy) << k;
      }
      EXPECT_EQ(run.broken, ref.broken);
      for (std::size_t n = 0; n < run.f.size(); ++n) {
        ASSERT_NEAR(run.f[n].x, ref.f[n].x, 1e-13 * scale) << n;
        ASSERT_NEAR(run.f[n].y, ref.f[n].y, 1e-13 * scale) << n;
      }
      EXPECT_NEAR(run.energy, ref.energy, 1e-13 * ref.energy);
      if (first.empty()) {
        first = run.f;
        continue;
      }
      for (std::size_t n = 0; n < run.f.size(); ++n)
        ASSERT_TRUE(std::bit_cast<std::uint64_t>(run.f[n].x) == std::bit_cast<std::uint64_t>(first[n].x) &&
                    std::bit_cast<std::uint64_t>(run.f[n].y) == std::bit_cast<std::uint64_t>(first[n].y))
            << n << " on " << threads << " threads";
    }
    omp_set_num_threads(threads_before);
  }
}
