// The crack tracker (crack_tracker.hpp) on hand-made sets of breaks: the
// springs a straight line crosses, in the order it crosses them, broken one
// by one. A crack is the broken springs joined through shared triangles; its
// length runs through their midpoints, so a straight crack along a lattice
// row measures its geometric length; its tips are the triangles with one
// broken edge; a fork is a triangle whose third edge breaks and opens a new
// tip; cracks that meet merge into the lower id.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <utility>
#include <vector>

#include "latdem/fracture/crack_tracker.hpp"
#include "latdem/lattice/lattice_defects.hpp"
#include "latdem/lattice/triangulation.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kSpacing = 0.01;                                // L, m
constexpr double kRowPitch = 0.86602540378443864676 * kSpacing;  // sqrt(3)/2 L

/// The springs the segment from a to b crosses, in the order it crosses them.
template <class Lattice>
std::vector<SpringId> springs_along(const Lattice& l, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  std::vector<std::pair<double, SpringId>> hits;
  for (SpringId s = 0; s < l.spring_i.size(); ++s) {
    const Vec2 p = l.position[l.spring_i[s]], e = l.position[l.spring_j[s]] - p;
    const double den = cross(d, e);
    if (den == 0.0) continue;
    const double t = cross(p - a, e) / den, u = cross(p - a, d) / den;
    if (t > 0.0 && t < 1.0 && u > 0.0 && u < 1.0) hits.push_back({t, s});
  }
  std::sort(hits.begin(), hits.end());
  std::vector<SpringId> springs;
  for (const auto& [t, s] : hits) springs.push_back(s);
  return springs;
}

/// The springs broken one after another at t0, t0 + dt, ...
std::vector<SpringBreak> breaks_at(const std::vector<SpringId>& springs, double t0, double dt) {
  std::vector<SpringBreak> breaks;
  for (std::size_t k = 0; k < springs.size(); ++k) breaks.push_back({t0 + static_cast<double>(k) * dt, springs[k]});
  return breaks;
}

/// The triangle whose edges include all of `springs`.
template <class Lattice>
TriangleId triangle_with_edges(const Lattice& l, std::initializer_list<SpringId> springs) {
  for (TriangleId t = 0; t < l.triangle_count(); ++t) {
    const auto first = l.triangle_springs.begin() + 3 * t;
    if (std::all_of(springs.begin(), springs.end(),
                    [&](SpringId s) { return std::find(first, first + 3, s) != first + 3; }))
      return t;
  }
  throw std::logic_error("no such triangle");
}

/// A rectangle of nx x ny squares of side a, each cut along its rising
/// diagonal: a triangulation that is not the hex lattice.
Triangulation square_grid(int nx, int ny, double a) {
  std::vector<Vec2> position;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) position.push_back({i * a, j * a});
  const auto node = [&](int i, int j) { return static_cast<NodeId>(j * (nx + 1) + i); };
  std::vector<NodeId> triangles;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      triangles.insert(triangles.end(), {node(i, j), node(i + 1, j), node(i + 1, j + 1)});
      triangles.insert(triangles.end(), {node(i, j), node(i + 1, j + 1), node(i, j + 1)});
    }
  }
  return triangulation_from_triangles(std::move(position), std::move(triangles));
}

}  // namespace

