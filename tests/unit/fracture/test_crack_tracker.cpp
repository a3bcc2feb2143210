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
#include "support/crack_paths.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kSpacing = 0.01;                                // L, m
constexpr double kRowPitch = 0.86602540378443864676 * kSpacing;  // sqrt(3)/2 L

using test::springs_along;

/// A row crack along the line y from the left edge to the up triangle whose
/// apex is at x = 20.5 L, and from there two arms of `arm_springs` springs
/// each at +-60 degrees: the springs a fork breaks, in the order it would.
struct ForkSprings {
  Vec2 at;  ///< the fork: the apex's abscissa, the row line's height
  std::vector<SpringId> row, up, down;
};
ForkSprings fork_springs(const HexLattice& l, double y, double arm_length, std::size_t arm_springs) {
  ForkSprings f;
  f.at = {20.5 * kSpacing, y};
  f.row = springs_along(l, {-kSpacing, y}, f.at);
  f.up = springs_along(l, f.at, f.at + arm_length * Vec2{0.5, 0.8660254037844386});
  f.down = springs_along(l, f.at, f.at + arm_length * Vec2{0.5, -0.8660254037844386});
  EXPECT_GE(f.up.size(), arm_springs);
  EXPECT_GE(f.down.size(), arm_springs);
  f.up.resize(arm_springs);
  f.down.resize(arm_springs);
  return f;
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
  const CrackTracker tracker = track_cracks(l, breaks_at(cut, 1e-3, dt), {});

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
  const CrackTracker tracker = track_cracks(l, breaks_at(cut, 0.0, dt), {});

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
  EXPECT_NEAR(tracker.crack(0).peak_growth_rate, imposed, 0.01 * imposed);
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
  const CrackTracker tracker = track_cracks(l, breaks, {});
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
  // The same, read off the tip: one tip, its history one point per break.
  ASSERT_EQ(tracker.tip_tracks().size(), 1u);
  const TipTrack& tip = tracker.tip_track(0);
  EXPECT_NEAR(tip.speed, imposed, 0.02 * imposed);
  EXPECT_NEAR(tip.peak_speed, imposed, 0.02 * imposed);
  const auto points = tracker.tip_track_history(0);
  ASSERT_EQ(points.size(), history.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    EXPECT_DOUBLE_EQ(points[k].time, history[k].time) << k;
    EXPECT_NEAR(points[k].travelled, history[k].length, 1e-12) << k;
  }
}

