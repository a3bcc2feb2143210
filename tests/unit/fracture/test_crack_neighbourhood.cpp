// The crack neighbourhood (crack_neighbourhood.hpp): the broken springs, the
// triangles they border and those triangles' edges and corners, renumbered
// in the whole lattice's order. Built from the hex lattice's closed form a
// few rows at a time, it is the same arrays as cut out of the whole lattice;
// the crack tracker fed it and the breaks renumbered finds the same cracks,
// tips, forks and merges as on the whole lattice, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "latdem/fracture/crack_neighbourhood.hpp"
#include "latdem/fracture/crack_tracker.hpp"
#include "latdem/lattice/hex_lattice.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "latdem/lattice/triangulation.hpp"
#include "support/crack_paths.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kSpacing = 0.01;                                // L, m
constexpr double kRowPitch = 0.86602540378443864676 * kSpacing;  // sqrt(3)/2 L

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_point(Vec2 a, Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}

std::vector<std::uint64_t> whole_ids(const std::vector<SpringId>& springs) {
  return {springs.begin(), springs.end()};
}
std::vector<std::uint64_t> springs_of(const std::vector<SpringBreak>& breaks) {
  std::vector<std::uint64_t> springs;
  for (const SpringBreak& b : breaks) springs.push_back(b.spring);
  return springs;
}

using test::springs_along;

/// The springs of a node, in order of angle: broken so, each one extends the
/// crack round it and the last closes the loop.
std::vector<SpringId> spokes(const HexLattice& l, NodeId centre) {
  std::vector<SpringId> found;
  for (SpringId s = 0; s < l.spring_count(); ++s)
    if (l.spring_i[s] == centre || l.spring_j[s] == centre) found.push_back(s);
  const Vec2 c = l.position[centre];
  const auto angle = [&](SpringId s) {
    const Vec2 d = l.position[l.spring_i[s] == centre ? l.spring_j[s] : l.spring_i[s]] - c;
    return std::atan2(d.y, d.x);
  };
  std::sort(found.begin(), found.end(), [&](SpringId p, SpringId q) { return angle(p) < angle(q); });
  return found;
}

SpringId spring_between(const HexLattice& l, NodeId a, NodeId b) {
  for (SpringId s = 0; s < l.spring_count(); ++s)
    if ((l.spring_i[s] == a && l.spring_j[s] == b) || (l.spring_i[s] == b && l.spring_j[s] == a)) return s;
  throw std::logic_error("no spring between the nodes");
}

/// Breaks one after another, dt apart.
struct BreakLog {
  double time = 1e-3, dt = 1e-6;
  std::vector<SpringBreak> breaks;
  void next(SpringId s) {
    breaks.push_back({time, s, 1.0 + time, 2.0 * time});
    time += dt;
  }
  void next(const std::vector<SpringId>& springs) {
    for (const SpringId s : springs) next(s);
  }
};

