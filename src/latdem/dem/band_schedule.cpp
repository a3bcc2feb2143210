#include "latdem/dem/band_schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace latdem {

int default_rows_per_band(int rows) {
  return std::max(2, rows / 64);
}

int rows_per_band_for(int rows, std::size_t bands) {
  if (bands == 0) return default_rows_per_band(rows);
  return std::max(2, rows / static_cast<int>(std::min<std::size_t>(bands, static_cast<std::size_t>(rows))));
}

std::size_t nodes_per_band_for(std::size_t nodes, std::size_t bands) {
  return bands > 0 ? std::max<std::size_t>(nodes / bands, 2) : std::max<std::size_t>(nodes / 64, 64);
}

std::vector<int> band_first_rows(int rows, int rows_per_band) {
  rows_per_band = std::max(2, rows_per_band);
  std::vector<int> first;
  for (int r = 0; r < rows; r += rows_per_band) {
    first.push_back(r);
    // A last band of one row would touch the previous boundary: merge it.
    if (rows - (r + rows_per_band) < 2) break;
  }
  first.push_back(rows);
  return first;
}

BandSchedule band_schedule(const Triangulation& lat, const HexRows& rows, int rows_per_band) {
  BandSchedule s;
  // First spring / triangle owned by a node with id >= n (springs sorted by node_i,
  // triangles by their lowest node).
  const auto first_spring_from = [&](NodeId n) {
    return static_cast<std::size_t>(std::lower_bound(lat.spring_i.begin(), lat.spring_i.end(), n) -
                                    lat.spring_i.begin());
  };
  std::vector<NodeId> triangle_low(lat.triangle_count());
  for (std::size_t t = 0; t < triangle_low.size(); ++t)
    triangle_low[t] =
        std::min({lat.triangle_nodes[3 * t], lat.triangle_nodes[3 * t + 1], lat.triangle_nodes[3 * t + 2]});
  const auto first_triangle_from = [&](NodeId n) {
    return static_cast<std::size_t>(std::lower_bound(triangle_low.begin(), triangle_low.end(), n) -
                                    triangle_low.begin());
  };
  // Every band of the whole lattice, cut to the rows this one holds (all of
  // them, or a range: build_hex_lattice_rows).
  const int first_held = rows.first_row, end_held = rows.first_row + static_cast<int>(rows.row_start.size()) - 1;
  const auto row_begin = [&](int row) { return rows.row_start[std::clamp(row, first_held, end_held) - first_held]; };
  const std::vector<int> first_rows = band_first_rows(rows.geometry.rows, rows_per_band);
  for (std::size_t b = 0; b + 1 < first_rows.size(); ++b) {
    const NodeId first = row_begin(first_rows[b]);
    const NodeId last_row = row_begin(first_rows[b + 1] - 1);
    s.node_begin.push_back(first);
    s.spring_begin.push_back(first_spring_from(first));
    s.spring_last_row.push_back(first_spring_from(last_row));
    s.triangle_begin.push_back(first_triangle_from(first));
    s.triangle_last_row.push_back(first_triangle_from(last_row));
  }
  s.node_begin.push_back(static_cast<NodeId>(lat.node_count()));
  s.spring_begin.push_back(lat.spring_count());
  s.triangle_begin.push_back(lat.triangle_count());
  return s;
}

BandSchedule band_schedule_of_rows(const LatticeGeometry& g, int rows_per_band, int first_row, int end_row) {
  return band_schedule_of_rows(HexPlate(g, {}), rows_per_band, first_row, end_row);
}

BandSchedule band_schedule_of_rows(const HexPlate& plate, int rows_per_band, int first_row, int end_row) {
  // What HexPlate::rows holds before each of its rows, row by row.
  std::vector<std::size_t> nodes_before{0}, springs_before{0}, triangles_before{0};
  for (int row = first_row; row < end_row; ++row) {
    const HexRowCounts c = plate.row_counts(row, row + 1 < end_row);
    nodes_before.push_back(nodes_before.back() + c.nodes);
    springs_before.push_back(springs_before.back() + c.springs);
    triangles_before.push_back(triangles_before.back() + c.triangles);
  }
  const auto held = [&](int row) { return static_cast<std::size_t>(std::clamp(row, first_row, end_row) - first_row); };
  BandSchedule s;
  const std::vector<int> first_rows = band_first_rows(plate.geometry().rows, rows_per_band);
  for (std::size_t b = 0; b + 1 < first_rows.size(); ++b) {
    const std::size_t first = held(first_rows[b]), last_row = held(first_rows[b + 1] - 1);
    s.node_begin.push_back(static_cast<NodeId>(nodes_before[first]));
    s.spring_begin.push_back(springs_before[first]);
    s.spring_last_row.push_back(springs_before[last_row]);
    s.triangle_begin.push_back(triangles_before[first]);
    s.triangle_last_row.push_back(triangles_before[last_row]);
  }
  s.node_begin.push_back(static_cast<NodeId>(nodes_before.back()));
  s.spring_begin.push_back(springs_before.back());
  s.triangle_begin.push_back(triangles_before.back());
  return s;
}