TEST(CrackTracker, AnEdgeCrackAtConstantSpeedIsOneTipThatAdvancesHalfASpacingABreakAndDiesAtTheFarBoundary) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  ASSERT_EQ(row.size(), 80u);
  const double dt = 2.5e-6, v = 0.5 * kSpacing / dt;  // 2000 m/s
  const CrackTracker tracker = track_cracks(l, breaks_at(row, 0.0, dt), {});

  ASSERT_EQ(tracker.tip_tracks().size(), 1u);
  const TipTrack& tip = tracker.tip_track(0);
  EXPECT_EQ(tip.id, 0u);
  EXPECT_EQ(tip.crack, 0u);
  EXPECT_FALSE(tip.initial);
  EXPECT_EQ(tip.branched_from, kNoTip);
  EXPECT_DOUBLE_EQ(tip.birth_time, 0.0);
  EXPECT_NEAR(tip.birth_position.x, 0.25 * kSpacing, 1e-12);
  // Born on the first spring, advanced by the next 78, dead at the last: a
  // free edge, the crack has reached the outside.
  EXPECT_EQ(tip.advances, 78u);
  EXPECT_NEAR(tip.travelled, 78 * 0.5 * kSpacing, 1e-12);
  EXPECT_FALSE(tip.alive());
  EXPECT_EQ(tip.death, TipDeath::boundary);
  EXPECT_DOUBLE_EQ(tip.death_time, 79 * dt);
  EXPECT_EQ(tip.spring, row[78]);
  EXPECT_NEAR(tip.position.x, 0.25 * kSpacing + 78 * 0.5 * kSpacing, 1e-12);
  EXPECT_NEAR(tip.position.y, y, 1e-12);
  EXPECT_NEAR(tip.speed, v, 0.01 * v);
  EXPECT_NEAR(tip.peak_speed, v, 0.01 * v);
  EXPECT_NEAR(tracker.crack(0).peak_speed, v, 0.01 * v);
  EXPECT_NEAR(tracker.crack(0).peak_growth_rate, v, 0.01 * v) << "one tip: the growth rate is its speed";

  const auto history = tracker.tip_track_history(0);
  ASSERT_EQ(history.size(), 79u);  // its birth and 78 advances
  for (std::size_t k = 0; k < history.size(); ++k) {
    EXPECT_DOUBLE_EQ(history[k].time, static_cast<double>(k) * dt) << k;
    EXPECT_NEAR(history[k].travelled, static_cast<double>(k) * 0.5 * kSpacing, 1e-12) << k;
    EXPECT_NEAR(history[k].position.x, 0.25 * kSpacing + static_cast<double>(k) * 0.5 * kSpacing, 1e-12) << k;
  }
  const auto samples = tracker.samples();
  ASSERT_EQ(samples.size(), 80u);
  const std::size_t window = CrackTrackerOptions{}.speed_window;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    EXPECT_EQ(samples[k].tip, 0u) << k;
    if (k + 1 < window) {
      EXPECT_TRUE(std::isnan(samples[k].speed)) << k;
    } else {
      EXPECT_NEAR(samples[k].speed, v, 0.01 * v) << k;
    }
  }
  EXPECT_EQ(samples.back().tip, kNoTip) << "the last break killed the tip";
  EXPECT_TRUE(std::isnan(samples.back().speed));
}

TEST(CrackTracker, ACrackStartedInThePlateGrowsByTwoTipsEachAtItsOwnSpeed) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  const double dt = 2.5e-6, v = 0.5 * kSpacing / dt;
  // From row[40] both ways, one spring every dt at each end, the left end
  // half a dt after the right.
  std::vector<SpringBreak> breaks{{0.0, row[40]}};
  for (std::size_t k = 1; k <= 30; ++k) {
    breaks.push_back({static_cast<double>(k) * dt, row[40 + k]});
    breaks.push_back({(static_cast<double>(k) + 0.5) * dt, row[40 - k]});
  }
  const CrackTracker tracker = track_cracks(l, breaks, {});
  ASSERT_EQ(tracker.cracks().size(), 1u);
  EXPECT_EQ(tracker.crack(0).tips, 2u);
  ASSERT_EQ(tracker.tip_tracks().size(), 2u);
  for (const TipTrack& tip : tracker.tip_tracks()) {
    EXPECT_TRUE(tip.alive());
    EXPECT_EQ(tip.crack, 0u);
    EXPECT_DOUBLE_EQ(tip.birth_time, 0.0);
    EXPECT_EQ(tip.advances, 30u);
    EXPECT_NEAR(tip.travelled, 30 * 0.5 * kSpacing, 1e-12);
    EXPECT_NEAR(tip.speed, v, 0.01 * v) << "tip " << tip.id;
    EXPECT_NEAR(tip.peak_speed, v, 0.01 * v) << "tip " << tip.id;
    EXPECT_NEAR(std::abs(tip.position.x - tip.birth_position.x), 30 * 0.5 * kSpacing, 1e-12);
  }
  EXPECT_NE(tracker.tip_track(0).spring, tracker.tip_track(1).spring);
  EXPECT_NEAR(tracker.crack(0).peak_speed, v, 0.01 * v) << "the peak tip speed";
  EXPECT_NEAR(tracker.crack(0).peak_growth_rate, 2.0 * v, 0.01 * 2.0 * v) << "the sum over the two tips";
  // Each break's sample carries the tip it moved: the one on its side.
  const double x_start = tracker.midpoint(row[40]).x;
  for (std::size_t k = 1; k < tracker.samples().size(); ++k) {
    const TipSample& sample = tracker.samples()[k];
    ASSERT_NE(sample.tip, kNoTip);
    const TipTrack& tip = tracker.tip_track(sample.tip);
    EXPECT_EQ(tip.position.x < x_start, sample.position.x < x_start) << k;
  }
}

