// The stability bound of the explicit step against the lattice's true spectrum.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem/dem/stability.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

double exact_max_frequency_squared(const LatticeModel& model) {
  const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_small_strain_stiffness(model.springs, model.node_count()));
  Eigen::VectorXd inv_sqrt_m(K.rows());
  for (std::size_t n = 0; n < model.node_count(); ++n) {
    inv_sqrt_m[2 * static_cast<Eigen::Index>(n)] = inv_sqrt_m[2 * static_cast<Eigen::Index>(n) + 1] =
        1.0 / std::sqrt(model.mass[n]);
  }
  const Eigen::MatrixXd A = inv_sqrt_m.asDiagonal() * K * inv_sqrt_m.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

}  // namespace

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
  const auto grow = [&](double dt) {
    SimulationSetup setup{model, {}, {}, dt, 0.0};
    Simulation sim(setup);
    // A kick that excites every mode, the highest included.
    auto v = sim.mutable_velocity();
    for (std::size_t n = 0; n < v.size(); ++n) v[n] = {n % 2 ? 1e-3 : -1e-3, n % 3 ? 1e-3 : -2e-3};
    sim.refresh();
    const double e0 = sim.kinetic_energy();
    for (int s = 0; s < 2000; ++s) sim.step();
    return (sim.kinetic_energy() + sim.elastic_energy()) / e0;
  };
  // Stable: the energy stays bounded (near the limit the Verlet energy
  // oscillates by a factor 1/(1 - (omega dt / 2)^2), it does not grow).
  EXPECT_LT(grow(0.98 * critical_time_step(model)), 20.0);
  // Unstable: the highest mode grows by orders of magnitude (or overflows).
  EXPECT_FALSE(grow(1.05 * exact_dt) < 1e6);
}
