#pragma once
// Stability bound of the explicit (velocity-Verlet) step for the lattice.
#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// Upper bound of the largest eigenvalue omega_max^2 of M^-1 K (1/s^2), by
/// Gershgorin's theorem on the symmetric M^-1/2 K M^-1/2, with each spring's
/// 2x2 block K_n n n^T + |K_s| t t^T. Safe (never below the true value): for
/// an interior node of a uniform central lattice it gives 6.23 K/m against
/// the exact 6 K/m. Prescribed wall components only lower the true value.
/// Finite kinematics adds a geometric stiffness of order (force / length),
/// negligible at the small strains this bound is used for.
double max_frequency_squared_bound(const LatticeModel& model);

/// dt_crit = 2 / omega_max: velocity Verlet is stable for dt < dt_crit (s).
double critical_time_step(const LatticeModel& model);

}  // namespace latdem