TEST(CrackTracker, AtAForkTheTipGoesOnAlongTheFirstArmAndANewTipRunsAlongTheOther) {
  const HexLattice l = test::small_lattice(40, 33, kSpacing);
  // As in the branch test above, rows 16-17: the row crack ends in the up
  // triangle whose apex is at x = 20.5 L; from there two arms at +-60
  // degrees, the up arm a spring every 2 dt, the down arm every 3 dt.
  const auto [fork, row, up, down] = fork_springs(l, 16.5 * kRowPitch, 12.0 * kSpacing, 22);
  ASSERT_EQ(up.size(), 22u);
  const double dt = 2.5e-6, v = 0.5 * kSpacing / dt;
  std::vector<SpringBreak> breaks = breaks_at(row, 0.0, dt);
  const double t_arms = static_cast<double>(row.size()) * dt;
  for (std::size_t k = 0; k < up.size(); ++k) breaks.push_back({t_arms + static_cast<double>(2 * k) * dt, up[k]});
  for (std::size_t k = 0; k < down.size(); ++k)
    breaks.push_back({t_arms + static_cast<double>(1 + 3 * k) * dt, down[k]});
  std::stable_sort(breaks.begin(), breaks.end(),
                   [](const SpringBreak& p, const SpringBreak& q) { return p.time < q.time; });
  const double t_fork = t_arms + dt;

  CrackTracker tracker(l, {});
  for (const SpringBreak& b : breaks) {
    tracker.add(b);
    if (b.time < t_fork) {
      ASSERT_EQ(tracker.tip_tracks().size(), 1u);
      if (b.time >= 15 * dt && b.time < t_arms) EXPECT_NEAR(tracker.tip_track(0).speed, v, 0.01 * v) << b.time;
    }
  }
  ASSERT_EQ(tracker.branches().size(), 1u);
  const BranchEvent& branch = tracker.branches()[0];
  EXPECT_DOUBLE_EQ(branch.time, t_fork);
  EXPECT_EQ(branch.triangle, triangle_with_edges(l, {row.back(), up.front(), down.front()}));
  EXPECT_EQ(branch.from, 0u);
  EXPECT_EQ(branch.tip, 1u);

  // The row crack's tip went on along the up arm, the first out of the fork.
  ASSERT_EQ(tracker.tip_tracks().size(), 2u);
  const TipTrack& first = tracker.tip_track(0);
  const TipTrack& second = tracker.tip_track(1);
  EXPECT_TRUE(first.alive());
  EXPECT_TRUE(second.alive());
  EXPECT_EQ(first.spring, up.back());
  EXPECT_EQ(first.advances, row.size() - 1 + up.size());
  EXPECT_NEAR(first.travelled, static_cast<double>(first.advances) * 0.5 * kSpacing, 1e-12);
  EXPECT_NEAR(first.peak_speed, v, 0.01 * v);
  EXPECT_NEAR(first.speed, v / 2, 0.01 * v / 2);
  EXPECT_EQ(second.branched_from, 0u);
  EXPECT_DOUBLE_EQ(second.birth_time, t_fork);
  EXPECT_EQ(second.spring, down.back());
  EXPECT_NEAR(second.birth_position.x, tracker.midpoint(down.front()).x, 1e-15);
  EXPECT_EQ(second.advances, down.size() - 1);
  EXPECT_NEAR(second.travelled, static_cast<double>(second.advances) * 0.5 * kSpacing, 1e-12);
  EXPECT_NEAR(second.speed, v / 3, 0.01 * v / 3);
  EXPECT_NEAR(second.peak_speed, v / 3, 0.01 * v / 3);
  EXPECT_NEAR(tracker.crack(0).peak_speed, v, 0.01 * v);
  // Once each window is all in its arm, every sample is at the arm's speed.
  const std::size_t window = CrackTrackerOptions{}.speed_window;
  std::size_t up_advances = 0, down_points = 0;
  for (const TipSample& sample : tracker.samples()) {
    if (sample.time < t_arms) continue;
    if (sample.tip == 0u && ++up_advances >= window) EXPECT_NEAR(sample.speed, v / 2, 0.01 * v / 2) << sample.time;
    if (sample.tip == 1u && ++down_points >= window) EXPECT_NEAR(sample.speed, v / 3, 0.01 * v / 3) << sample.time;
  }
  EXPECT_EQ(up_advances, up.size());
  EXPECT_EQ(down_points, down.size());
}