/// In one run on a plate of 20 spacings and `rows` rows: a crack from inside
/// along a row to the right edge; a row crack from the left edge that forks
/// into the two other lattice directions; a crack inclined off the lattice's
/// directions to the top edge; two row cracks that meet and merge; a loop
/// round a node; lone free edges at the corners, the bottom and the left.
std::vector<SpringBreak> every_kind_of_crack(const HexLattice& l) {
  const double H = l.geometry.length;
  const int rows = l.geometry.rows;
  BreakLog log;
  // To the right edge, between rows 1 and 2.
  log.next(springs_along(l, {12.9 * kSpacing, 1.5 * kRowPitch}, {H + kSpacing, 1.5 * kRowPitch}));
  // The fork: the row crack between rows 8 and 9 ends in the up triangle
  // whose apex is at x = 10.5 L; its arms leave at +-60 degrees, breaking
  // in turn.
  const double y_fork = 8.5 * kRowPitch;
  const Vec2 fork{10.5 * kSpacing, y_fork};
  log.next(springs_along(l, {-kSpacing, y_fork}, fork));
  const auto up = springs_along(l, fork, fork + 3.0 * kSpacing * Vec2{0.5, 0.8660254037844386});
  const auto down = springs_along(l, fork, fork + 3.0 * kSpacing * Vec2{0.5, -0.8660254037844386});
  for (std::size_t k = 0; k < std::min(up.size(), down.size()); ++k) {
    log.next(up[k]);
    log.next(down[k]);
  }
  // At 35 degrees from (2.1 L, 10.3 pitch) out through the top edge.
  const Vec2 from{2.1 * kSpacing, 10.3 * kRowPitch};
  const double rise = (rows - 1 + 0.6 - 10.3) * kRowPitch;
  log.next(springs_along(l, from, from + Vec2{rise / std::tan(35.0 * std::numbers::pi / 180.0), rise}));
  // Two cracks between rows 4 and 5, each from inside both ways, meeting
  // at the row's 11th spring.
  const auto row = springs_along(l, {-kSpacing, 4.5 * kRowPitch}, {H + kSpacing, 4.5 * kRowPitch});
  log.next(row[6]);
  log.next(row[16]);
  for (std::size_t k = 1; k <= 4; ++k) {
    log.next(row[6 + k]);
    log.next(row[16 - k]);
    if (k <= 2) log.next(row[6 - k]);
  }
  log.next(row[11]);
  // Round the node at x = 16.5 L of row 11.
  log.next(spokes(l, l.row_start[11] + 16));
  // Lone free edges: the bottom-left and top-right corners, the bottom, the
  // left between rows 12 and 13, the top-left corner's up-link.
  const NodeId last = static_cast<NodeId>(l.node_count() - 1), top = l.row_start[static_cast<std::size_t>(rows - 1)];
  log.next(spring_between(l, 0, 1));
  log.next(spring_between(l, last - 1, last));
  log.next(spring_between(l, 10, 11));
  log.next(spring_between(l, l.row_start[12], l.row_start[13]));
  log.next(spring_between(l, top, top + 1));
  return log.breaks;
}

/// A few hundred distinct springs broken in a seeded random order, some at
/// one time, the times never decreasing.
std::vector<SpringBreak> random_breaks(std::size_t springs, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  std::vector<SpringId> order(springs);
  std::iota(order.begin(), order.end(), SpringId{0});
  std::shuffle(order.begin(), order.end(), gen);
  std::vector<SpringBreak> breaks;
  double time = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    time += static_cast<double>(gen() % 4) * 0.7e-7;
    breaks.push_back({time, order[k], 0.5, 0.25});
  }
  return breaks;
}

void expect_same_neighbourhood(const CrackNeighbourhood& a, const CrackNeighbourhood& b) {
  EXPECT_EQ(a.spring_ids, b.spring_ids);
  EXPECT_EQ(a.triangle_ids, b.triangle_ids);
  EXPECT_EQ(a.node_ids, b.node_ids);
  const Triangulation &p = a.lattice, &q = b.lattice;
  ASSERT_EQ(p.position.size(), q.position.size());
  for (std::size_t k = 0; k < p.position.size(); ++k) EXPECT_TRUE(same_point(p.position[k], q.position[k])) << k;
  EXPECT_EQ(p.spring_i, q.spring_i);
  EXPECT_EQ(p.spring_j, q.spring_j);
  EXPECT_EQ(p.spring_triangles, q.spring_triangles);
  EXPECT_EQ(p.triangle_nodes, q.triangle_nodes);
  EXPECT_EQ(p.triangle_springs, q.triangle_springs);
}

