#pragma once
// The hex lattice of a rectangle less the particles inside circular holes
// (the paper's "imitated defect"), numbered as build_hex_lattice then
// without_nodes per hole number it, and known row by row without building
// it: what an MPI rank holding one window of a plate with a hole knows of
// the rest. Only the rows a hole reaches differ from the closed form of
// hex_lattice.hpp; their counts are found once, by building those rows
// (two at a time), and everything else is the closed form less what the
// holes below removed.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/lattice/hex_lattice.hpp"

namespace latdem {

/// A hole: the particles within `radius` of `centre` (nodes_in_circle's test) are removed, m.
struct CircularHole {
  Vec2 centre{};
  double radius = 0.0;
};

/// What row R of a range of rows holds: its nodes, the springs they own
/// (along the row, and up to row R + 1 where that row is held too) and the
/// triangles between R and R + 1 (likewise).
struct HexRowCounts {
  std::uint64_t nodes = 0, springs = 0, triangles = 0;
};

class HexPlate {
 public:
  /// Throws std::invalid_argument for a geometry build_hex_lattice refuses.
  HexPlate(const LatticeGeometry& geometry, std::vector<CircularHole> holes);

  [[nodiscard]] const LatticeGeometry& geometry() const { return geometry_; }
  [[nodiscard]] std::span<const CircularHole> holes() const { return holes_; }
  /// The particles each hole removes of those the holes before it left (a
  /// hole that removes none is a mistake in the case).
  [[nodiscard]] std::span<const std::uint64_t> removed_by_hole() const { return removed_by_hole_; }

  /// Row `row`'s counts in a range of rows whose row + 1 is held (`up`) or not.
  [[nodiscard]] HexRowCounts row_counts(int row, bool up) const;
  /// The whole holed lattice's ids of row `row`'s first node, first spring
  /// (of those its nodes own) and first triangle (of those between it and
  /// the row above); `row` may be geometry().rows, giving the counts.
  [[nodiscard]] std::uint64_t row_node_begin(int row) const;
  [[nodiscard]] std::uint64_t row_spring_begin(int row) const;
  [[nodiscard]] std::uint64_t row_triangle_begin(int row) const;
  [[nodiscard]] LatticeCounts counts() const;

  /// Rows [first_row, end_row) built, less the holes' particles: the whole
  /// holed lattice's rows bit for bit (positions, order), its ids the
  /// whole's less row_*_begin(first_row) (springs: but those of its top row
  /// where end_row < rows, which lack their up-links). Rows a hole empties
  /// stay, with no nodes.
  [[nodiscard]] HexLattice rows(int first_row, int end_row) const;

  /// The row of whole node `node` / of whole spring `spring`'s end i.
  [[nodiscard]] int row_of_node(std::uint64_t node) const;
  [[nodiscard]] int row_of_spring(std::uint64_t spring) const;
  /// Whole node `node`'s reference position (the built lattice's bits), m.
  [[nodiscard]] Vec2 node_position(std::uint64_t node) const;
  /// Whole spring `spring`'s two ends, i < j.
  [[nodiscard]] HexSpringEnds spring_ends(std::uint64_t spring) const;

 private:
  /// What the holes remove of a row the closed form fills.
  struct RowRemoval {
    int row = 0;
    std::uint64_t nodes = 0;      ///< of the row
    std::uint64_t along = 0;      ///< springs along the row
    std::uint64_t up = 0;         ///< springs from it to row + 1
    std::uint64_t triangles = 0;  ///< between it and row + 1
  };
  /// The removal of `row`, or nullptr for a row the holes leave whole (with its up-links and triangles).
  [[nodiscard]] const RowRemoval* removal(int row) const;
  /// How many of removals_ are of rows below `row` (the index of the first at or above it).
  [[nodiscard]] std::size_t removals_below(int row) const;
  /// Rows [first_row, end_row) of the closed form, less the holes' particles.
  [[nodiscard]] HexLattice holed(HexLattice built) const;

  LatticeGeometry geometry_;
  std::vector<CircularHole> holes_;
  std::vector<std::uint64_t> removed_by_hole_;
  std::vector<RowRemoval> removals_;  ///< of the rows a hole reaches (or whose upper row it reaches), ascending
  /// Prefix sums over removals_: what the rows before removals_[k] lost.
  std::vector<std::uint64_t> nodes_before_, springs_before_, triangles_before_;
};

}  // namespace latdem
