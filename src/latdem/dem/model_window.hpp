#pragma once
// A window of a lattice model: the particles [begin, end) of its numbering
// and the springs and triangles among them, numbered from 0. This is what
// one MPI rank holds of a lattice larger than a machine: its slab and the
// rows of its neighbours its crossings read (the halo). The window keeps
// every band of the model's schedule, cut to the particles it holds, so a
// rank steps its own bands with the band indices one process uses and each
// of its particles gets its forces in the serial order.
#include <cstdint>
#include <vector>

#include "latdem/dem/lattice_model.hpp"

namespace latdem {

struct ModelWindow {
  NodeId node_begin = 0;                 ///< the model's id of the window's particle 0
  std::vector<SpringId> springs;         ///< the model's id of each of the window's springs, ascending
  std::vector<std::uint32_t> triangles;  ///< likewise for its triangles (area and coupling terms)
};

/// Particles [begin, end) of `model`, the springs with both ends among them
/// and the triangle terms whose three particles are among them, in the
/// model's order; the schedule's bands cut to them. Spring runs and the
/// indexed pass are not carried (the Simulation builds them). `ids`, when
/// given, receives the model's ids of what was kept. Throws
/// std::invalid_argument for an empty or out-of-range window.
LatticeModel model_window(const LatticeModel& model, NodeId begin, NodeId end, ModelWindow* ids = nullptr);

}  // namespace latdem