TEST(CrackTracker, ARowCrackFromTheEdgeIsOneCrackWithOneTipAndItsGeometricLength) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  // Between rows 4 and 5, from the left edge: the line cuts the row's
  // inclined springs, whose midpoints lie on it L/2 apart, the first on the
  // free edge at x = L/4.
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  ASSERT_EQ(row.size(), 80u);
  const std::vector<SpringId> cut(row.begin(), row.begin() + 40);
  const double dt = 1e-6;
  const CrackTracker tracker = track_cracks(crack_lattice_of(l), breaks_at(cut, 1e-3, dt), {});

  ASSERT_EQ(tracker.cracks().size(), 1u);
  const Crack& crack = tracker.crack(0);
  EXPECT_TRUE(crack.active());
  EXPECT_FALSE(crack.initial);
  EXPECT_EQ(crack.springs, 40u);
  EXPECT_EQ(crack.breaks, 40u);
  EXPECT_EQ(crack.tips, 1u);
  EXPECT_EQ(crack.boundary_ends, 1u);
  EXPECT_DOUBLE_EQ(crack.first_break_time, 1e-3);
  EXPECT_DOUBLE_EQ(crack.last_break_time, 1e-3 + 39 * dt);

  const auto tips = tracker.tips(0);
  ASSERT_EQ(tips.size(), 1u);
  EXPECT_EQ(tips[0].spring, cut.back());
  const double tip_x = 0.25 * kSpacing + 39 * 0.5 * kSpacing;
  EXPECT_NEAR(tips[0].position.x, tip_x, 1e-12);
  EXPECT_NEAR(tips[0].position.y, y, 1e-12);
  // 40 springs, 39 segments of L/2 between their midpoints: from the free
  // edge to the tip exactly, and within a spacing of the plate's edge x = 0
  // (the triangles' centroids would zigzag 2/sqrt(3) = 1.155 times longer).
  EXPECT_NEAR(crack.length, 39 * 0.5 * kSpacing, 1e-12);
  EXPECT_NEAR(crack.length, tip_x - 0.25 * kSpacing, 1e-12);
  EXPECT_NEAR(crack.length, tip_x, kSpacing);
  EXPECT_NEAR(crack.extent_min.x, 0.25 * kSpacing, 1e-12);
  EXPECT_NEAR(crack.extent_max.x, tip_x, 1e-12);
  EXPECT_NEAR(crack.extent_min.y, y, 1e-12);
  EXPECT_NEAR(crack.extent_max.y, y, 1e-12);
  EXPECT_TRUE(tracker.branches().empty());
  EXPECT_TRUE(tracker.merges().empty());
}

TEST(CrackTracker, ARowCrackBrokenAtConstantIntervalsRunsAtTheImposedSpeed) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  const double dt = 2.5e-6;                    // one spring, L/2, every 2.5 us:
  const double imposed = 0.5 * kSpacing / dt;  // 2000 m/s
  const std::vector<SpringId> cut(row.begin(), row.begin() + 60);
  const CrackTracker tracker = track_cracks(crack_lattice_of(l), breaks_at(cut, 0.0, dt), {});

  const auto history = tracker.tip_history(0);
  ASSERT_EQ(history.size(), 60u);
  const std::size_t window = CrackTrackerOptions{}.speed_window;
  for (std::size_t k = 0; k < history.size(); ++k) {
    EXPECT_NEAR(history[k].length, static_cast<double>(k) * 0.5 * kSpacing, 1e-12) << k;
    EXPECT_NEAR(history[k].position.x, 0.25 * kSpacing + static_cast<double>(k) * 0.5 * kSpacing, 1e-12) << k;
    if (k + 1 < window) {
      EXPECT_TRUE(std::isnan(history[k].speed)) << "no speed before the window is full, break " << k;
    } else {
      EXPECT_NEAR(history[k].speed, imposed, 0.01 * imposed) << k;
    }
  }
  EXPECT_NEAR(tracker.crack(0).peak_speed, imposed, 0.01 * imposed);
}

TEST(CrackTracker, TheWindowedSpeedSmoothsBreaksQuantisedToTimeSteps) {
  // The same 2000 m/s crack, its breaks at the first 1 us step after they
  // are due: break-to-break speeds of 1667 and 2500 m/s; the fit over the
  // window stays within 2 %.
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  const double step = 1e-6, imposed = 2000.0;
  std::vector<SpringBreak> breaks;
  for (std::size_t k = 0; k < 70; ++k) {
    const double due = static_cast<double>(k) * 0.5 * kSpacing / imposed;
    breaks.push_back({std::ceil(due / step - 1e-9) * step, row[k]});
  }
  const CrackTracker tracker = track_cracks(crack_lattice_of(l), breaks, {});
  const auto history = tracker.tip_history(0);
  double raw_low = imposed, raw_high = imposed;
  for (std::size_t k = 1; k < history.size(); ++k) {
    const double raw = (history[k].length - history[k - 1].length) / (history[k].time - history[k - 1].time);
    raw_low = std::min(raw_low, raw);
    raw_high = std::max(raw_high, raw);
    if (!std::isnan(history[k].speed)) EXPECT_NEAR(history[k].speed, imposed, 0.02 * imposed) << k;
  }
  EXPECT_LT(raw_low, 0.85 * imposed);
  EXPECT_GT(raw_high, 1.2 * imposed);
  EXPECT_NEAR(tracker.crack(0).peak_speed, imposed, 0.02 * imposed);
}

