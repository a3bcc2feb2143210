#include "latdem_io/setup/rank_holdings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "latdem/dem/model_window.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/setup/fem_partition.hpp"
#include "latdem_io/setup/memory_estimate.hpp"

namespace latdem::io {

namespace {

/// Springs and triangles with every node in [begin, end).
LatticeCounts counts_within(const Triangulation& lattice, NodeId begin, NodeId end) {
  const auto in = [&](NodeId n) { return n >= begin && n < end; };
  LatticeCounts c{end - begin, 0, 0};
  for (std::size_t e = 0; e < lattice.spring_i.size(); ++e)
    c.springs += in(lattice.spring_i[e]) && in(lattice.spring_j[e]) ? 1 : 0;
  for (std::size_t t = 0; 3 * t < lattice.triangle_nodes.size(); ++t)
    c.triangles += in(lattice.triangle_nodes[3 * t]) && in(lattice.triangle_nodes[3 * t + 1]) &&
                           in(lattice.triangle_nodes[3 * t + 2])
                       ? 1
                       : 0;
  return c;
}

}  // namespace

std::vector<RankHolding> rank_holdings(const CaseSpec& spec, const BuiltCase& built, int ranks) {
  const std::string key = "--ranks";
  if (ranks < 1) throw CaseError(key, "", fmt::format("{} ranks: at least 1", ranks));
  const Triangulation& lattice = built.lattice;
  const auto whole = LatticeCounts{lattice.node_count(), lattice.spring_i.size(), lattice.triangle_nodes.size() / 3};
  if (ranks == 1)
    return {{0, std::max<std::size_t>(1, built.setup.model.schedule.bands()), whole.nodes, whole,
             estimated_memory_bytes(whole.nodes, spec)}};
  if (spec.solver == Solver::statics)
    throw CaseError(key, "", "solver = \"static\" runs on one process (docs/statics.md)");
  if (const auto refusal = distributed_step_refusal(built.setup))
    throw CaseError(key, "", fmt::format("this case runs on one process: {}", *refusal));
  const BandSchedule schedule = built.setup.internal_forces ? fem_partition(spec, built) : built.setup.model.schedule;
  std::vector<std::size_t> slabs;
  try {
    slabs = slab_bands(schedule, ranks);
  } catch (const std::invalid_argument& e) {
    throw CaseError(key, "", fmt::format("{} (lattice.bands asks for more bands)", e.what()));
  }
  // A window holds its slab's rows and one row of each neighbour's, or on an
  // irregular lattice its slab and the particles of its edges' crossings.
  const bool windows = !window_build_refusal(spec);
  std::vector<RankHolding> out;
  for (int r = 0; r < ranks; ++r) {
    RankHolding h;
    h.first_band = slabs[static_cast<std::size_t>(r)];
    h.end_band = slabs[static_cast<std::size_t>(r) + 1];
    const NodeId own_begin = schedule.node_begin[h.first_band], own_end = schedule.node_begin[h.end_band];
    h.own_particles = own_end - own_begin;
    if (windows && built.hex_rows) {
      const HexRows& rows = *built.hex_rows;
      const int first_row = std::max(0, rows.row_of[own_begin] - 1);
      const int end_row = std::min(static_cast<int>(rows.row_start.size()) - 1, rows.row_of[own_end - 1] + 2);
      h.held = counts_within(lattice, rows.row_start[static_cast<std::size_t>(first_row)],
                             rows.row_start[static_cast<std::size_t>(end_row)]);
      h.bytes = estimated_memory_bytes(h.held.nodes, spec);
    } else if (windows) {
      // The FEM's: its elements with a particle of its own and their particles.
      const auto [first, end] = built.setup.internal_forces
                                    ? triangle_closure(lattice, own_begin, own_end)
                                    : window_particles(lattice, schedule, h.first_band, h.end_band);
      h.held = counts_within(lattice, first, end);
      h.bytes = estimated_window_bytes(h.held.nodes, whole.nodes, spec, r == 0 && spec.fracture.enabled);
    } else {
      h.held = whole;
      h.bytes = estimated_memory_bytes(h.held.nodes, spec);
    }
    out.push_back(h);
  }
  return out;
}

std::string rank_holdings_text(const CaseSpec& spec, const std::vector<RankHolding>& holdings) {
  const int ranks = static_cast<int>(holdings.size());
  std::string text;
  if (ranks == 1) {
    text = fmt::format("ranks       1: one process holds the lattice ({} particles), about {}\n",
                       holdings[0].held.nodes, memory_words(holdings[0].bytes));
    return text;
  }
  const auto whole = window_build_refusal(spec);
  if (whole) {
    text = fmt::format("ranks       {} over MPI: each holds the whole lattice (windows do not take {} yet)\n", ranks,
                       *whole);
  } else if (is_triangulated(spec)) {
    text = fmt::format(
        "ranks       {} over MPI: each builds the whole triangulation{}, then holds only its window (its slab and "
        "the particles its edges' crossings join){}\n",
        ranks, spec.lattice_kind == LatticeKind::mesh ? " from the mesh" : "",
        spec.fracture.enabled ? "; rank 0 keeps the whole triangulation for the break log and the crack record" : "");
  } else {
    text = fmt::format(
        "ranks       {} over MPI: each builds and holds only its window (its slab and a row of each neighbour's)\n",
        ranks);
  }
  std::uint64_t largest = 0;
  for (int r = 0; r < ranks; ++r) {
    const RankHolding& h = holdings[static_cast<std::size_t>(r)];
    largest = std::max(largest, h.bytes);
    text +=
        fmt::format("  rank {:<4} bands {}-{}, owns {} particles, holds {} particles and {} springs, about {}\n", r,
                    h.first_band, h.end_band - 1, h.own_particles, h.held.nodes, h.held.springs, memory_words(h.bytes));
  }
  text += fmt::format("            the largest rank about {} at its peak (the MPI library adds its own)\n",
                      memory_words(largest));
  return text;
}

}  // namespace latdem::io
