#pragma once
// External forces F_i,ext (Eq. 3) on a set of particles: the same force on
// each, or that force times a weight per particle (a traction spread over
// the particles' shares of a boundary), scaled by a function of time.
#include <cstdint>
#include <span>
#include <string>

#include "latdem/dem/time_function.hpp"
#include "latdem/lattice/node_set.hpp"

namespace latdem {

struct NodalLoad {
  std::string name;
  NodeSet nodes;
  Vec2 force_per_node;  ///< N
  TimeFunction factor = TimeFunction::constant(1.0);
  /// Per particle, in the order of `nodes`: its force is weight times
  /// force_per_node. Empty: 1 for every particle (the same force on each).
  std::vector<double> weight;
  /// A load on an MPI rank's window (model_window.hpp) holds the window's
  /// particles of it: each one's place among the whole load's particles
  /// (kNotOwned for one another rank steps), and how many the whole load
  /// has (perhaps none of them in this window). whole_count 0: `nodes` is the whole load.
  std::vector<std::uint32_t> whole_place;
  std::size_t whole_count = 0;
  static constexpr std::uint32_t kNotOwned = 0xffffffffu;

  [[nodiscard]] Vec2 force_at(double t) const { return factor.value(t) * force_per_node; }
  /// Particle k's force when the load's force per node is `force`.
  [[nodiscard]] Vec2 on(std::size_t k, Vec2 force) const { return weight.empty() ? force : weight[k] * force; }
};

/// f += the load at time t on each of its particles.
void add_nodal_load(const NodalLoad& load, double t, std::span<Vec2> f);

}  // namespace latdem
