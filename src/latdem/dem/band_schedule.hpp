#pragma once
// How the force pass splits a lattice among threads without two threads ever
// adding to the same particle: the rows are cut into bands (a fixed number of
// rows each, chosen from the lattice alone, never from the thread count).
// Phase A runs the springs and triangles inside each band, one band per
// task; phase B the ones that cross from a band's last row into the next,
// one boundary per task. Bands of at least two rows keep the boundaries
// apart. Every particle receives its forces in an order fixed by the
// lattice, so results are bitwise identical for any thread count. (The same
// cut is the first step toward MPI domains, with phase B as the halo.)
#include <cstddef>
#include <vector>

#include "latdem/lattice/hex_plate.hpp"

namespace latdem {

struct BandSchedule {
  std::vector<NodeId> node_begin;              ///< band b owns nodes [node_begin[b], node_begin[b+1])
  std::vector<std::size_t> spring_begin;       ///< springs whose node_i is in band b (springs are node-major)
  std::vector<std::size_t> spring_last_row;    ///< first spring owned by band b's last row
  std::vector<std::size_t> triangle_begin;     ///< triangles whose lowest node is in band b
  std::vector<std::size_t> triangle_last_row;  ///< first triangle owned by band b's last row (all cross)

  [[nodiscard]] std::size_t bands() const { return node_begin.empty() ? 0 : node_begin.size() - 1; }
  [[nodiscard]] bool empty() const { return bands() == 0; }
};

/// Bands of `rows_per_band` rows (>= 2) over a lattice whose springs are
/// node-major and whose triangles are ordered by their lower row, cut where
/// `rows` start. For a range of a lattice's rows (build_hex_lattice_rows,
/// HexPlate::rows) every band of the whole lattice, cut to the rows held, as
/// band_schedule_of_rows finds without building them.
BandSchedule band_schedule(const Triangulation& lattice, const HexRows& rows, int rows_per_band);

/// The first row of each band of `rows_per_band` rows over `rows` rows, then `rows`.
std::vector<int> band_first_rows(int rows, int rows_per_band);

/// The bands of the whole lattice of `geometry` (holes none) in the
/// numbering of its rows [first_row, end_row) alone (build_hex_lattice_rows),
/// computed without building anything: every band of the whole lattice is
/// there, in the same order, each cut to the rows held (a band outside them
/// holds nothing). For rows [0, rows) it is band_schedule of the whole
/// lattice. A rank of a run over MPI steps its own bands of this with the
/// band indices one process uses.
BandSchedule band_schedule_of_rows(const LatticeGeometry& geometry, int rows_per_band, int first_row, int end_row);
/// The same for a plate with holes.
BandSchedule band_schedule_of_rows(const HexPlate& plate, int rows_per_band, int first_row, int end_row);

/// The rows per band latdem uses: about 64 bands, at least 2 rows each.
int default_rows_per_band(int rows);
/// The rows per band for about `bands` bands (lattice.bands; 0: the default).
int rows_per_band_for(int rows, std::size_t bands);
/// The nodes per band of an irregular lattice (band_schedule_by_connectivity)
/// for about `bands` bands (0: about 64, at least 64 nodes each).
std::size_t nodes_per_band_for(std::size_t nodes, std::size_t bands);

/// Bands of any lattice whose springs are node-major (sorted by node_i,
/// node_i < node_j) and whose triangles are sorted by their lowest node,
/// cut by node id (about `nodes_per_band` each) where the connectivity
/// allows: every spring joins the same or the next band, and the nodes the
/// crossing of one boundary touches are apart from those of the next. A
/// lattice numbered slab by slab (the random lattice: by bands of y) cuts
/// into slabs. Fewer bands, down to one, where it does not allow more.
BandSchedule band_schedule_by_connectivity(std::size_t node_count, const std::vector<NodeId>& spring_i,
                                           const std::vector<NodeId>& spring_j,
                                           const std::vector<NodeId>& triangle_nodes, std::size_t nodes_per_band);

/// The bands each of `ranks` ranks (MPI) steps: rank r has [first[r], first[r+1]),
/// about the same number of particles each. Throws std::invalid_argument
/// when there are more ranks than bands.
std::vector<std::size_t> slab_bands(const BandSchedule& schedule, int ranks);

/// One band holding everything: the serial order of a model without a lattice.
BandSchedule single_band(std::size_t nodes, std::size_t springs, std::size_t triangles);

}  // namespace latdem
