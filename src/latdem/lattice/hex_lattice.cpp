#include "latdem/lattice/hex_lattice.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace latdem {
namespace {

constexpr double kRowPitch = 0.86602540378443864676;  // sqrt(3)/2: row spacing / L

/// x as an int, refused unless it is a finite count in [lowest, 2^30]: an
/// out-of-range float-to-int cast is undefined behaviour, and no lattice
/// that large fits in memory anyway.
int checked_count(double x, int lowest, const char* what) {
  if (!(x >= lowest && x <= 1073741824.0)) {
    throw std::invalid_argument(std::string(what) + " must be between " + std::to_string(lowest) + " and 2^30, got " +
                                std::to_string(x));
  }
  return static_cast<int>(x);
}

int rows_that_fit(double height, double spacing) {
  // The small tolerance keeps a lattice whose last row lands exactly on y = B.
  return checked_count(std::floor(height / (spacing * kRowPitch) + 1e-9), 0, "the rows below the height") + 1;
}

int nodes_in_row(int row, int subdivisions) {
  return row % 2 == 0 ? subdivisions + 1 : subdivisions;
}

/// Slots of the up to three springs a node owns towards higher node ids.
enum ForwardSlot { kRight = 0, kUpLeft = 1, kUpRight = 2 };
constexpr SpringId kNoSpring = 0xffffffffu;

/// The neighbours node k of `row` owns its springs to, in the order the
/// springs are numbered: right, upper left, upper right (those that exist;
/// the upper ones where row + 1 is held too, `up`).
struct ForwardNeighbours {
  int count = 0;
  ForwardSlot slot[3]{};
  int row[3]{}, k[3]{};
};
ForwardNeighbours forward_neighbours(const LatticeGeometry& g, int row, int k, bool up) {
  ForwardNeighbours out;
  const auto add = [&](ForwardSlot slot, int r, int kk) {
    out.slot[out.count] = slot;
    out.row[out.count] = r;
    out.k[out.count] = kk;
    ++out.count;
  };
  if (k + 1 < nodes_in_row(row, g.subdivisions)) add(kRight, row, k + 1);
  if (!up) return out;
  // For an even row at x = kL they are odd nodes k-1, k; for an odd row at
  // x = (k+1/2)L they are even nodes k, k+1.
  const bool even = row % 2 == 0;
  const int left = even ? k - 1 : k, right = even ? k : k + 1;
  const int upper_n = nodes_in_row(row + 1, g.subdivisions);
  if (left >= 0 && left < upper_n) add(kUpLeft, row + 1, left);
  if (right >= 0 && right < upper_n) add(kUpRight, row + 1, right);
  return out;
}

}  // namespace

LatticeGeometry lattice_geometry_from_subdivisions(double length, double height, int subdivisions) {
  LatticeGeometry g;
  g.length = length;
  g.height = height;
  g.subdivisions = subdivisions;
  g.spacing = length / subdivisions;
  g.rows = rows_that_fit(height, g.spacing);
  return g;
}

LatticeGeometry lattice_geometry_from_spacing(double length, double height, double spacing) {
  const double ratio = length / spacing;
  const double nearest = std::round(ratio);
  const int nx = checked_count(std::abs(ratio - nearest) < 1e-9 * ratio ? nearest : std::floor(ratio), 1,
                               "the subdivisions length / spacing");
  LatticeGeometry g;
  g.length = length;
  g.height = height;
  g.subdivisions = nx;
  g.spacing = spacing;
  g.rows = rows_that_fit(height, spacing);
  return g;
}

LatticeCounts lattice_counts(const LatticeGeometry& g) {
  const std::uint64_t nx = static_cast<std::uint64_t>(g.subdivisions);
  const std::uint64_t rows = static_cast<std::uint64_t>(g.rows);
  const std::uint64_t even_rows = (rows + 1) / 2;
  const std::uint64_t odd_rows = rows / 2;
  LatticeCounts c;
  c.nodes = even_rows * (nx + 1) + odd_rows * nx;
  // Horizontal springs in each row, plus two per odd-row node to each adjacent row.
  c.springs = even_rows * nx + odd_rows * (nx - 1) + (rows - 1) * 2 * nx;
  c.triangles = (rows - 1) * (2 * nx - 1);
  return c;
}