void expect_same_crack(const Crack& a, const Crack& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.merged_into, b.merged_into);
  EXPECT_EQ(a.initial, b.initial);
  EXPECT_PRED2(same_bits, a.first_break_time, b.first_break_time);
  EXPECT_PRED2(same_bits, a.last_break_time, b.last_break_time);
  EXPECT_EQ(a.springs, b.springs);
  EXPECT_EQ(a.breaks, b.breaks);
  EXPECT_EQ(a.tips, b.tips);
  EXPECT_EQ(a.boundary_ends, b.boundary_ends);
  EXPECT_PRED2(same_bits, a.length, b.length);
  EXPECT_PRED2(same_bits, a.grown_length, b.grown_length);
  EXPECT_TRUE(same_point(a.extent_min, b.extent_min));
  EXPECT_TRUE(same_point(a.extent_max, b.extent_max));
  EXPECT_PRED2(same_bits, a.peak_speed, b.peak_speed);
  EXPECT_PRED2(same_bits, a.peak_growth_rate, b.peak_growth_rate);
}

void expect_same_sample(const TipSample& a, const TipSample& b) {
  EXPECT_EQ(a.crack, b.crack);
  EXPECT_PRED2(same_bits, a.time, b.time);
  EXPECT_TRUE(same_point(a.position, b.position));
  EXPECT_PRED2(same_bits, a.length, b.length);
  EXPECT_PRED2(same_bits, a.grown_length, b.grown_length);
  EXPECT_EQ(a.tip, b.tip);
  EXPECT_PRED2(same_bits, a.speed, b.speed);
}

