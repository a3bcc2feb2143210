#pragma once
// Two simulations of one system (DEM and FEM on the same nodes, or two
// laws that must agree) stepped side by side, with how far apart they got.
#include <algorithm>
#include <cstdint>

#include "latdem/dem/simulation.hpp"

namespace latdem::test {

struct SideBySide {
  double worst_displacement = 0.0;    ///< max over samples and nodes of |u_a - u_b|, m
  double largest_displacement = 0.0;  ///< max |u_a|, m
  double worst_reaction = 0.0;        ///< max |R_a - R_b| of wall 0 (0 without walls), N
  double largest_reaction = 0.0;      ///< max |R_a| of wall 0, N
};

/// Steps `a` and `b` `steps` times, comparing them every `every` steps.
inline SideBySide run_side_by_side(Simulation& a, Simulation& b, std::int64_t steps, std::int64_t every) {
  SideBySide r;
  const bool walls = !a.walls().empty() && !b.walls().empty();
  for (std::int64_t s = 1; s <= steps; ++s) {
    a.step();
    b.step();
    if (s % every != 0) continue;
    for (std::size_t n = 0; n < a.displacement().size(); ++n) {
      r.worst_displacement = std::max(r.worst_displacement, norm(a.displacement()[n] - b.displacement()[n]));
      r.largest_displacement = std::max(r.largest_displacement, norm(a.displacement()[n]));
    }
    if (walls) {
      r.worst_reaction = std::max(r.worst_reaction, norm(a.wall_reaction(0) - b.wall_reaction(0)));
      r.largest_reaction = std::max(r.largest_reaction, norm(a.wall_reaction(0)));
    }
  }
  return r;
}

}  // namespace latdem::test
