// The crack front's speed (crack_front.hpp), measured from the breaks alone:
// on hand-made break sequences along a lattice row at an imposed speed, it is
// that speed where the tracker's windowed tip speed has too few advances to
// give one; a crack growing at both ends reads the faster end's speed; a
// front that links a crack nucleated ahead of it reads faster than either
// tip; a crack too short to measure gives none.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "latdem/fracture/crack_front.hpp"
#include "support/crack_paths.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kSpacing = 0.01;                                // L, m
constexpr double kRowPitch = 0.86602540378443864676 * kSpacing;  // sqrt(3)/2 L

std::vector<SpringId> middle_row(const HexLattice& l) {
  const double y = 4.5 * kRowPitch;
  return test::springs_along(l, {-kSpacing, y}, {l.geometry.length + kSpacing, y});
}

}  // namespace

TEST(CrackFront, AShortRunningCrackHasNoTipSpeedButItsFrontSpeedIsTheImposedOne) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const auto row = middle_row(l);
  // 12 springs, 6 spacings: the tip's window of 16 points never fills.
  const double dt = 2.5e-6, imposed = 0.5 * kSpacing / dt;  // 2000 m/s
  std::vector<SpringBreak> breaks;
  for (std::size_t k = 0; k < 12; ++k) breaks.push_back({static_cast<double>(k) * dt, row[10 + k]});
  const CrackTracker tracker = track_cracks(l, breaks, {});
  EXPECT_EQ(tracker.crack(0).peak_speed, 0.0) << "the tracker's window is not full";
  ASSERT_EQ(longest_reaching_crack(tracker), 0u);
  const auto front = crack_front_speed(tracker, 0, 4.0 * kSpacing);
  ASSERT_TRUE(front.has_value());
  EXPECT_NEAR(front->speed, imposed, 1e-9 * imposed);
  EXPECT_NEAR(front->reach, 11 * 0.5 * kSpacing, 1e-12);
  EXPECT_GE(front->breaks, 3u);
}

TEST(CrackFront, ACrackGrowingAtBothEndsReadsItsFasterEnd) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const auto row = middle_row(l);
  const double dt = 2.5e-6, fast = 0.5 * kSpacing / dt;
  // From row[40]: one spring every dt to the right, one every 2 dt to the left.
  std::vector<SpringBreak> breaks{{0.0, row[40]}};
  for (std::size_t k = 1; k <= 30; ++k) {
    breaks.push_back({static_cast<double>(k) * dt, row[40 + k]});
    if (k % 2 == 0) breaks.push_back({(static_cast<double>(k) + 0.25) * dt, row[40 - k / 2]});
  }
  const CrackTracker tracker = track_cracks(l, breaks, {});
  const auto front = crack_front_speed(tracker, 0, 4.0 * kSpacing);
  ASSERT_TRUE(front.has_value());
  EXPECT_NEAR(front->speed, fast, 0.02 * fast);
}

TEST(CrackFront, AFrontThatLinksACrackAheadOfItIsFasterThanEitherTipAndIsTheLongestReach) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const auto row = middle_row(l);
  const double dt = 2.5e-6, tip = 0.5 * kSpacing / dt;
  // Crack 0 runs right from row[5], a spring every dt. At 10 dt a crack
  // nucleates 35 springs ahead, at row[40], and runs right at the same tip
  // speed for 15 springs; crack 0 reaches it at 35 dt and they merge.
  std::vector<SpringBreak> breaks;
  for (std::size_t k = 0; k < 35; ++k) {
    breaks.push_back({static_cast<double>(k) * dt, row[5 + k]});
    if (k >= 10 && k < 25) breaks.push_back({(static_cast<double>(k) + 0.5) * dt, row[40 + (k - 10)]});
  }
  const CrackTracker tracker = track_cracks(l, breaks, {});
  ASSERT_EQ(tracker.active_crack_count(), 1u);
  const CrackId longest = longest_reaching_crack(tracker);
  ASSERT_EQ(longest, 0u) << "the merged crack keeps the lower id";
  const auto front = crack_front_speed(tracker, longest, 4.0 * kSpacing);
  ASSERT_TRUE(front.has_value());
  EXPECT_GT(front->speed, 1.5 * tip) << "the damage front jumps to the crack ahead";
  EXPECT_NEAR(front->reach, tracker.midpoint(row[54]).x - tracker.midpoint(row[5]).x, 1e-12);
}

TEST(CrackFront, ACrackShorterThanTheShortestReachOrBrokenAtOneTimeHasNone) {
  const HexLattice l = test::small_lattice(40, 9, kSpacing);
  const auto row = middle_row(l);
  std::vector<SpringBreak> breaks;
  for (std::size_t k = 0; k < 6; ++k) breaks.push_back({static_cast<double>(k) * 1e-6, row[10 + k]});
  const CrackTracker short_crack = track_cracks(l, breaks, {});
  EXPECT_FALSE(crack_front_speed(short_crack, 0, 4.0 * kSpacing).has_value()) << "reach 2.5 L < 4 L";
  for (auto& b : breaks) b.time = 1e-3;
  for (std::size_t k = 6; k < 20; ++k) breaks.push_back({1e-3, row[10 + k]});
  const CrackTracker at_once = track_cracks(l, breaks, {});
  EXPECT_FALSE(crack_front_speed(at_once, 0, 4.0 * kSpacing).has_value()) << "no time to fit a speed over";
  const CrackTracker none = track_cracks(l, {}, {});
  EXPECT_EQ(longest_reaching_crack(none), kNoCrack);
}
