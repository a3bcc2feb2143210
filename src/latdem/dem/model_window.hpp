#pragma once
// A window of a lattice model: the particles [begin, end) of its numbering
// and the springs and triangles among them, numbered from 0. This is what
// one MPI rank holds of a lattice larger than a machine: its slab and the
// rows of its neighbours its crossings read (the halo). The window keeps
// every band of the model's schedule, cut to the particles it holds, so a
// rank steps its own bands with the band indices one process uses and each
// of its particles gets its forces in the serial order.
#include <cstdint>
#include <utility>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/lattice/triangulation.hpp"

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

/// The particles [first, second) a rank stepping bands [first_band,
/// end_band) of `schedule` (the whole lattice's, band_schedule.hpp) holds
/// on an irregular lattice: its own and every particle of a spring or a
/// triangle of the crossings at its slab's edges (its halo). Throws
/// std::invalid_argument for bands out of range.
std::pair<NodeId, NodeId> window_particles(const Triangulation& lattice, const BandSchedule& schedule,
                                           std::size_t first_band, std::size_t end_band);

/// Which springs a part of a triangulation holds: every spring among its
/// particles, or only those that border one of its triangles (so that each
/// has a triangle of the part: what the models built on it read).
enum class PartSprings { among_particles, of_triangles };

/// The particles [begin, end) of a whole triangulation with the springs and
/// triangles among them, in its order, numbered from 0. Each spring keeps
/// its whole count of triangles (spring_triangles), so a cut edge is no
/// boundary edge.
struct TriangulationPart {
  NodeId node_begin = 0;                 ///< the whole's id of the part's particle 0
  Triangulation lattice;                 ///< the part, in its own ids
  std::vector<std::uint32_t> springs;    ///< the whole's id of each of its springs, ascending
  std::vector<std::uint32_t> triangles;  ///< likewise of its triangles
};
TriangulationPart triangulation_part(const Triangulation& whole, NodeId begin, NodeId end,
                                     PartSprings springs = PartSprings::among_particles);

/// The lattice model of a part (build_lattice_model of a triangulation,
/// per triangle: triangle_springs), with `whole_schedule` (the whole
/// lattice's bands) cut to it. Its particles whose triangles the part all
/// holds get the whole model's masses and its springs with all their
/// triangles the whole's stiffness, bit for bit (both are sums in triangle
/// order); the others are not the whole's, and model_window cuts them off.
LatticeModel build_lattice_model_part(const TriangulationPart& part, const BandSchedule& whole_schedule,
                                      const Material& material, const LatticeModelOptions& options);

/// The least range of the whole's particles holding every triangle of the
/// particles [begin, end): the part a window's masses and springs are
/// built from, as the whole lattice builds them.
std::pair<NodeId, NodeId> triangle_closure(const Triangulation& whole, NodeId begin, NodeId end);

/// `whole`'s bands in the ids of a part holding the particles [begin, end)
/// of it and the springs and triangles `springs` and `triangles` (the
/// whole's ids, ascending): each band cut to what the part holds.
BandSchedule band_schedule_part(const BandSchedule& whole, NodeId begin, NodeId end,
                                const std::vector<std::uint32_t>& springs, const std::vector<std::uint32_t>& triangles);

}  // namespace latdem