/// Everything the tracker on the neighbourhood reports against the tracker
/// on the whole lattice: the same bits, its springs and triangles named by
/// the whole's ids through the neighbourhood.
void expect_same_cracks(const CrackTracker& whole, const CrackTracker& part, const CrackNeighbourhood& n,
                        const std::vector<std::uint64_t>& broken) {
  const auto spring = [&](SpringId s) { return n.spring_ids.at(s); };
  const auto triangle = [&](TriangleId t) { return n.triangle_ids.at(t); };

  ASSERT_EQ(whole.cracks().size(), part.cracks().size());
  EXPECT_EQ(whole.active_crack_count(), part.active_crack_count());
  for (std::size_t k = 0; k < whole.cracks().size(); ++k) {
    SCOPED_TRACE("crack " + std::to_string(k));
    expect_same_crack(whole.cracks()[k], part.cracks()[k]);
    const auto id = static_cast<CrackId>(k);
    const auto history_a = whole.tip_history(id), history_b = part.tip_history(id);
    ASSERT_EQ(history_a.size(), history_b.size());
    for (std::size_t i = 0; i < history_a.size(); ++i) expect_same_sample(history_a[i], history_b[i]);
    if (!whole.cracks()[k].active()) continue;
    const auto tips_a = whole.tips(id), tips_b = part.tips(id);
    ASSERT_EQ(tips_a.size(), tips_b.size());
    for (std::size_t i = 0; i < tips_a.size(); ++i) {
      EXPECT_EQ(tips_a[i].triangle, triangle(tips_b[i].triangle));
      EXPECT_EQ(tips_a[i].spring, spring(tips_b[i].spring));
      EXPECT_TRUE(same_point(tips_a[i].position, tips_b[i].position));
    }
  }

  ASSERT_EQ(whole.samples().size(), part.samples().size());
  for (std::size_t k = 0; k < whole.samples().size(); ++k) {
    SCOPED_TRACE("sample " + std::to_string(k));
    expect_same_sample(whole.samples()[k], part.samples()[k]);
  }

  ASSERT_EQ(whole.tip_tracks().size(), part.tip_tracks().size());
  for (std::size_t k = 0; k < whole.tip_tracks().size(); ++k) {
    SCOPED_TRACE("tip " + std::to_string(k));
    const TipTrack &a = whole.tip_tracks()[k], &b = part.tip_tracks()[k];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.crack, b.crack);
    EXPECT_EQ(a.branched_from, b.branched_from);
    EXPECT_EQ(a.initial, b.initial);
    EXPECT_EQ(a.death, b.death);
    EXPECT_PRED2(same_bits, a.birth_time, b.birth_time);
    EXPECT_PRED2(same_bits, a.death_time, b.death_time);
    EXPECT_TRUE(same_point(a.birth_position, b.birth_position));
    EXPECT_TRUE(same_point(a.position, b.position));
    EXPECT_EQ(a.triangle, triangle(b.triangle));
    EXPECT_EQ(a.spring, spring(b.spring));
    EXPECT_EQ(a.advances, b.advances);
    EXPECT_PRED2(same_bits, a.travelled, b.travelled);
    EXPECT_PRED2(same_bits, a.speed, b.speed);
    EXPECT_PRED2(same_bits, a.peak_speed, b.peak_speed);
    const auto id = static_cast<TipId>(k);
    EXPECT_EQ(whole.crack_of_tip(id), part.crack_of_tip(id));
    const auto points_a = whole.tip_track_history(id), points_b = part.tip_track_history(id);
    ASSERT_EQ(points_a.size(), points_b.size());
    for (std::size_t i = 0; i < points_a.size(); ++i) {
      EXPECT_PRED2(same_bits, points_a[i].time, points_b[i].time);
      EXPECT_TRUE(same_point(points_a[i].position, points_b[i].position));
      EXPECT_PRED2(same_bits, points_a[i].travelled, points_b[i].travelled);
    }
  }

  ASSERT_EQ(whole.branches().size(), part.branches().size());
  for (std::size_t k = 0; k < whole.branches().size(); ++k) {
    const BranchEvent &a = whole.branches()[k], &b = part.branches()[k];
    EXPECT_PRED2(same_bits, a.time, b.time);
    EXPECT_EQ(a.crack, b.crack);
    EXPECT_EQ(a.triangle, triangle(b.triangle));
    EXPECT_TRUE(same_point(a.position, b.position));
    EXPECT_EQ(a.tip, b.tip);
    EXPECT_EQ(a.from, b.from);
  }
  ASSERT_EQ(whole.merges().size(), part.merges().size());
  for (std::size_t k = 0; k < whole.merges().size(); ++k) {
    const MergeEvent &a = whole.merges()[k], &b = part.merges()[k];
    EXPECT_PRED2(same_bits, a.time, b.time);
    EXPECT_EQ(a.kept, b.kept);
    EXPECT_EQ(a.absorbed, b.absorbed);
    EXPECT_EQ(a.spring, spring(b.spring));
    EXPECT_TRUE(same_point(a.position, b.position));
  }

  // The state of every broken spring and every triangle held.
  for (const std::uint64_t s : broken) {
    const SpringId c = n.compact_spring(s);
    EXPECT_EQ(whole.broken(static_cast<SpringId>(s)), part.broken(c)) << s;
    EXPECT_EQ(whole.crack_of(static_cast<SpringId>(s)), part.crack_of(c)) << s;
    EXPECT_TRUE(same_point(whole.midpoint(static_cast<SpringId>(s)), part.midpoint(c))) << s;
  }
  for (TriangleId t = 0; t < n.triangle_ids.size(); ++t) {
    const auto w = static_cast<TriangleId>(triangle(t));
    EXPECT_EQ(whole.broken_edges(w), part.broken_edges(t)) << w;
    EXPECT_EQ(whole.tip_in(w), part.tip_in(t)) << w;
    EXPECT_TRUE(same_point(whole.centroid(w), part.centroid(t))) << w;
  }
}

/// The tracker on the whole lattice, and on the neighbourhood of the breaks
/// fed them renumbered, compared.
template <class Lattice>
CrackTracker expect_tracker_sees_the_same(const Lattice& l, const CrackNeighbourhood& n,
                                          const std::vector<SpringBreak>& breaks) {
  CrackTracker whole = track_cracks(l, breaks, {});
  const CrackTracker part = track_cracks(n.lattice, n.compact_breaks(breaks), {});
  expect_same_cracks(whole, part, n, springs_of(breaks));
  return whole;
}