TEST(CrackTracker, ACrackAcrossThePlateHasNoTipAndTwoBoundaryEnds) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  const auto row = springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
  const CrackTracker tracker = track_cracks(l, breaks_at(row, 0.0, 1e-6), {});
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
  const auto [fork, row, up, down] = fork_springs(l, 8.5 * kRowPitch, 5.0 * kSpacing, 8);
  ASSERT_EQ(up.size(), 8u);

  const double dt = 1e-6;
  std::vector<SpringBreak> breaks = breaks_at(row, 0.0, dt);
  const double t_arms = static_cast<double>(row.size()) * dt;
  for (std::size_t k = 0; k < up.size(); ++k) {
    breaks.push_back({t_arms + static_cast<double>(2 * k) * dt, up[k]});
    breaks.push_back({t_arms + static_cast<double>(2 * k + 1) * dt, down[k]});
  }
  const double t_fork = t_arms + dt;  // the down arm's first break completes the fork

  CrackTracker tracker(l, {});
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

  CrackTracker tracker(grid, {});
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

TEST(CrackTracker, TheTipsOfTwoCracksThatMeetDieMerged) {
  const double a = 0.01;
  const Triangulation grid = square_grid(20, 6, a);
  const double y = 3.5 * a;
  const auto row = springs_along(grid, {-a, y}, {21.0 * a, y});
  ASSERT_EQ(row.size(), 41u);
  // Crack 0 from row[6] both ways, crack 1 from row[24]; crack 0's right tip
  // and crack 1's left one meet at row[15]; the outer tips go on.
  std::vector<SpringBreak> breaks{{0.0, row[6]}, {0.5e-6, row[24]}};
  double t = 1e-6;
  for (std::size_t k = 1; k <= 4; ++k) {
    breaks.push_back({t, row[6 + k]});
    breaks.push_back({t, row[6 - k]});
    breaks.push_back({t + 0.5e-6, row[24 - k]});
    breaks.push_back({t + 0.5e-6, row[24 + k]});
    t += 1e-6;
  }
  for (std::size_t k = 5; k <= 8; ++k) {
    breaks.push_back({t, row[6 + k]});
    breaks.push_back({t + 0.5e-6, row[24 - k]});
    t += 1e-6;
  }
  const double t_merge = t;
  breaks.push_back({t_merge, row[15]});
  const CrackTracker tracker = track_cracks(grid, breaks, {});
  ASSERT_EQ(tracker.merges().size(), 1u);
  ASSERT_EQ(tracker.tip_tracks().size(), 4u);
  // Each crack's two tips born at its first break, side by side.
  TipId right_of_0 = kNoTip, left_of_1 = kNoTip;
  for (const TipTrack& tip : tracker.tip_tracks()) {
    if (tip.crack == 0u && tip.position.x > tip.birth_position.x) right_of_0 = tip.id;
    if (tip.crack == 1u && tip.position.x < tip.birth_position.x) left_of_1 = tip.id;
  }
  ASSERT_NE(right_of_0, kNoTip);
  ASSERT_NE(left_of_1, kNoTip);
  for (const TipTrack& tip : tracker.tip_tracks()) {
    EXPECT_EQ(tracker.crack_of_tip(tip.id), 0u);
    if (tip.id == right_of_0 || tip.id == left_of_1) {
      EXPECT_EQ(tip.death, TipDeath::merged) << tip.id;
      EXPECT_DOUBLE_EQ(tip.death_time, t_merge) << tip.id;
      EXPECT_EQ(tip.advances, 8u) << tip.id;
    } else {
      EXPECT_TRUE(tip.alive()) << tip.id;
      EXPECT_EQ(tip.advances, 4u) << tip.id;
      EXPECT_EQ(tracker.tip_in(tip.triangle), tip.id);
    }
  }
  EXPECT_EQ(tracker.crack(0).tips, 2u);
  EXPECT_EQ(tracker.samples().back().tip, kNoTip);
}

