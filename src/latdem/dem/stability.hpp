#pragma once
// Stability bound of the explicit (velocity-Verlet) step for the lattice.
#include <array>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

/// Upper bound of the largest eigenvalue omega_max^2 of M^-1 K (1/s^2): the
/// smaller of the two below over the whole lattice. Prescribed wall
/// components only lower the true value. Finite kinematics adds a geometric
/// stiffness of order (force / length), negligible at the small strains of
/// an elastic solid.
double max_frequency_squared_bound(const LatticeModel& model);

/// Node by node: each spring's energy obeys du^T k du <= 2 (u_i^T k u_i +
/// u_j^T k u_j), so omega_max^2 <= max_i lambda_max(2 sum_{springs at i} k_e) / m_i,
/// with the spring's 2x2 block k_e = K_n n n^T + |K_s| t t^T (a coupling
/// M_kl counts as springs of |M_kl| on both its edges). For the uniform
/// central lattice this is 6 K / m at an interior node, which is also the
/// exact top of the infinite lattice's spectrum (the M point of the
/// Brillouin zone): safe and tight there. The largest term over particles
/// [begin, end) alone: over a window (model_window.hpp) whose springs and
/// triangles include all of those particles', each term is the whole
/// model's bit for bit, so the largest over the ranks' own particles is the
/// whole bound.
double node_frequency_squared_bound(const LatticeModel& model, NodeId begin, NodeId end);

/// Whether the model's elements are central springs with edge couplings
/// alone (triangle_springs: no shear spring, no area term), the one kind the
/// element bound and the Lanczos estimate (top_frequency.hpp) take.
bool is_springs_and_couplings_alone(const LatticeModel& model);

/// A tighter bound where the lattice is an assembly of linear triangles
/// (triangle_springs: every spring's K the sum of its triangles' edge
/// springs, no other term): by Irons' element theorem, with each particle's
/// mass split among its triangles (a third of each one's, which is what a
/// triangulation's particles hold; never more than a particle holds),
/// u^T K u = sum_t u^T K_t u <= sum_t lambda_t u^T D_t u <= (max_t lambda_t) u^T M u,
/// lambda_t the largest eigenvalue of the triangle alone on its corner
/// masses D_t. The couplings then count as what they are, not as springs
/// of |M_kl| on both edges: 2.3-2.8 times the true omega_max^2 on random
/// lattices against the node bound's 3.7-4.7. Over triangles with a corner
/// in [begin, end) (a window's too, as above); +infinity where the model is
/// not such an assembly.
double triangle_element_frequency_squared_bound(const LatticeModel& model, NodeId begin, NodeId end);
/// The largest eigenvalue of one linear triangle of edge matrix M (spring
/// M_kk, couplings M_01, M_12, M_20), edges along the unit vectors n_k of
/// node_i -> node_j, on a mass mu at each corner (1/s^2), from above: the
/// largest root of its characteristic polynomial by Newton's method from
/// sqrt(tr A^2), which only decreases toward it, and 1e-6 over it for the
/// rounding (the iteration uses + - * / alone: the same bits on every ISA).
double triangle_frequency_squared(const std::array<double, 3>& spring, const std::array<double, 3>& coupling,
                                  const std::array<Vec2, 3>& direction,
                                  const std::array<std::array<NodeId, 2>, 3>& nodes, double mu);

/// dt_crit = 2 / omega_max: velocity Verlet is stable for dt < dt_crit (s).
double critical_time_step(const LatticeModel& model);

}  // namespace latdem
