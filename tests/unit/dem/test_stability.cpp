// The stability bound of the explicit step against the lattice's true spectrum.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "latdem/dem/stability.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/spectrum.hpp"

using namespace latdem;

using test::exact_max_frequency_squared;

TEST(StabilityBound, IsSixKOverMForTheUniformCentralLattice) {
  const LatticeModel model = build_lattice_model(test::small_lattice(10, 9), test::paper_material(), {});
  EXPECT_NEAR(max_frequency_squared_bound(model), 6.0 * model.springs.stiffness_normal[0] / model.mass[0],
              1e-12 * max_frequency_squared_bound(model));
}

TEST(StabilityBound, NeverFallsBelowTheTrueLargestEigenvalueAndIsTight) {
  for (auto model_kind : {SpringModel::k1, SpringModel::k2, SpringModel::normal_shear}) {
    for (auto boundary : {BoundaryTreatment::paper, BoundaryTreatment::consistent}) {
      const LatticeModel model = build_lattice_model(test::small_lattice(14, 11), test::paper_material(0.2),
                                                     {model_kind, Kinematics::small, boundary});
      const double exact = exact_max_frequency_squared(model);
      const double bound = max_frequency_squared_bound(model);
      EXPECT_GE(bound, exact);
      // Uniform masses: a 14 x 11 patch already reaches 80 % of the infinite
      // lattice's top. The consistent boundary's corner particles weigh m/6
      // and make the node-wise bound up to 1.5 times the truth.
      const double slack = boundary == BoundaryTreatment::paper ? 1.25 : 1.5;
      EXPECT_LT(bound, slack * exact) << spring_model_name(model_kind) << ", bound / exact = " << bound / exact;
    }
  }
}

TEST(StabilityBound, SeparatesStableFromUnstableSteps) {
  const LatticeModel model = build_lattice_model(test::small_lattice(12, 9), test::paper_material(), {});
  const double exact_dt = 2.0 / std::sqrt(exact_max_frequency_squared(model));
  const auto grow = [&](double dt) { return test::kicked_energy_growth(model, dt, 2000, 1e-3); };
  // Stable: the energy stays bounded (near the limit the Verlet energy
  // oscillates by a factor 1/(1 - (omega dt / 2)^2), it does not grow).
  EXPECT_LT(grow(0.98 * critical_time_step(model)), 20.0);
  // Unstable: the highest mode grows by orders of magnitude (or overflows).
  EXPECT_FALSE(grow(1.05 * exact_dt) < 1e6);
}

TEST(StabilityBound, OnTriangleSpringsTheElementBoundHoldsTheTopFrequencyTighterThanTheNodeBound) {
  // Irons' theorem: never below the truth. Measured: 2.3-2.8 times it,
  // against the node bound's 3.7-4.7.
  for (const double nu : {0.0, 0.2, 0.45}) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const Triangulation t = build_random_lattice({0.06, 0.05, 0.004, seed});
      const LatticeModel model =
          build_lattice_model(t, test::paper_material(nu), {SpringModel::triangle_springs, Kinematics::small});
      const auto all = static_cast<NodeId>(model.node_count());
      const double exact = exact_max_frequency_squared(model);
      const double element = triangle_element_frequency_squared_bound(model, 0, all);
      const double node = node_frequency_squared_bound(model, 0, all);
      EXPECT_GE(element, exact);
      EXPECT_LT(element, 3.0 * exact);
      EXPECT_LT(element, 0.75 * node);
      EXPECT_EQ(max_frequency_squared_bound(model), element);
    }
  }
}

TEST(StabilityBound, TheElementBoundOfOneTriangleIsItsOwnTopFrequency) {
  // A triangle alone on its lumped corner masses: its bound is its exact top,
  // for any shape and Poisson's ratio (1e-6 above it, for the rounding).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> corner(-1e-3, 1e-3);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<Vec2> p = {{0.0, 0.0}, {4e-3 + corner(rng), corner(rng)}, {corner(rng), 3e-3 + corner(rng)}};
    const Triangulation t = triangulation_from_triangles(p, {0, 1, 2});
    const LatticeModel model = build_lattice_model(t, test::paper_material(0.05 + 0.02 * trial),
                                                   {SpringModel::triangle_springs, Kinematics::small});
    const double exact = exact_max_frequency_squared(model);
    EXPECT_GE(max_frequency_squared_bound(model), exact);
    EXPECT_NEAR(max_frequency_squared_bound(model) / exact, 1.0, 2e-6) << trial;
  }
}
