// Properties of the time integrator on a freely vibrating lattice: energy is
// conserved, the scheme is time-reversible and second-order accurate, and
// damping takes out exactly the energy it is charged with.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem/dem/stability.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

/// A free plate (no walls) released from rest in the shape of its lowest
/// elastic mode, 1e-5 m amplitude. A pure mode keeps Verlet's energy
/// oscillation at (omega_1 dt)^2 / 8 instead of that of the lattice's top
/// frequency, so the check measures conservation, not the fluctuation every
/// symplectic step has.
Simulation released_plate(Kinematics kinematics, double dt_fraction, double damping = 0.0,
                          SpringModel spring_model = SpringModel::k1, double poisson_ratio = 0.33) {
  // Long and slender like the paper's plate, so its lowest mode is slow.
  const HexLattice lat = test::small_lattice(40, 9);
  LatticeModel model = build_lattice_model(lat, test::paper_material(poisson_ratio), {spring_model, kinematics});
  const double dt = dt_fraction * critical_time_step(model);
  const auto n = static_cast<Eigen::Index>(model.node_count());
  const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_small_strain_stiffness(model));
  const double inv_sqrt_m = 1.0 / std::sqrt(model.mass[0]);  // uniform masses (paper boundary)
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> modes(inv_sqrt_m * inv_sqrt_m * K);
  // Modes 0-2 are the rigid motions (zero frequency).
  const Eigen::VectorXd shape = modes.eigenvectors().col(3);
  const double scale = 1e-5 / shape.cwiseAbs().maxCoeff();
  Simulation sim(SimulationSetup{std::move(model), {}, {}, dt, damping});
  auto u = sim.mutable_displacement();
  for (Eigen::Index k = 0; k < n; ++k) u[k] = {scale * shape[2 * k], scale * shape[2 * k + 1]};
  sim.refresh();
  return sim;
}

double total_energy(Simulation& sim) { return sim.kinetic_energy() + sim.elastic_energy(); }

}  // namespace

TEST(VelocityVerlet, UndampedFreeVibrationKeepsItsEnergyOver1e5Steps) {
  for (auto kinematics : {Kinematics::small, Kinematics::finite}) {
    // The paper's dt is 4.6 % of the plate's stability bound; use the same fraction.
    Simulation sim = released_plate(kinematics, 0.046);
    const double e0 = total_energy(sim);
    double worst = 0.0;
    for (int s = 1; s <= 100000; ++s) {
      sim.step(s % 100 == 0);
      if (s % 100 == 0) worst = std::max(worst, std::abs(total_energy(sim) - e0) / e0);
    }
    EXPECT_LT(worst, 1e-6) << (kinematics == Kinematics::small ? "small" : "finite");
    EXPECT_GT(sim.kinetic_energy(), 1e-3 * e0);  // it really vibrated
  }
}

TEST(VelocityVerlet, SpringAreaLatticeKeepsItsEnergyToo) {
  // Negative (nu = 0.1) and positive (nu = 0.45) area constants, finite kinematics.
  for (double nu : {0.1, 0.45}) {
    Simulation sim = released_plate(Kinematics::finite, 0.046, 0.0, SpringModel::central_area, nu);
    const double e0 = total_energy(sim);
    double worst = 0.0;
    for (int s = 1; s <= 100000; ++s) {
      sim.step(s % 100 == 0);
      if (s % 100 == 0) worst = std::max(worst, std::abs(total_energy(sim) - e0) / e0);
    }
    EXPECT_LT(worst, 1e-6) << "nu = " << nu;
    EXPECT_GT(sim.kinetic_energy(), 1e-3 * e0);
  }
}

TEST(VelocityVerlet, ReversingTheVelocitiesRetracesThePath) {
  for (auto kinematics : {Kinematics::small, Kinematics::finite}) {
    Simulation sim = released_plate(kinematics, 0.3);
    const std::vector<Vec2> u0(sim.displacement().begin(), sim.displacement().end());
    for (int s = 0; s < 3000; ++s) sim.step();
    for (Vec2& v : sim.mutable_velocity()) v = -v;
    sim.refresh();
    for (int s = 0; s < 3000; ++s) sim.step();
    double worst = 0.0;
    for (std::size_t n = 0; n < u0.size(); ++n) worst = std::max(worst, norm(sim.displacement()[n] - u0[n]));
    EXPECT_LT(worst, 1e-9 * 1e-5);  // round-off only, against a 1e-5 m amplitude
    for (const Vec2& v : sim.velocity()) EXPECT_LT(norm(v), 1e-8);
  }
}

TEST(VelocityVerlet, IsSecondOrderAccurate) {
  // Error at a fixed time against a run with dt / 16.
  const auto state_at = [](double fraction, int steps) {
    Simulation sim = released_plate(Kinematics::finite, fraction);
    for (int s = 0; s < steps; ++s) sim.step();
    return std::vector<Vec2>(sim.displacement().begin(), sim.displacement().end());
  };
  const double coarse = 0.2;
  const int steps = 400;
  const auto reference = state_at(coarse / 16, steps * 16);
  const auto error = [&](int refinement) {
    const auto u = state_at(coarse / refinement, steps * refinement);
    double e = 0.0;
    for (std::size_t n = 0; n < u.size(); ++n) e = std::max(e, norm(u[n] - reference[n]));
    return e;
  };
  const double e1 = error(1), e2 = error(2);
  EXPECT_NEAR(e1 / e2, 4.0, 0.4);
}

TEST(VelocityVerlet, DampingRemovesEnergyAndTheBalanceCloses) {
  Simulation sim = released_plate(Kinematics::small, 0.1, /*damping=*/500.0);
  const double e0 = total_energy(sim);
  for (int s = 0; s < 20000; ++s) sim.step();
  const double e = total_energy(sim);
  EXPECT_LT(e, 0.5 * e0);
  EXPECT_NEAR(e + sim.damping_work(), e0, 1e-4 * e0);
}
