#pragma once
// The exact top of a small lattice's spectrum, and what an explicit run at
// a given dt does to a kick: what the stability bounds are checked against.
#include <Eigen/Dense>
#include <cmath>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"

namespace latdem::test {

/// omega_max^2 of M^-1 K (small kinematics, every term), 1/s^2, by a dense
/// eigensolver: for lattices of a few hundred particles.
inline double exact_max_frequency_squared(const LatticeModel& model) {
  const Eigen::MatrixXd K = Eigen::MatrixXd(assemble_small_strain_stiffness(model));
  Eigen::VectorXd inv_sqrt_m(K.rows());
  for (std::size_t n = 0; n < model.node_count(); ++n)
    inv_sqrt_m[2 * static_cast<Eigen::Index>(n)] = inv_sqrt_m[2 * static_cast<Eigen::Index>(n) + 1] =
        1.0 / std::sqrt(model.mass[n]);
  const Eigen::MatrixXd A = inv_sqrt_m.asDiagonal() * K * inv_sqrt_m.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

/// The energy after `steps` steps of dt over that of a kick of `speed`
/// (m/s) that excites every mode, the highest included: bounded where dt
/// is stable (velocity Verlet's energy oscillates by up to
/// 1 / (1 - (omega dt / 2)^2), it does not grow), orders of magnitude (or
/// not a number) where it is not.
inline double kicked_energy_growth(const LatticeModel& model, double dt, int steps, double speed) {
  SimulationSetup setup{model, {}, {}, dt, 0.0};
  Simulation sim(setup);
  auto v = sim.mutable_velocity();
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = {n % 2 ? speed : -speed, n % 3 ? speed : -2.0 * speed};
  sim.refresh();
  const double e0 = sim.kinetic_energy();
  for (int s = 0; s < steps; ++s) sim.step();
  return (sim.kinetic_energy() + sim.elastic_energy()) / e0;
}

}  // namespace latdem::test