HexLattice plate(int rows) {
  return test::small_lattice(20, rows, kSpacing);
}

}  // namespace

TEST(CrackNeighbourhood, OfOneSpringIsItsTrianglesTheirEdgesAndCorners) {
  const HexLattice l = plate(15);
  for (SpringId s = 0; s < l.spring_count(); ++s) {
    const std::vector<std::uint64_t> broken{s};
    const CrackNeighbourhood n = crack_neighbourhood(l, broken);
    // Inside, two triangles round a rhombus: its 4 sides and diagonal, its 4
    // corners; on a free edge, one triangle.
    const bool inside = l.spring_triangles[s] == 2;
    EXPECT_EQ(n.triangle_ids.size(), inside ? 2u : 1u) << s;
    EXPECT_EQ(n.spring_ids.size(), inside ? 5u : 3u) << s;
    EXPECT_EQ(n.node_ids.size(), inside ? 4u : 3u) << s;
    EXPECT_EQ(n.lattice.spring_triangles[n.compact_spring(s)], l.spring_triangles[s]) << s;
    EXPECT_EQ(l.spring_i[s], n.node_ids[n.lattice.spring_i[n.compact_spring(s)]]);
    EXPECT_EQ(l.spring_j[s], n.node_ids[n.lattice.spring_j[n.compact_spring(s)]]);
  }
}

TEST(CrackNeighbourhood, HoldsTheWholeLatticesIdsAscendingAndItsPositionsAndConnectivityBitForBit) {
  const HexLattice l = plate(15);
  std::vector<std::uint64_t> broken{700, 3, 3, 250, 41, 700, 0, 523};
  const CrackNeighbourhood n = crack_neighbourhood(l, broken);
  EXPECT_TRUE(std::is_sorted(n.spring_ids.begin(), n.spring_ids.end()));
  EXPECT_TRUE(std::adjacent_find(n.spring_ids.begin(), n.spring_ids.end()) == n.spring_ids.end());
  EXPECT_TRUE(std::is_sorted(n.triangle_ids.begin(), n.triangle_ids.end()));
  EXPECT_TRUE(std::adjacent_find(n.triangle_ids.begin(), n.triangle_ids.end()) == n.triangle_ids.end());
  EXPECT_TRUE(std::is_sorted(n.node_ids.begin(), n.node_ids.end()));
  EXPECT_TRUE(std::adjacent_find(n.node_ids.begin(), n.node_ids.end()) == n.node_ids.end());
  for (std::size_t k = 0; k < n.node_ids.size(); ++k)
    EXPECT_TRUE(same_point(n.lattice.position[k], l.position[n.node_ids[k]])) << k;
  for (std::size_t k = 0; k < n.spring_ids.size(); ++k) {
    EXPECT_EQ(n.node_ids[n.lattice.spring_i[k]], l.spring_i[n.spring_ids[k]]);
    EXPECT_EQ(n.node_ids[n.lattice.spring_j[k]], l.spring_j[n.spring_ids[k]]);
  }
  for (std::size_t t = 0; t < n.triangle_ids.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(n.node_ids[n.lattice.triangle_nodes[3 * t + k]], l.triangle_nodes[3 * n.triangle_ids[t] + k]);
      EXPECT_EQ(n.spring_ids[n.lattice.triangle_springs[3 * t + k]], l.triangle_springs[3 * n.triangle_ids[t] + k]);
    }
  }
  for (const std::uint64_t s : broken)
    EXPECT_EQ(n.lattice.spring_triangles[n.compact_spring(s)], l.spring_triangles[s]);
}

TEST(CrackNeighbourhood, OfTheHexLatticeFromItsRowsIsTheOneCutFromTheWholeLatticeForEachSpringAlone) {
  for (const int rows : {15, 16}) {
    const HexLattice l = plate(rows);
    for (std::uint64_t s = 0; s < l.spring_count(); ++s) {
      SCOPED_TRACE("rows " + std::to_string(rows) + ", spring " + std::to_string(s));
      const std::vector<std::uint64_t> broken{s};
      expect_same_neighbourhood(hex_crack_neighbourhood(l.geometry, broken), crack_neighbourhood(l, broken));
    }
  }
}

