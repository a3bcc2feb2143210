// The triangle_springs law triangle by triangle (dem/triangle_elements.hpp):
// the same forces and energy as the springs-and-couplings pass to
// round-off on random and regular lattices, the same forces to the bit with
// and without the energy, exact for a uniform strain (the linear
// triangle's patch test: no force inside, the whole in balance), and
// refused for what it does not model; as the step's pass, band by band
// (ForceLayout::elements), the reference forces to round-off and the same
// bits on any number of threads.
#include "latdem/dem/triangle_elements.hpp"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>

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

}  // namespace

TEST(TriangleElements, GiveTheForcesAndEnergyOfTheSpringsAndCouplingsPassToRoundOff) {
  std::vector<LatticeModel> models;
  models.push_back(triangle_model(build_random_lattice({0.3, 0.08, 0.004, 3})));
  models.push_back(triangle_model(build_random_lattice({0.2, 0.1, 0.003, 8})));
  models.push_back(
      build_lattice_model(test::small_lattice(40, 17), test::paper_material(0.25),
                          {SpringModel::triangle_springs, Kinematics::small, BoundaryTreatment::consistent}));
  for (const LatticeModel& model : models) {
    const TriangleElements elements = build_triangle_elements(model);
    EXPECT_EQ(elements.triangles, model.couplings.size());
    for (const unsigned seed : {7u, 8u}) {
      const auto u = test::random_displacement(model.node_count(), 2e-5, seed);
      std::vector<Vec2> f(model.node_count()), f_ref(model.node_count());
      std::vector<double> corner;
      const double energy = compute_triangle_element_forces(elements, u, f, corner, true);
      const double energy_ref = compute_lattice_forces(model, u, f_ref, nullptr, true);
      const double scale = max_norm(f_ref);
      ASSERT_GT(scale, 0.0);
      for (std::size_t n = 0; n < f.size(); ++n) {
        ASSERT_NEAR(f[n].x, f_ref[n].x, 1e-13 * scale) << n;
        ASSERT_NEAR(f[n].y, f_ref[n].y, 1e-13 * scale) << n;
      }
      EXPECT_NEAR(energy, energy_ref, 1e-13 * energy_ref);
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

TEST(TriangleElements, RefuseWhatTheyDoNotModel) {
  const Triangulation t = build_random_lattice({0.1, 0.05, 0.005, 2});
  EXPECT_THROW(build_triangle_elements(triangle_model(t, Kinematics::finite)), std::invalid_argument);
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
  // What can break, or finite kinematics, keeps the indexed pass.
  EXPECT_TRUE(build_force_layout(model, false, true).elements.empty());
  EXPECT_TRUE(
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
