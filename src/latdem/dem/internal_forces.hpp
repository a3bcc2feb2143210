#pragma once
// The internal force law of a discretisation, as the integrator sees it.
// The DEM's springs are the built-in law (Simulation calls the spring pass
// directly); the FEM reference (src/latdem_fem) plugs in here. One call per
// step, never one per element.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/hex_lattice.hpp"

namespace latdem {

class InternalForces {
 public:
  virtual ~InternalForces() = default;
  /// Overwrites f (one entry per node) with the internal forces at
  /// displacement u, N. Returns the stored elastic energy (J) when
  /// want_energy is true, and anything otherwise.
  virtual double compute(std::span<const Vec2> u, std::span<Vec2> f, bool want_energy) const = 0;
  /// Upper bound of the largest eigenvalue of M^-1 K for these lumped
  /// masses, 1/s^2; the stability bound of the explicit step is 2/sqrt of it.
  [[nodiscard]] virtual double max_frequency_squared_bound(std::span<const double> mass) const = 0;
  /// For a run over MPI ranks: overwrites f on particles [begin, end) only
  /// with their internal forces, from `elements` (ascending: every element
  /// with a particle there), each particle's in the order compute() adds
  /// them, so the same bits. With `energy_terms`, also puts there the terms
  /// of compute()'s energy sum (twice the energy) of the elements whose
  /// lowest particle is in [begin, end), in order.
  virtual void compute_part(std::span<const Vec2> u, std::span<Vec2> f, std::span<const std::uint32_t> elements,
                            NodeId begin, NodeId end, std::vector<double>* energy_terms) const {
    (void)u, (void)f, (void)elements, (void)begin, (void)end, (void)energy_terms;
    throw std::logic_error("this internal force law does not run over MPI ranks");
  }
};

}  // namespace latdem