std::vector<std::size_t> slab_bands(const BandSchedule& schedule, int ranks) {
  const std::size_t bands = schedule.bands();
  if (ranks < 1) throw std::invalid_argument("at least one rank");
  if (static_cast<std::size_t>(ranks) > bands) {
    throw std::invalid_argument(
        fmt::format("{} ranks for a lattice of {} slabs (bands): run on at most {} ranks", ranks, bands, bands));
  }
  // Rank r starts at the first band whose particles reach r/ranks of them
  // all, each rank keeping at least one band.
  const double nodes = static_cast<double>(schedule.node_begin.back());
  std::vector<std::size_t> first(static_cast<std::size_t>(ranks) + 1, 0);
  first.back() = bands;
  for (std::size_t r = 1; r < static_cast<std::size_t>(ranks); ++r) {
    const double target = nodes * static_cast<double>(r) / ranks;
    std::size_t b = first[r - 1] + 1;
    while (b < bands - (static_cast<std::size_t>(ranks) - r) && static_cast<double>(schedule.node_begin[b]) < target)
      ++b;
    first[r] = b;
  }
  return first;
}

BandSchedule band_schedule_by_connectivity(std::size_t n, const std::vector<NodeId>& spring_i,
                                           const std::vector<NodeId>& spring_j,
                                           const std::vector<NodeId>& triangle_nodes, std::size_t nodes_per_band) {
  const std::size_t springs = spring_i.size(), triangles = triangle_nodes.size() / 3;
  if (n == 0) return single_band(n, springs, triangles);
  // reach[i]: the highest node joined to any node <= i (every triangle edge is a spring).
  std::vector<NodeId> reach(n);
  for (std::size_t i = 0; i < n; ++i) reach[i] = static_cast<NodeId>(i);
  for (std::size_t e = 0; e < springs; ++e) reach[spring_i[e]] = std::max(reach[spring_i[e]], spring_j[e]);
  for (std::size_t i = 1; i < n; ++i) reach[i] = std::max(reach[i], reach[i - 1]);
  // crosser[c]: the lowest node joined to a node >= c (n: none), for a cut at c.
  std::vector<NodeId> crosser(n + 1, static_cast<NodeId>(n));
  for (std::size_t e = 0; e < springs; ++e) crosser[spring_j[e]] = std::min(crosser[spring_j[e]], spring_i[e]);
  for (std::size_t c = n; c-- > 0;) crosser[c] = std::min(crosser[c], crosser[c + 1]);
  const auto first_spring_from = [&](NodeId node) {
    return static_cast<std::size_t>(std::lower_bound(spring_i.begin(), spring_i.end(), node) - spring_i.begin());
  };
  std::vector<NodeId> low(triangles);
  for (std::size_t t = 0; t < triangles; ++t)
    low[t] = std::min({triangle_nodes[3 * t], triangle_nodes[3 * t + 1], triangle_nodes[3 * t + 2]});
  const auto first_triangle_from = [&](NodeId node) {
    return static_cast<std::size_t>(std::lower_bound(low.begin(), low.end(), node) - low.begin());
  };
  if (!std::is_sorted(spring_i.begin(), spring_i.end()) || !std::is_sorted(low.begin(), low.end()))
    return single_band(n, springs, triangles);

  // Cuts c_0 = 0 < c_1 < ... : a cut c is valid after the previous one p when
  // the springs of nodes below p stay below c (each joins the same or the next
  // band), and what crosses p stays below the first node that crosses c.
  std::vector<NodeId> cuts = {0};
  nodes_per_band = std::max<std::size_t>(nodes_per_band, 2);
  for (;;) {
    const NodeId p = cuts.back();
    // The band before p must reach no further than the next band, and what
    // crosses p must end below the first node that crosses the next cut (so
    // two boundaries' crossing parts share no node, on any thread).
    const auto valid = [&](std::size_t cut) { return p == 0 || (reach[p - 1] < cut && reach[p - 1] < crosser[cut]); };
    std::size_t c = p + nodes_per_band;
    while (c < n && !valid(c)) ++c;
    // A last band of a few nodes would only cost a boundary: it joins the one before.
    if (c + nodes_per_band / 2 >= n) break;
    cuts.push_back(static_cast<NodeId>(c));
  }
  BandSchedule s;
  for (std::size_t b = 0; b < cuts.size(); ++b) {
    const NodeId first = cuts[b];
    const NodeId next = b + 1 < cuts.size() ? cuts[b + 1] : static_cast<NodeId>(n);
    // The crossing part starts at the first node that reaches the next band.
    const NodeId crossing_from = b + 1 < cuts.size() ? std::max(first, crosser[next]) : next;
    s.node_begin.push_back(first);
    s.spring_begin.push_back(first_spring_from(first));
    s.spring_last_row.push_back(first_spring_from(crossing_from));
    s.triangle_begin.push_back(first_triangle_from(first));
    s.triangle_last_row.push_back(first_triangle_from(crossing_from));
  }
  s.node_begin.push_back(static_cast<NodeId>(n));
  s.spring_begin.push_back(springs);
  s.triangle_begin.push_back(triangles);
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
