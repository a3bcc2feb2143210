#pragma once
// External forces F_i,ext (Eq. 3) on a set of particles: the same force on
// each, scaled by a function of time.
#include <span>
#include <string>

#include "latdem/dem/time_function.hpp"
#include "latdem/lattice/node_set.hpp"

namespace latdem {

struct NodalLoad {
  std::string name;
  NodeSet nodes;
  Vec2 force_per_node;                              ///< N
  TimeFunction factor = TimeFunction::constant(1.0);

  [[nodiscard]] Vec2 force_at(double t) const { return factor.value(t) * force_per_node; }
};

/// f += the load at time t on each of its particles.
void add_nodal_load(const NodalLoad& load, double t, std::span<Vec2> f);

}  // namespace latdem