TEST(CrackTracker, ACrackAcrossThePlateHasNoTipAndTwoBoundaryEnds) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  const CrackTracker tracker = track_cracks(crack_lattice_of(l), breaks_at(row, 0.0, 1e-6), {});
  const Crack& crack = tracker.crack(0);
  EXPECT_EQ(crack.tips, 0u);
  EXPECT_TRUE(tracker.tips(0).empty());
  EXPECT_EQ(crack.boundary_ends, 2u);
  // From the left free edge's midpoint at L/4 to the right one's at H - L/4.
  EXPECT_NEAR(crack.length, l.geometry.length - 0.5 * kSpacing, 1e-12);
}

TEST(CrackTracker, ARowCrackThatForksIntoTheTwoOtherLatticeDirectionsBranchesOnceWhereItForks) {
  const HexLattice l = test::small_lattice(40, 17, kSpacing);
  // The row crack ends in the up triangle of rows 8-9 whose apex is at
  // x = 20.5 L; from its apex's abscissa at mid-row, two arms at +-60 degrees.
  const double y = 8.5 * kRowPitch;
  const Vec2 fork{20.5 * kSpacing, y};
  const auto row = springs_along(l, {-kSpacing, y}, fork);
  const double arm = 5.0 * kSpacing;
  auto up = springs_along(l, fork, fork + arm * Vec2{0.5, 0.8660254037844386});
  auto down = springs_along(l, fork, fork + arm * Vec2{0.5, -0.8660254037844386});
  ASSERT_GE(up.size(), 8u);
  ASSERT_GE(down.size(), 8u);
  up.resize(8);
  down.resize(8);

  const double dt = 1e-6;
  std::vector<SpringBreak> breaks = breaks_at(row, 0.0, dt);
  const double t_arms = static_cast<double>(row.size()) * dt;
  for (std::size_t k = 0; k < up.size(); ++k) {
    breaks.push_back({t_arms + static_cast<double>(2 * k) * dt, up[k]});
    breaks.push_back({t_arms + static_cast<double>(2 * k + 1) * dt, down[k]});
  }
  const double t_fork = t_arms + dt;  // the down arm's first break completes the fork

  CrackTracker tracker(crack_lattice_of(l), {});
  for (const SpringBreak& b : breaks) {
    tracker.add(b);
    ASSERT_EQ(tracker.active_crack_count(), 1u);
    EXPECT_EQ(tracker.crack(0).tips, b.time < t_fork ? 1u : 2u) << "at t = " << b.time;
  }
  ASSERT_EQ(tracker.branches().size(), 1u);
  const BranchEvent& branch = tracker.branches()[0];
  EXPECT_DOUBLE_EQ(branch.time, t_fork);
  EXPECT_EQ(branch.crack, 0u);
  // The fork triangle is the one the row crack entered and both arms left.
  EXPECT_EQ(branch.triangle, triangle_with_edges(l, {row.back(), up.front(), down.front()}));
  EXPECT_EQ(tracker.broken_edges(branch.triangle), 3);
  EXPECT_NEAR(branch.position.x, tracker.centroid(branch.triangle).x, 1e-15);
  EXPECT_NEAR(branch.position.y, tracker.centroid(branch.triangle).y, 1e-15);
  EXPECT_LT(norm(branch.position - fork), 0.5 * kSpacing);

  const auto tips = tracker.tips(0);
  ASSERT_EQ(tips.size(), 2u);
  std::vector<SpringId> tip_springs{tips[0].spring, tips[1].spring};
  std::sort(tip_springs.begin(), tip_springs.end());
  std::vector<SpringId> arm_ends{up.back(), down.back()};
  std::sort(arm_ends.begin(), arm_ends.end());
  EXPECT_EQ(tip_springs, arm_ends);
  EXPECT_TRUE(tracker.merges().empty());
}