double lattice_triangle_area(double spacing) {
  return 0.5 * kRowPitch * spacing * spacing;
}
double hexagon_area(double spacing) {
  return kRowPitch * spacing * spacing;
}

Vec2 hex_node_position(const LatticeGeometry& g, int row, int k) {
  const double L = g.spacing;
  const double x0 = row % 2 == 0 ? 0.0 : 0.5 * L;
  return {x0 + k * L, row * kRowPitch * L};
}

std::uint64_t hex_row_node_begin(const LatticeGeometry& g, int row) {
  return lattice_counts({g.length, g.height, g.spacing, g.subdivisions, row}).nodes;
}

std::uint64_t hex_row_spring_begin(const LatticeGeometry& g, int row) {
  if (row == 0) return 0;
  // The springs among rows [0, row) and the up-links of row - 1: those among
  // rows [0, row + 1) less row's own horizontal ones.
  if (row == g.rows) return lattice_counts(g).springs;
  const std::uint64_t horizontal = static_cast<std::uint64_t>(nodes_in_row(row, g.subdivisions)) - 1;
  return lattice_counts({g.length, g.height, g.spacing, g.subdivisions, row + 1}).springs - horizontal;
}

std::uint64_t hex_row_triangle_begin(const LatticeGeometry& g, int row) {
  const auto nx = static_cast<std::uint64_t>(g.subdivisions);
  return static_cast<std::uint64_t>(std::min(row, g.rows - 1)) * (2 * nx - 1);
}

std::pair<int, int> hex_rows_reached(const LatticeGeometry& g, double y_low, double y_high) {
  const int top = g.rows - 1;
  const double pitch = kRowPitch * g.spacing;
  const double lo = std::floor(y_low / pitch) - 1.0;
  const double hi = std::ceil(y_high / pitch) + 1.0;
  // Infinities (an infinite range, a zero spacing): every row, to be safe.
  if (std::isnan(lo) || std::isnan(hi)) return {0, top};
  if (hi < 0.0 || lo > top || lo > hi) return {1, 0};
  return {lo < 0.0 ? 0 : static_cast<int>(lo), hi > top ? top : static_cast<int>(hi)};
}

HexSpringEnds hex_spring_ends(const LatticeGeometry& g, int row, std::uint64_t offset) {
  const int n = nodes_in_row(row, g.subdivisions);
  const bool up = row + 1 < g.rows, even = row % 2 == 0;
  // The springs nodes [0, k) of the row own: every node but the row's ends
  // owns 3 with an upper row (an even row's first 2, its last 1; an odd
  // row's last 2), 1 without (the last none).
  const auto owned_before = [&](int k) -> std::uint64_t {
    const auto kk = static_cast<std::uint64_t>(k);
    if (!up) return std::min<std::uint64_t>(kk, static_cast<std::uint64_t>(n - 1));
    if (!even) return 3 * kk;
    return k == 0 ? 0 : 2 + 3 * (kk - 1);
  };
  int k = std::min(n - 1, static_cast<int>(offset / (up ? 3 : 1)));
  while (k > 0 && owned_before(k) > offset) --k;
  while (k + 1 < n && owned_before(k + 1) <= offset) ++k;
  const ForwardNeighbours to = forward_neighbours(g, row, k, up);
  const std::uint64_t s = offset - owned_before(k);
  if (s >= static_cast<std::uint64_t>(to.count)) {
    throw std::invalid_argument("row " + std::to_string(row) + " owns no spring " + std::to_string(offset));
  }
  return {hex_row_node_begin(g, row) + static_cast<std::uint64_t>(k),
          hex_row_node_begin(g, to.row[s]) + static_cast<std::uint64_t>(to.k[s])};
}

HexLattice build_hex_lattice(const LatticeGeometry& g) {
  return build_hex_lattice_rows(g, 0, g.rows);
}

