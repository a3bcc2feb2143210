#include "latdem/dem/band_schedule.hpp"

#include <algorithm>

namespace latdem {

int default_rows_per_band(int rows) { return std::max(2, rows / 64); }

BandSchedule band_schedule(const HexLattice& lat, int rows_per_band) {
  rows_per_band = std::max(2, rows_per_band);
  BandSchedule s;
  const int rows = lat.geometry.rows;
  // First spring / triangle owned by a node with id >= n (springs sorted by node_i,
  // triangles by their lowest node).
  const auto first_spring_from = [&](NodeId n) {
    return static_cast<std::size_t>(std::lower_bound(lat.spring_i.begin(), lat.spring_i.end(), n) - lat.spring_i.begin());
  };
  std::vector<NodeId> triangle_low(lat.triangle_count());
  for (std::size_t t = 0; t < triangle_low.size(); ++t)
    triangle_low[t] = std::min({lat.triangle_nodes[3 * t], lat.triangle_nodes[3 * t + 1], lat.triangle_nodes[3 * t + 2]});
  const auto first_triangle_from = [&](NodeId n) {
    return static_cast<std::size_t>(std::lower_bound(triangle_low.begin(), triangle_low.end(), n) - triangle_low.begin());
  };
  for (int r = 0; r < rows; r += rows_per_band) {
    // A last band of one row would touch the previous boundary: merge it.
    const int end = rows - (r + rows_per_band) < 2 ? rows : r + rows_per_band;
    const NodeId first = lat.row_start[r];
    const NodeId last_row = lat.row_start[end - 1];
    s.node_begin.push_back(first);
    s.spring_begin.push_back(first_spring_from(first));
    s.spring_last_row.push_back(first_spring_from(last_row));
    s.triangle_begin.push_back(first_triangle_from(first));
    s.triangle_last_row.push_back(first_triangle_from(last_row));
    if (end == rows) break;
    r = end - rows_per_band;
  }
  s.node_begin.push_back(static_cast<NodeId>(lat.node_count()));
  s.spring_begin.push_back(lat.spring_count());
  s.triangle_begin.push_back(lat.triangle_count());
  return s;
}

BandSchedule single_band(std::size_t nodes, std::size_t springs, std::size_t triangles) {
  BandSchedule s;
  s.node_begin = {0, static_cast<NodeId>(nodes)};
  s.spring_begin = {0, springs};
  s.spring_last_row = {springs};
  s.triangle_begin = {0, triangles};
  s.triangle_last_row = {triangles};
  return s;
}

}  // namespace latdem