TEST(CrackTracker, TwoCracksStartedApartKeepTheirIdsUntilTheyMeetAndMergeIntoTheLowerId) {
  // On a triangulation of squares cut along their diagonals: a line along a
  // row of squares cuts vertical edges and diagonals alternately, their
  // midpoints on it a/2 apart.
  const double a = 0.01;
  const Triangulation grid = square_grid(20, 6, a);
  const double y = 3.5 * a;
  const auto row = springs_along(grid, {-a, y}, {21.0 * a, y});
  ASSERT_EQ(row.size(), 41u);  // 21 verticals, 20 diagonals
  // Crack 0 starts at x = 3a and runs right, crack 1 at x = 12a and runs
  // left; they meet at spring 15 (x = 7.5 a).
  std::vector<SpringBreak> breaks;
  double t = 0.0;
  for (std::size_t k = 0; k < 9; ++k) {
    breaks.push_back({t, row[6 + k]});
    breaks.push_back({t + 0.5e-6, row[24 - k]});
    t += 1e-6;
  }
  const double t_merge = t;
  breaks.push_back({t_merge, row[15]});

  CrackTracker tracker(crack_lattice_of(grid), {});
  tracker.add(std::span(breaks).first(breaks.size() - 1));
  ASSERT_EQ(tracker.active_crack_count(), 2u);
  EXPECT_EQ(tracker.crack_of(row[6]), 0u);
  EXPECT_EQ(tracker.crack_of(row[24]), 1u);
  EXPECT_EQ(tracker.crack(0).tips, 2u);
  EXPECT_EQ(tracker.crack(1).tips, 2u);
  EXPECT_NEAR(tracker.crack(0).length, 8 * 0.5 * a, 1e-12);
  EXPECT_TRUE(tracker.merges().empty());

  tracker.add(breaks.back());
  EXPECT_EQ(tracker.active_crack_count(), 1u);
  ASSERT_EQ(tracker.cracks().size(), 2u);
  ASSERT_EQ(tracker.merges().size(), 1u);
  const MergeEvent& merge = tracker.merges()[0];
  EXPECT_DOUBLE_EQ(merge.time, t_merge);
  EXPECT_EQ(merge.kept, 0u);
  EXPECT_EQ(merge.absorbed, 1u);
  EXPECT_EQ(merge.spring, row[15]);
  EXPECT_NEAR(merge.position.x, 7.5 * a, 1e-12);
  EXPECT_NEAR(merge.position.y, y, 1e-12);
  EXPECT_EQ(tracker.crack(1).merged_into, 0u);
  EXPECT_EQ(tracker.crack_of(row[24]), 0u);

  const Crack& merged = tracker.crack(0);
  EXPECT_EQ(merged.springs, 19u);
  EXPECT_EQ(merged.tips, 2u);
  EXPECT_DOUBLE_EQ(merged.first_break_time, 0.0);
  EXPECT_DOUBLE_EQ(merged.last_break_time, t_merge);
  // From x = 3a to x = 12a along the line: the straight crack's length on
  // this lattice too.
  EXPECT_NEAR(merged.length, 9.0 * a, 1e-12);
  EXPECT_NEAR(merged.extent_min.x, 3.0 * a, 1e-12);
  EXPECT_NEAR(merged.extent_max.x, 12.0 * a, 1e-12);
  // What the merge brought in is length, not growth.
  EXPECT_NEAR(merged.grown_length, 9.0 * a - tracker.crack(1).length, 1e-12);
  EXPECT_TRUE(tracker.branches().empty());
}