TEST(CrackTracker, AnInitiallyBrokenSlitIsACrackAtTimeZeroButNoBreak) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const double y = 4.5 * kRowPitch;
  // The slit as a case's [[defects]] gives it: in spring order, not along it.
  const auto slit = springs_crossing(l, {10.1 * kSpacing, y}, {15.1 * kSpacing, y});
  ASSERT_EQ(slit.size(), 10u);
  CrackTracker tracker(l, slit);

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
  // Its two ends are tips 0 and 1, present at the start; the right one
  // advanced, the left one never moved; the lone break is a new crack with
  // two new tips.
  ASSERT_EQ(tracker.tip_tracks().size(), 4u);
  std::size_t advanced = 0;
  for (TipId id = 0; id < 2; ++id) {
    const TipTrack& tip = tracker.tip_track(id);
    EXPECT_TRUE(tip.initial);
    EXPECT_TRUE(tip.alive());
    EXPECT_EQ(tip.crack, 0u);
    if (tip.advances > 0) {
      ++advanced;
      EXPECT_EQ(tip.advances, beyond.size());
      EXPECT_EQ(tip.spring, beyond.back());
      EXPECT_NEAR(tip.travelled, grown.grown_length, 1e-12);
    }
  }
  EXPECT_EQ(advanced, 1u);
  EXPECT_FALSE(tracker.tip_track(2).initial);
  EXPECT_EQ(tracker.tip_track(2).crack, 1u);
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
  const CrackTracker tracker = track_cracks(l, breaks_at(spokes, 0.0, 1e-6), {});
  ASSERT_EQ(tracker.cracks().size(), 1u);
  EXPECT_EQ(tracker.crack(0).tips, 0u);
  EXPECT_EQ(tracker.crack(0).boundary_ends, 0u);
  EXPECT_TRUE(tracker.branches().empty());
  EXPECT_TRUE(tracker.merges().empty());
  // The hexagon through the spokes' midpoints, of side L/2.
  EXPECT_NEAR(tracker.crack(0).length, 6 * 0.5 * kSpacing, 1e-12);
  // Two tips born at the first spoke ran round the node, one advancing at
  // each spoke, and met at the last: the crack ran into itself.
  ASSERT_EQ(tracker.tip_tracks().size(), 2u);
  EXPECT_EQ(tracker.tip_track(0).advances + tracker.tip_track(1).advances, 4u);
  for (const TipTrack& tip : tracker.tip_tracks()) {
    EXPECT_EQ(tip.death, TipDeath::other);
    EXPECT_DOUBLE_EQ(tip.death_time, 5e-6);
  }
}

TEST(CrackTracker, RefusesBreaksOutOfOrderTwiceOrOfNoSpring) {
  const HexLattice l = test::small_lattice(10, 5, kSpacing);
  CrackTracker tracker(l, {});
  tracker.add({1e-3, 4});
  EXPECT_THROW(tracker.add({2e-3, 4}), std::invalid_argument);
  EXPECT_THROW(tracker.add({0.5e-3, 5}), std::invalid_argument);
  EXPECT_THROW(tracker.add({2e-3, static_cast<SpringId>(l.spring_count())}), std::invalid_argument);
  const std::vector<SpringId> twice{3, 3};
  EXPECT_THROW(CrackTracker(l, twice), std::invalid_argument);
  EXPECT_THROW(CrackTracker(l, {}, {.speed_window = 1}), std::invalid_argument);
}