TEST(CrackNeighbourhood, OfTheHexLatticeFromItsRowsIsTheOneCutFromTheWholeLatticeForEveryFreeEdgeAndSomeInside) {
  for (const int rows : {15, 16}) {
    SCOPED_TRACE("rows " + std::to_string(rows));
    const HexLattice l = plate(rows);
    // Every free edge (the bottom, the top, the two sides, the corners), a
    // third of the others, some twice, in no order.
    std::vector<std::uint64_t> broken;
    for (std::uint64_t s = 0; s < l.spring_count(); ++s)
      if (l.spring_triangles[s] == 1 || s % 3 == 0) broken.push_back(s);
    broken.insert(broken.end(), broken.begin(), broken.begin() + 40);
    std::shuffle(broken.begin(), broken.end(), std::mt19937_64(11));
    const CrackNeighbourhood n = hex_crack_neighbourhood(l.geometry, broken);
    expect_same_neighbourhood(n, crack_neighbourhood(l, broken));
    for (std::size_t k = 0; k < n.node_ids.size(); ++k)
      EXPECT_TRUE(same_point(n.lattice.position[k], l.position[n.node_ids[k]])) << k;
  }
}

TEST(CrackNeighbourhood, OfNoBrokenSpringIsEmptyAndTheTrackerFindsNoCrack) {
  const HexLattice l = plate(15);
  const CrackNeighbourhood n = hex_crack_neighbourhood(l.geometry, {});
  expect_same_neighbourhood(n, crack_neighbourhood(l, {}));
  EXPECT_TRUE(n.spring_ids.empty());
  EXPECT_TRUE(n.triangle_ids.empty());
  EXPECT_TRUE(CrackTracker(n.lattice, {}).cracks().empty());
}

TEST(CrackNeighbourhood, GivesTheTrackerTheWholeLatticesCracksTipsForksAndMergesBitForBit) {
  for (const int rows : {15, 16}) {
    SCOPED_TRACE("rows " + std::to_string(rows));
    const HexLattice l = plate(rows);
    const std::vector<SpringBreak> breaks = every_kind_of_crack(l);
    std::vector<std::uint64_t> broken = springs_of(breaks);
    std::sort(broken.begin(), broken.end());
    ASSERT_TRUE(std::adjacent_find(broken.begin(), broken.end()) == broken.end()) << "each spring breaks once";

    const CrackNeighbourhood n = hex_crack_neighbourhood(l.geometry, springs_of(breaks));
    const CrackTracker whole = expect_tracker_sees_the_same(l, n, breaks);
    // The run holds what it says: a fork, a merge, tips that reached the
    // boundary and tips that ran into their own crack.
    EXPECT_EQ(whole.branches().size(), 1u);
    EXPECT_EQ(whole.merges().size(), 1u);
    const auto died = [&](TipDeath why) {
      return std::count_if(whole.tip_tracks().begin(), whole.tip_tracks().end(),
                           [&](const TipTrack& tip) { return tip.death == why; });
    };
    EXPECT_GE(died(TipDeath::boundary), 2);
    EXPECT_EQ(died(TipDeath::merged), 2);
    EXPECT_EQ(died(TipDeath::other), 2) << "the loop round the node";
    EXPECT_GE(whole.cracks().size(), 10u);
    EXPECT_TRUE(std::any_of(whole.samples().begin(), whole.samples().end(), [](const TipSample& sample) {
      return !std::isnan(sample.speed);
    })) << "speeds over full windows";
  }
}

