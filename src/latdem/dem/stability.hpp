#pragma once
// Stability bound of the explicit (velocity-Verlet) step for the lattice.
#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// Upper bound of the largest eigenvalue omega_max^2 of M^-1 K (1/s^2), node
/// by node: each spring's energy obeys du^T k du <= 2 (u_i^T k u_i + u_j^T k u_j),
/// so omega_max^2 <= max_i lambda_max(2 sum_{springs at i} k_e) / m_i, with the
/// spring's 2x2 block k_e = K_n n n^T + |K_s| t t^T. For the uniform central
/// lattice this is 6 K / m at an interior node, which is also the exact top of
/// the infinite lattice's spectrum (the M point of the Brillouin zone): the
/// bound is safe and tight. Prescribed wall components only lower the true
/// value. Finite kinematics adds a geometric stiffness of order
/// (force / length), negligible at the small strains of an elastic solid.
double max_frequency_squared_bound(const LatticeModel& model);
/// The same bound's largest term over particles [begin, end) alone: over a
/// window (model_window.hpp) whose springs and triangles include all of
/// those particles', each term is the whole model's bit for bit, so the
/// largest over the ranks' own particles is the whole bound.
double max_frequency_squared_bound(const LatticeModel& model, NodeId begin, NodeId end);

/// dt_crit = 2 / omega_max: velocity Verlet is stable for dt < dt_crit (s).
double critical_time_step(const LatticeModel& model);

}  // namespace latdem
