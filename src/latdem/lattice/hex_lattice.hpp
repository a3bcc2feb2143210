#pragma once
// The regular triangular ("hexagonal particle") lattice over a rectangle
// (docs/model.md section 1). Row j sits at y = j * L * sqrt(3)/2; even rows start at
// x = 0 and hold nx + 1 nodes, odd rows start at x = L/2 and hold nx nodes.
// Rows are added while they fit inside the height B, so the lattice spans
// (rows - 1) * L * sqrt(3)/2 <= B.
#include <cstdint>
#include <utility>
#include <vector>

#include "latdem/core/ids.hpp"
#include "latdem/core/vec2.hpp"
#include "latdem/lattice/triangulation.hpp"

namespace latdem {

struct LatticeGeometry {
  double length = 0.0;   ///< H, extent along x, m
  double height = 0.0;   ///< B, extent along y, m
  double spacing = 0.0;  ///< L, nearest-neighbour distance, m
  int subdivisions = 0;  ///< nx, spacings along an even row
  int rows = 0;          ///< number of node rows
};

/// Chooses nx = H / L (rounded to the nearest integer when H/L is within
/// 1e-9 of it, otherwise rounded down) and the number of rows that fit in B.
LatticeGeometry lattice_geometry_from_spacing(double length, double height, double spacing);
/// L = H / nx.
LatticeGeometry lattice_geometry_from_subdivisions(double length, double height, int subdivisions);

/// Counts without building anything: used to refuse lattices too big for memory.
struct LatticeCounts {
  std::uint64_t nodes = 0;
  std::uint64_t springs = 0;
  std::uint64_t triangles = 0;
};
LatticeCounts lattice_counts(const LatticeGeometry& geometry);

/// What the regular lattice has beyond its triangulation: its rows, the
/// fast path of spring runs and bands (band_schedule, edge_nodes by row),
/// and the closed forms of its numbering (the geometry).
struct HexRows {
  LatticeGeometry geometry;       ///< of the whole lattice, also when this holds a range of its rows
  int first_row = 0;              ///< the whole lattice's index of this one's row 0 (build_hex_lattice_rows)
  std::vector<int> row_of;        ///< the whole lattice's row index of each node
  std::vector<NodeId> row_start;  ///< first node of each row held; row_start.back() = node count

  /// Whether this holds every row of `geometry` (not a range of them).
  [[nodiscard]] bool whole() const {
    return first_row == 0 && row_start.size() == static_cast<std::size_t>(geometry.rows) + 1;
  }
};

/// The regular lattice: a triangulation (nodes row by row, springs
/// node-major, triangles by their lower row) and its rows. It is passed as
/// a `const Triangulation&` wherever any lattice will do, and as a
/// `const HexRows&` where the rows are read.
struct HexLattice : Triangulation, HexRows {};

HexLattice build_hex_lattice(const LatticeGeometry& geometry);

/// Rows [first_row, end_row) of that lattice alone, with the springs and
/// triangles among them: what one MPI rank builds of a lattice larger than
/// a machine. Its positions are the whole lattice's, bit for bit, and its
/// nodes, springs and triangles are the whole's in the same order, numbered
/// from 0 (the whole's node row_start[first_row] is node 0 here).
HexLattice build_hex_lattice_rows(const LatticeGeometry& geometry, int first_row, int end_row);

/// Where the whole lattice numbers row `row`'s things, without building
/// anything: its first node, its first spring (springs are node-major, each
/// node owning those to its right and upper neighbours) and the first
/// triangle between it and the row above. `row` may be `geometry.rows`: the
/// counts.
std::uint64_t hex_row_node_begin(const LatticeGeometry& geometry, int row);
std::uint64_t hex_row_spring_begin(const LatticeGeometry& geometry, int row);
std::uint64_t hex_row_triangle_begin(const LatticeGeometry& geometry, int row);
/// The rows [first, second] whose y lies in [y_low, y_high], a row to spare
/// on each side, clamped to the lattice; first > second where none does.
std::pair<int, int> hex_rows_reached(const LatticeGeometry& geometry, double y_low, double y_high);

/// Reference position of node k of a row, as build_hex_lattice_rows puts it (the same bits).
Vec2 hex_node_position(const LatticeGeometry& geometry, int row, int k);

/// The two ends, i < j, of the whole lattice's spring hex_row_spring_begin(row)
/// + offset (the offset-th of those row `row`'s nodes own), from the closed
/// form alone: what a rank holding one window names another's spring by.
/// Throws std::invalid_argument for an offset past the row's springs.
struct HexSpringEnds {
  std::uint64_t i = 0, j = 0;
};
HexSpringEnds hex_spring_ends(const LatticeGeometry& geometry, int row, std::uint64_t offset);

/// Area of one lattice triangle, sqrt(3)/4 * L^2 (m^2).
double lattice_triangle_area(double spacing);
/// Area of one hexagonal particle, sqrt(3)/2 * L^2 (m^2), the paper's A_i (Eq. 12).
double hexagon_area(double spacing);

}  // namespace latdem
