#pragma once
// The crack tracker (crack_tracker.hpp) fed a compact lattice: the broken
// springs' neighbourhood alone, for a run that holds no whole lattice.
//
// The tracker reads a broken spring's midpoint, the one or two triangles it
// borders, and those triangles' edges (which of them are broken), corners
// (their centroids) and edge midpoints; no other spring or triangle. Held in
// the whole lattice's order (ascending ids), the neighbourhood gives every
// comparison of ids the tracker makes, every triangle's slot on a spring's
// sides and every sum over a triangle's corners and edges as the whole
// lattice does, so the tracker's results are the same bits. Only the ids it
// reports (TipTrack::triangle and ::spring, CrackTip, BranchEvent::triangle,
// MergeEvent::spring) are compact: spring_ids and triangle_ids name them.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/fracture/crack_tracker.hpp"
#include "latdem/fracture/tensile_rupture.hpp"
#include "latdem/lattice/hex_plate.hpp"

namespace latdem {

/// The part of a lattice the crack tracker reads for a set of broken
/// springs: the triangles bordering each, their edges and their corners.
/// Under MPI a rank holds a window of the lattice only, so the rank that
/// tracks cracks cannot hand the tracker the whole lattice's arrays; this is
/// O(broken springs) and gives the same cracks.
struct CrackNeighbourhood {
  std::vector<std::uint64_t> spring_ids;    ///< the whole lattice's id of each spring held, ascending
  std::vector<std::uint64_t> triangle_ids;  ///< likewise of each triangle
  std::vector<std::uint64_t> node_ids;      ///< likewise of each node
  /// What the tracker reads, in compact ids: each node's position (the
  /// whole lattice's bits), each spring's ends (the whole's i and j), each
  /// triangle's corners and edges in the whole's order. Its spring_triangles
  /// counts the triangles held: a broken spring's true count (1 on a free
  /// edge, 2 inside), an intact edge's maybe fewer (the tracker never reads it).
  Triangulation lattice;

  /// The compact id of whole spring `spring`; throws std::invalid_argument if not held.
  [[nodiscard]] SpringId compact_spring(std::uint64_t spring) const;
  /// The breaks with compact spring ids; throws std::invalid_argument for a spring not held.
  [[nodiscard]] std::vector<SpringBreak> compact_breaks(std::span<const SpringBreak> breaks) const;
};

/// From a whole lattice's arrays (any lattice: hex, random...), in one pass
/// over its triangles: for serial runs and tests. `broken` may hold
/// duplicates and be in any order. Throws std::invalid_argument for a broken
/// spring or a held triangle's corner or edge out of range.
CrackNeighbourhood crack_neighbourhood(const Triangulation& whole, std::span<const std::uint64_t> broken);

/// Of the hex lattice of `geometry`, from the closed form and a few rows
/// built at a time (rows around each row holding a broken spring's end i),
/// never the whole lattice: what rank 0 of a windowed MPI run uses. Memory
/// O(broken springs + a few rows); the same arrays as crack_neighbourhood of
/// the whole lattice, bit for bit. Throws std::invalid_argument for a spring
/// not in the lattice.
CrackNeighbourhood hex_crack_neighbourhood(const LatticeGeometry& geometry, std::span<const std::uint64_t> broken);
/// The same of a plate with holes (hex_plate.hpp).
CrackNeighbourhood hex_crack_neighbourhood(const HexPlate& plate, std::span<const std::uint64_t> broken);

}  // namespace latdem
