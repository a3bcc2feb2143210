#include "latdem/fracture/crack_neighbourhood.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <stdexcept>
#include <string>

namespace latdem {
namespace {

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("crack neighbourhood: " + what);
}

struct HeldTriangle {
  std::uint64_t id = 0;
  std::array<std::uint64_t, 3> nodes{};    // whole ids, the whole's order of corners
  std::array<std::uint64_t, 3> springs{};  // whole ids, the whole's order of edges
};
struct HeldSpring {
  std::uint64_t id = 0, i = 0, j = 0;  // whole ids
};
struct HeldNode {
  std::uint64_t id = 0;
  Vec2 position{};
};

/// What was found of the neighbourhood, in whole ids, in any order and with
/// repeats (a triangle bordering broken springs of two rows is met twice).
struct Found {
  std::vector<HeldTriangle> triangles;
  std::vector<HeldSpring> springs;
  std::vector<HeldNode> nodes;
};

template <class Held>
void sort_unique(std::vector<Held>& held) {
  std::sort(held.begin(), held.end(), [](const Held& a, const Held& b) { return a.id < b.id; });
  held.erase(std::unique(held.begin(), held.end(), [](const Held& a, const Held& b) { return a.id == b.id; }),
             held.end());
}

template <class Id>
Id compact_id(const std::vector<std::uint64_t>& ids, std::uint64_t id) {
  const auto it = std::lower_bound(ids.begin(), ids.end(), id);
  if (it == ids.end() || *it != id)
    throw std::logic_error("crack neighbourhood: id " + std::to_string(id) + " not held");
  return static_cast<Id>(it - ids.begin());
}

/// The compact arrays, renumbered in the whole's order: ascending ids keep
/// every order the tracker sees (a spring's first and second side, which
/// broken edge of a triangle it meets first, the order of tip triangles).
CrackNeighbourhood assemble(Found found) {
  sort_unique(found.triangles);
  sort_unique(found.springs);
  sort_unique(found.nodes);
  require(found.springs.size() < std::numeric_limits<SpringId>::max() &&
              found.nodes.size() < std::numeric_limits<NodeId>::max() &&
              found.triangles.size() < std::numeric_limits<TriangleId>::max(),
          "too many springs, triangles or nodes for 32-bit ids");
  CrackNeighbourhood n;
  Triangulation& held = n.lattice;
  for (const HeldNode& node : found.nodes) {
    n.node_ids.push_back(node.id);
    held.position.push_back(node.position);
  }
  for (const HeldSpring& s : found.springs) {
    n.spring_ids.push_back(s.id);
    held.spring_i.push_back(compact_id<NodeId>(n.node_ids, s.i));
    held.spring_j.push_back(compact_id<NodeId>(n.node_ids, s.j));
  }
  held.spring_triangles.assign(n.spring_ids.size(), 0);
  for (const HeldTriangle& t : found.triangles) {
    n.triangle_ids.push_back(t.id);
    for (int k = 0; k < 3; ++k) {
      held.triangle_nodes.push_back(compact_id<NodeId>(n.node_ids, t.nodes[static_cast<std::size_t>(k)]));
      const auto s = compact_id<SpringId>(n.spring_ids, t.springs[static_cast<std::size_t>(k)]);
      held.triangle_springs.push_back(s);
      ++held.spring_triangles[s];
    }
  }
  return n;
}

std::vector<std::uint64_t> sorted_distinct(std::span<const std::uint64_t> ids) {
  std::vector<std::uint64_t> sorted(ids.begin(), ids.end());
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  return sorted;
}

}  // namespace

SpringId CrackNeighbourhood::compact_spring(std::uint64_t spring) const {
  const auto it = std::lower_bound(spring_ids.begin(), spring_ids.end(), spring);
  require(it != spring_ids.end() && *it == spring, "spring " + std::to_string(spring) + " is not held");
  return static_cast<SpringId>(it - spring_ids.begin());
}

std::vector<SpringBreak> CrackNeighbourhood::compact_breaks(std::span<const SpringBreak> breaks) const {
  std::vector<SpringBreak> compact(breaks.begin(), breaks.end());
  for (SpringBreak& b : compact) b.spring = compact_spring(b.spring);
  return compact;
}

