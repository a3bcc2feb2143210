#pragma once
// The lattice's top frequency from its spectrum rather than from a local
// bound: Lanczos iterations on M^-1/2 K M^-1/2 (docs/theory.md, "The time
// step"). The node-by-node bound of stability.hpp counts a triangle_springs
// lattice's couplings as springs and sits 3.7-4.7 times above the true
// omega_max^2 on a random lattice, the element bound 2.3-2.8 times: an
// explicit run on either takes about twice the steps it needs.
//
// k Lanczos steps from a random unit vector give a Ritz value theta <=
// omega_max^2 whose relative error exceeds delta with probability at most
// 1.648 sqrt(N) exp(-sqrt(delta) (2 k - 1)) for any symmetric positive
// semi-definite matrix of order N, whatever its spectrum (Kuczynski &
// Wozniakowski, SIAM J. Matrix Anal. Appl. 13, 1992, Theorem 4.2): with k
// chosen to make that below `failure_probability`, theta / (1 - delta)
// bounds omega_max^2 but for that probability. The start vector is the
// counter generator's (core/counter_rng.hpp), Gaussian by Marsaglia's polar
// method, and every operation is an IEEE +, -, *, / or sqrt in a fixed
// order, one thread: the same bits on every ISA, thread and rank count.
#include <functional>
#include <span>
#include <vector>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

struct TopFrequencyEstimate {
  double ritz = 0.0;   ///< theta, the largest Ritz value, 1/s^2 (<= omega_max^2)
  double bound = 0.0;  ///< theta / (1 - delta), 1/s^2
  int steps = 0;       ///< Lanczos steps taken (fewer where the Krylov space closed early)
};

/// For a small-kinematics lattice of central springs with edge couplings
/// (triangle_springs; no shear spring, no area term): its free lattice's
/// omega_max^2 (walls only lower it). std::invalid_argument for other models.
TopFrequencyEstimate estimate_top_frequency_squared(const LatticeModel& model, double relative_error = 0.05,
                                                    double failure_probability = 1e-12);

/// What a rank holding a window of the lattice (model_window.hpp) knows of
/// the whole: its window's place, the particles it owns (all of whose
/// springs and triangles it holds) and how to gather every rank's own.
struct WindowOfWhole {
  NodeId node_begin = 0;              ///< the whole's id of the window's particle 0
  std::size_t whole_nodes = 0;        ///< particles of the whole lattice
  NodeId own_begin = 0, own_end = 0;  ///< this rank's own particles, in the window's ids
  /// Every rank's `own` (2 entries a particle, x then y), in rank order,
  /// the whole vector, into `whole` on every rank (an MPI all-gather).
  std::function<void(std::span<const double> own, std::vector<double>& whole)> gather;
};

/// The same estimate of the whole lattice, bit for bit, by the ranks that
/// each hold a window of it: every rank keeps the whole Lanczos vectors
/// (three of 2 doubles a particle) and applies the stiffness to its own
/// particles alone, so that every dot product and update is the one
/// process's, in its order. Every rank calls it at once.
TopFrequencyEstimate estimate_top_frequency_squared(const LatticeModel& window, const WindowOfWhole& of,
                                                    double relative_error = 0.05, double failure_probability = 1e-12);

/// The Lanczos steps after which the relative error exceeds delta with at
/// most the given probability for a matrix of order `order`.
int lanczos_steps_for(std::size_t order, double relative_error, double failure_probability);

}  // namespace latdem