HexLattice build_hex_lattice_rows(const LatticeGeometry& g, int first_row, int end_row) {
  if (g.subdivisions < 2 || g.rows < 2) {
    throw std::invalid_argument("hex lattice needs at least 2 subdivisions and 2 rows");
  }
  if (first_row < 0 || end_row > g.rows || end_row - first_row < 1) {
    throw std::invalid_argument("rows [" + std::to_string(first_row) + ", " + std::to_string(end_row) +
                                ") are not a range of the lattice's " + std::to_string(g.rows));
  }
  const LatticeCounts counts = lattice_counts({g.length, g.height, g.spacing, g.subdivisions, end_row - first_row});
  HexLattice lat;
  lat.geometry = g;
  lat.first_row = first_row;
  lat.position.reserve(counts.nodes);
  lat.row_of.reserve(counts.nodes);
  lat.row_start.reserve(static_cast<std::size_t>(end_row - first_row) + 1);

  // Positions from the global row index alone: a range of rows has the
  // whole lattice's coordinates, bit for bit.
  for (int row = first_row; row < end_row; ++row) {
    lat.row_start.push_back(static_cast<NodeId>(lat.position.size()));
    for (int k = 0; k < nodes_in_row(row, g.subdivisions); ++k) {
      lat.position.push_back(hex_node_position(g, row, k));
      lat.row_of.push_back(row);
    }
  }
  lat.row_start.push_back(static_cast<NodeId>(lat.position.size()));

  // Springs in node order, each node owning those to its right and upper
  // neighbours: the two ends of a spring are close in memory.
  const auto node_at = [&](int row, int k) { return lat.row_start[row - first_row] + static_cast<NodeId>(k); };
  std::vector<std::array<SpringId, 3>> forward(lat.position.size(), {kNoSpring, kNoSpring, kNoSpring});
  lat.spring_i.reserve(counts.springs);
  lat.spring_j.reserve(counts.springs);
  const auto add_spring = [&](NodeId i, NodeId j, ForwardSlot slot) {
    forward[i][slot] = static_cast<SpringId>(lat.spring_i.size());
    lat.spring_i.push_back(i);
    lat.spring_j.push_back(j);
  };
  for (int row = first_row; row < end_row; ++row) {
    for (int k = 0; k < nodes_in_row(row, g.subdivisions); ++k) {
      const ForwardNeighbours to = forward_neighbours(g, row, k, row + 1 < end_row);
      for (int s = 0; s < to.count; ++s) add_spring(node_at(row, k), node_at(to.row[s], to.k[s]), to.slot[s]);
    }
  }

  // Triangles between each pair of rows, counter-clockwise.
  lat.triangle_nodes.reserve(3 * counts.triangles);
  const auto add_triangle = [&](NodeId a, NodeId b, NodeId c) {
    lat.triangle_nodes.insert(lat.triangle_nodes.end(), {a, b, c});
  };
  const int nx = g.subdivisions;
  for (int row = first_row; row + 1 < end_row; ++row) {
    if (row % 2 == 0) {
      for (int k = 0; k < nx; ++k) add_triangle(node_at(row, k), node_at(row, k + 1), node_at(row + 1, k));
      for (int k = 0; k + 1 < nx; ++k) add_triangle(node_at(row, k + 1), node_at(row + 1, k + 1), node_at(row + 1, k));
    } else {
      for (int k = 0; k + 1 < nx; ++k) add_triangle(node_at(row, k), node_at(row, k + 1), node_at(row + 1, k + 1));
      for (int k = 0; k < nx; ++k) add_triangle(node_at(row, k), node_at(row + 1, k + 1), node_at(row + 1, k));
    }
  }
  // How many triangles border each spring: 2 inside, 1 along a free edge.
  lat.spring_triangles.assign(lat.spring_i.size(), 0);
  const auto spring_between = [&](NodeId a, NodeId b) {
    if (a > b) std::swap(a, b);
    ForwardSlot slot = kRight;
    if (lat.row_of[a] != lat.row_of[b]) slot = lat.position[b].x < lat.position[a].x ? kUpLeft : kUpRight;
    const SpringId s = forward[a][slot];
    if (s == kNoSpring || lat.spring_j[s] != b) throw std::logic_error("triangle edge without a spring");
    return s;
  };
  lat.triangle_springs.reserve(lat.triangle_nodes.size());
  for (std::size_t t = 0; t < lat.triangle_count(); ++t) {
    const NodeId* v = &lat.triangle_nodes[3 * t];
    for (int k = 0; k < 3; ++k) {
      const SpringId e = spring_between(v[k], v[(k + 1) % 3]);
      lat.triangle_springs.push_back(e);
      ++lat.spring_triangles[e];
    }
  }
  return lat;
}

}  // namespace latdem