CrackNeighbourhood crack_neighbourhood(const Triangulation& whole, std::span<const std::uint64_t> broken) {
  const std::vector<std::uint64_t> cut = sorted_distinct(broken);
  const std::size_t nodes = whole.position.size(), springs = whole.spring_i.size();
  require(whole.spring_j.size() == springs && whole.triangle_nodes.size() % 3 == 0 &&
              whole.triangle_springs.size() == whole.triangle_nodes.size(),
          "inconsistent lattice arrays");
  if (!cut.empty()) require(cut.back() < springs, "broken spring " + std::to_string(cut.back()) + " is not a spring");

  Found found;
  const auto hold_spring = [&](std::uint64_t s) {
    require(s < springs, "a triangle edge is not a spring");
    const NodeId i = whole.spring_i[s], j = whole.spring_j[s];
    require(i < nodes && j < nodes, "a spring end is not a node");
    found.springs.push_back({s, i, j});
    found.nodes.push_back({i, whole.position[i]});
    found.nodes.push_back({j, whole.position[j]});
  };
  for (const std::uint64_t s : cut) hold_spring(s);
  const std::size_t triangles = whole.triangle_nodes.size() / 3;
  for (std::size_t t = 0; t < triangles; ++t) {
    const auto edge = [&](int k) -> std::uint64_t {
      return whole.triangle_springs[3 * t + static_cast<std::size_t>(k)];
    };
    if (!std::binary_search(cut.begin(), cut.end(), edge(0)) && !std::binary_search(cut.begin(), cut.end(), edge(1)) &&
        !std::binary_search(cut.begin(), cut.end(), edge(2)))
      continue;
    HeldTriangle held;
    held.id = t;
    for (std::size_t k = 0; k < 3; ++k) {
      const NodeId corner = whole.triangle_nodes[3 * t + k];
      require(corner < nodes, "a triangle corner is not a node");
      held.nodes[k] = corner;
      held.springs[k] = whole.triangle_springs[3 * t + k];
      found.nodes.push_back({corner, whole.position[corner]});
      hold_spring(held.springs[k]);
    }
    found.triangles.push_back(held);
  }
  return assemble(std::move(found));
}

CrackNeighbourhood hex_crack_neighbourhood(const LatticeGeometry& g, std::span<const std::uint64_t> broken) {
  return hex_crack_neighbourhood(HexPlate(g, {}), broken);
}

CrackNeighbourhood hex_crack_neighbourhood(const HexPlate& plate, std::span<const std::uint64_t> broken) {
  const LatticeGeometry& g = plate.geometry();
  const std::vector<std::uint64_t> cut = sorted_distinct(broken);
  Found found;
  // Springs are numbered row by row of their end i, so the broken ones of
  // one row are consecutive in `cut`.
  for (std::size_t begin = 0; begin < cut.size();) {
    const int row = plate.row_of_spring(cut[begin]);
    std::size_t end = begin + 1;
    while (end < cut.size() && cut[end] < plate.row_spring_begin(row + 1)) ++end;
    // A spring with end i in `row` borders triangles between rows row - 1
    // and row + 1, whose edges have their end i in rows row - 1 to row + 1.
    // Built up to row + 2 (or the top), those rows have their up-links, so
    // their springs are numbered as in the whole.
    const int first_row = std::max(0, row - 1), end_row = std::min(g.rows, row + 3);
    const HexLattice rows = plate.rows(first_row, end_row);
    const std::uint64_t node0 = plate.row_node_begin(first_row), spring0 = plate.row_spring_begin(first_row),
                        triangle0 = plate.row_triangle_begin(first_row);
    std::vector<std::uint8_t> is_cut(rows.spring_count(), 0);
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint64_t local = cut[k] - spring0;
      if (local >= rows.spring_count()) throw std::logic_error("hex crack neighbourhood: spring outside its rows");
      is_cut[local] = 1;
      found.springs.push_back({cut[k], node0 + rows.spring_i[local], node0 + rows.spring_j[local]});
    }
    for (std::size_t t = 0; t < rows.triangle_count(); ++t) {
      const SpringId* edges = &rows.triangle_springs[3 * t];
      if (!is_cut[edges[0]] && !is_cut[edges[1]] && !is_cut[edges[2]]) continue;
      HeldTriangle held;
      held.id = triangle0 + t;
      for (std::size_t k = 0; k < 3; ++k) {
        const NodeId corner = rows.triangle_nodes[3 * t + k];
        held.nodes[k] = node0 + corner;
        held.springs[k] = spring0 + edges[k];
        found.nodes.push_back({node0 + corner, rows.position[corner]});
        found.springs.push_back({spring0 + edges[k], node0 + rows.spring_i[edges[k]], node0 + rows.spring_j[edges[k]]});
      }
      found.triangles.push_back(held);
    }
    for (std::size_t k = begin; k < end; ++k) {
      const std::uint64_t local = cut[k] - spring0;
      for (const NodeId n : {rows.spring_i[local], rows.spring_j[local]})
        found.nodes.push_back({node0 + n, rows.position[n]});
    }
    begin = end;
  }
  return assemble(std::move(found));
}

}  // namespace latdem