TEST(CrackTracker, AnInitiallyBrokenSlitIsACrackAtTimeZeroButNoBreak) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  // The slit as a case's [[defects]] gives it: in spring order, not along it.
  const auto slit = springs_crossing(l, {10.1 * kSpacing, y}, {15.1 * kSpacing, y});
  ASSERT_EQ(slit.size(), 10u);
  CrackTracker tracker(crack_lattice_of(l), slit);

  ASSERT_EQ(tracker.cracks().size(), 1u) << "one crack, not pieces of it merged";
  const Crack crack = tracker.crack(0);
  EXPECT_TRUE(crack.initial);
  EXPECT_DOUBLE_EQ(crack.first_break_time, 0.0);
  EXPECT_EQ(crack.springs, 10u);
  EXPECT_EQ(crack.breaks, 0u);
  EXPECT_EQ(crack.tips, 2u);
  EXPECT_EQ(crack.boundary_ends, 0u);
  EXPECT_NEAR(crack.length, 9 * 0.5 * kSpacing, 1e-12);
  EXPECT_DOUBLE_EQ(crack.grown_length, 0.0);
  EXPECT_TRUE(tracker.samples().empty());
  EXPECT_TRUE(tracker.merges().empty());
  EXPECT_TRUE(tracker.branches().empty());

  // It grows from its right tip; a break away from it is a new crack.
  const double x_end = 15.1 * kSpacing;
  const auto beyond = springs_along(l, {x_end, y}, {x_end + 3.0 * kSpacing, y});
  tracker.add(breaks_at(beyond, 1e-3, 1e-6));
  tracker.add({2e-3, springs_along(l, {30.1 * kSpacing, y}, {30.4 * kSpacing, y}).at(0)});
  ASSERT_EQ(tracker.cracks().size(), 2u);
  const Crack& grown = tracker.crack(0);
  EXPECT_TRUE(grown.initial);
  EXPECT_EQ(grown.breaks, beyond.size());
  EXPECT_EQ(grown.springs, 10u + beyond.size());
  EXPECT_EQ(grown.tips, 2u);
  EXPECT_NEAR(grown.grown_length, static_cast<double>(beyond.size()) * 0.5 * kSpacing, 1e-12);
  EXPECT_NEAR(grown.length, static_cast<double>(9 + beyond.size()) * 0.5 * kSpacing, 1e-12);
  EXPECT_EQ(tracker.tip_history(0).size(), beyond.size());
  EXPECT_FALSE(tracker.crack(1).initial);
  EXPECT_EQ(tracker.crack(1).tips, 2u);
  EXPECT_DOUBLE_EQ(tracker.crack(1).length, 0.0);
}

TEST(CrackTracker, AParticleKnockedLooseIsAClosedCrackWithNoTipAndNoBranch) {
  const HexLattice l = test::small_lattice(10, 7, kSpacing);
  const NodeId centre = l.row_start[3] + 5;
  std::vector<SpringId> spokes;
  for (SpringId s = 0; s < l.spring_count(); ++s)
    if (l.spring_i[s] == centre || l.spring_j[s] == centre) spokes.push_back(s);
  ASSERT_EQ(spokes.size(), 6u);
  // Around the node, so that each break extends the crack.
  const Vec2 c = l.position[centre];
  const auto angle = [&](SpringId s) {
    const Vec2 d = l.position[l.spring_i[s] == centre ? l.spring_j[s] : l.spring_i[s]] - c;
    return std::atan2(d.y, d.x);
  };
  std::sort(spokes.begin(), spokes.end(), [&](SpringId p, SpringId q) { return angle(p) < angle(q); });
  const CrackTracker tracker = track_cracks(crack_lattice_of(l), breaks_at(spokes, 0.0, 1e-6), {});
  ASSERT_EQ(tracker.cracks().size(), 1u);
  EXPECT_EQ(tracker.crack(0).tips, 0u);
  EXPECT_EQ(tracker.crack(0).boundary_ends, 0u);
  EXPECT_TRUE(tracker.branches().empty());
  EXPECT_TRUE(tracker.merges().empty());
  // The hexagon through the spokes' midpoints, of side L/2.
  EXPECT_NEAR(tracker.crack(0).length, 6 * 0.5 * kSpacing, 1e-12);
}

TEST(CrackTracker, RefusesBreaksOutOfOrderTwiceOrOfNoSpring) {
  const HexLattice l = test::small_lattice(10, 5, kSpacing);
  CrackTracker tracker(crack_lattice_of(l), {});
  tracker.add({1e-3, 4});
  EXPECT_THROW(tracker.add({2e-3, 4}), std::invalid_argument);
  EXPECT_THROW(tracker.add({0.5e-3, 5}), std::invalid_argument);
  EXPECT_THROW(tracker.add({2e-3, static_cast<SpringId>(l.spring_count())}), std::invalid_argument);
  const std::vector<SpringId> twice{3, 3};
  EXPECT_THROW(CrackTracker(crack_lattice_of(l), twice), std::invalid_argument);
  EXPECT_THROW(CrackTracker(crack_lattice_of(l), {}, {.speed_window = 1}), std::invalid_argument);
}