TEST(CrackNeighbourhood, GivesTheTrackerTheWholeLatticesResultsForAFewHundredRandomBreaks) {
  for (const int rows : {15, 16}) {
    SCOPED_TRACE("rows " + std::to_string(rows));
    const HexLattice l = plate(rows);
    const std::vector<SpringBreak> breaks =
        random_breaks(l.spring_count(), 300, 20240611u + static_cast<std::uint64_t>(rows));
    const CrackNeighbourhood n = hex_crack_neighbourhood(l.geometry, springs_of(breaks));
    const CrackTracker whole = expect_tracker_sees_the_same(l, n, breaks);
    EXPECT_FALSE(whole.merges().empty());
    EXPECT_FALSE(whole.branches().empty());
  }
}

TEST(CrackNeighbourhood, GivesTheTrackerTheWholeResultsOnARandomLatticeToo) {
  const Triangulation t = build_random_lattice({0.2, 0.13, kSpacing, 7});
  const std::vector<SpringBreak> breaks = random_breaks(t.spring_count(), 400, 5);
  const CrackNeighbourhood n = crack_neighbourhood(t, springs_of(breaks));
  const CrackTracker whole = expect_tracker_sees_the_same(t, n, breaks);
  EXPECT_FALSE(whole.merges().empty());
  EXPECT_FALSE(whole.branches().empty());
}

TEST(CrackNeighbourhood, GivesTheTrackerTheWholeResultsForACrackPresentAtTheStart) {
  const HexLattice l = plate(15);
  const double y = 6.5 * kRowPitch;
  // A slit listed in spring order, grown at both ends, and a crack elsewhere.
  std::vector<SpringId> slit = springs_along(l, {5.1 * kSpacing, y}, {9.1 * kSpacing, y});
  std::sort(slit.begin(), slit.end());
  BreakLog log;
  log.next(springs_along(l, {9.1 * kSpacing, y}, {13.1 * kSpacing, y}));
  std::vector<SpringId> left = springs_along(l, {2.1 * kSpacing, y}, {5.1 * kSpacing, y});
  std::reverse(left.begin(), left.end());
  log.next(left);
  log.next(springs_along(l, {14.1 * kSpacing, 11.5 * kRowPitch}, {18.1 * kSpacing, 11.5 * kRowPitch}));

  std::vector<std::uint64_t> broken = whole_ids(slit);
  for (const std::uint64_t s : springs_of(log.breaks)) broken.push_back(s);
  const CrackNeighbourhood n = hex_crack_neighbourhood(l.geometry, broken);
  std::vector<SpringId> compact_slit;
  for (const SpringId s : slit) compact_slit.push_back(n.compact_spring(s));

  const CrackTracker whole = track_cracks(l, log.breaks, slit);
  const CrackTracker part = track_cracks(n.lattice, n.compact_breaks(log.breaks), compact_slit);
  expect_same_cracks(whole, part, n, broken);
  ASSERT_EQ(whole.cracks().size(), 2u);
  EXPECT_TRUE(whole.crack(0).initial);
}

TEST(CrackNeighbourhood, RefusesASpringItDoesNotHold) {
  const HexLattice l = plate(15);
  const std::vector<std::uint64_t> broken{100};
  const CrackNeighbourhood n = hex_crack_neighbourhood(l.geometry, broken);
  EXPECT_NO_THROW((void)n.compact_spring(100));
  EXPECT_THROW((void)n.compact_spring(600), std::invalid_argument);
  EXPECT_THROW((void)n.compact_spring(l.spring_count()), std::invalid_argument);
  const std::vector<SpringBreak> breaks{{1e-3, 100}, {2e-3, 600}};
  EXPECT_THROW((void)n.compact_breaks(breaks), std::invalid_argument);
  // Nor is a spring beyond the lattice's a neighbourhood's.
  const std::vector<std::uint64_t> beyond{l.spring_count()};
  EXPECT_THROW((void)hex_crack_neighbourhood(l.geometry, beyond), std::invalid_argument);
  EXPECT_THROW((void)crack_neighbourhood(l, beyond), std::invalid_argument);
}
