// The plate's boundary in a run (dem/boundary.hpp): walls prescribe
// components of their particles, loads add forces, the walls' reactions are
// the spring forces on their particles, and the work of both is force
// times displacement with the force averaged over the step. The fused step
// meets the boundary band by band and the step by passes all at once: both
// must give the same bits.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <stdexcept>

#include "latdem/dem/boundary.hpp"
#include "latdem/dem/serial_domain.hpp"

using namespace latdem;

namespace {

constexpr std::size_t kNodes = 12;
/// Three bands of four particles.
const std::vector<NodeId> kBands{0, 4, 8, 12};

RigidWall wall(std::string name, NodeSet nodes, std::optional<TimeFunction> ux, std::optional<TimeFunction> uy) {
  return {std::move(name), std::move(nodes), std::move(ux), std::move(uy)};
}

NodalLoad load(std::string name, NodeSet nodes, Vec2 force, std::vector<double> weight = {}) {
  NodalLoad l;
  l.name = std::move(name);
  l.nodes = std::move(nodes);
  l.force_per_node = force;
  l.factor = TimeFunction::ramp(2.0, 1.0);
  l.weight = std::move(weight);
  return l;
}

bool same_bits(Vec2 a, Vec2 b) {
  return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
         std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y);
}

std::vector<Vec2> some_forces() {
  std::vector<Vec2> f(kNodes);
  for (std::size_t n = 0; n < kNodes; ++n)
    f[n] = {0.1 * static_cast<double>(n) - 0.37, std::sqrt(2.0 + static_cast<double>(n))};
  return f;
}

}  // namespace

TEST(Boundary, TwoWallsMayShareAParticleOnlyForDifferentComponents) {
  const Boundary shared({wall("left", {0, 4}, TimeFunction::constant(0.0), std::nullopt),
                         wall("floor", {0, 1}, std::nullopt, TimeFunction::constant(0.0))},
                        {}, kNodes, kBands);
  EXPECT_EQ(shared.free(0).x, 0.0);
  EXPECT_EQ(shared.free(0).y, 0.0);
  EXPECT_EQ(shared.free(4).x, 0.0);
  EXPECT_EQ(shared.free(4).y, 1.0);
  EXPECT_EQ(shared.free(1).x, 1.0);
  EXPECT_EQ(shared.free(7).x, 1.0);
  EXPECT_THROW(Boundary({wall("a", {3}, TimeFunction::constant(0.0), std::nullopt),
                         wall("b", {3}, TimeFunction::constant(1.0), std::nullopt)},
                        {}, kNodes, kBands),
               std::invalid_argument);
}

TEST(Boundary, ALoadNeedsOneWeightPerParticle) {
  EXPECT_THROW(Boundary({}, {load("p", {1, 2, 3}, {1.0, 0.0}, {0.5, 0.5})}, kNodes, kBands), std::invalid_argument);
}

TEST(Boundary, BandByBandIsAllAtOnceBitForBit) {
  // Unsorted particles with weights: the band walk sorts them with their weights.
  Boundary b({wall("left", {8, 0, 4}, TimeFunction::ramp(-1e-3, -2e-3), std::nullopt),
              wall("top", {11, 10, 2}, std::nullopt, TimeFunction::table({0.0, 0.5, 1.0}, {0.0, 1e-4, 3e-4}))},
             {load("push", {9, 1, 5, 6}, {3.0, -1.5}, {0.25, 1.0, 0.5, 0.125}), load("even", {7, 3}, {0.0, 2.0})},
             kNodes, kBands);
  const double t = 0.3;
  std::vector<Vec2> u_all(kNodes), v_all(kNodes), u_bands(kNodes), v_bands(kNodes);
  const std::vector<Vec2> f0 = some_forces();
  std::vector<Vec2> f_all = f0, f_bands = f0;
  b.impose(t, u_all, v_all);
  b.add_loads(t, f_all);
  b.move_to(t);
  for (std::size_t band = 0; band + 1 < kBands.size(); ++band) {
    b.impose_in_band(band, u_bands, v_bands);
    b.add_loads_in_band(band, f_bands);
  }
  for (std::size_t n = 0; n < kNodes; ++n) {
    EXPECT_TRUE(same_bits(u_all[n], u_bands[n])) << n;
    EXPECT_TRUE(same_bits(v_all[n], v_bands[n])) << n;
    EXPECT_TRUE(same_bits(f_all[n], f_bands[n])) << n;
  }
  // The weighted load: particle 5's force is 0.5 of the force per node.
  const Vec2 per_node = 2.0 * t * Vec2{3.0, -1.5};
  EXPECT_NEAR(f_all[5].x - f0[5].x, 0.5 * per_node.x, 1e-14);
  EXPECT_NEAR(f_all[9].y - f0[9].y, 0.25 * per_node.y, 1e-14);
  // A ramp at -1e-3 m/s: the left wall's particles are at -3e-4 m, moving at -1e-3 m/s.
  EXPECT_DOUBLE_EQ(u_all[4].x, -3e-4);
  EXPECT_DOUBLE_EQ(v_all[4].x, -1e-3);
  EXPECT_EQ(u_all[4].y, 0.0);  // free: untouched
}

TEST(Boundary, ReactionsAreTheSpringForcesOnTheWallsParticlesSummedBandByBand) {
  Boundary b({wall("left", {0, 4, 8}, TimeFunction::constant(0.0), std::nullopt),
              wall("right", {3, 7, 11}, TimeFunction::constant(0.0), TimeFunction::constant(0.0))},
             {}, kNodes, kBands);
  const std::vector<Vec2> f = some_forces();
  for (std::size_t band = 0; band + 1 < kBands.size(); ++band) b.measure_band_reactions(band, f);
  b.sum_reactions();
  const Vec2 left = b.reaction(0), right = b.reaction(1);
  EXPECT_TRUE(same_bits(left, (Vec2{} + f[0]) + f[4] + f[8]));
  EXPECT_TRUE(same_bits(right, (Vec2{} + f[3]) + f[7] + f[11]));
  // Measured from each particle's force at once (over processes: each its own), the same bits.
  SerialDomain one(kNodes, 0, kBands.size() - 1);
  b.measure_reactions(f, 0, kNodes, one);
  b.sum_reactions();
  EXPECT_TRUE(same_bits(b.reaction(0), left));
  EXPECT_TRUE(same_bits(b.reaction(1), right));
}

TEST(Boundary, AWallsWorkIsMinusItsMeanReactionTimesItsDisplacement) {
  // The wall moves by 2e-4 m over the step while the springs push on it
  // with R = 100 N, then 300 N: it does -(200 N)(2e-4 m) of work on the plate.
  Boundary b({wall("press", {1, 5}, TimeFunction::ramp(1e-2, 1.0), std::nullopt)}, {}, kNodes, kBands);
  std::vector<Vec2> f(kNodes);
  f[1] = {40.0, 7.0};
  f[5] = {60.0, -7.0};
  for (std::size_t band = 0; band + 1 < kBands.size(); ++band) b.measure_band_reactions(band, f);
  b.sum_reactions();
  b.keep_reactions_of_step_start();
  f[1].x = 100.0;
  f[5].x = 200.0;
  for (std::size_t band = 0; band + 1 < kBands.size(); ++band) b.measure_band_reactions(band, f);
  b.sum_reactions();
  EXPECT_NEAR(b.wall_work(0.01, 0.03), -200.0 * 2e-4, 1e-15);
}

TEST(Boundary, ALoadsWorkIsItsMeanForceTimesTheFreeDisplacement) {
  // The load's factor ramps 2 t: over [0.1, 0.2] its mean force per node is
  // 0.3 F. Particle 4's x is held by a wall: the load does no work along it.
  Boundary b({wall("hold", {4}, TimeFunction::constant(0.0), std::nullopt)},
             {load("pull", {4, 6}, {10.0, 5.0}, {1.0, 0.5})}, kNodes, kBands);
  const double dt = 0.1;
  const std::vector<Vec2> drift(kNodes, Vec2{2.0, -1.0});
  b.measure_load_work(0.1, 0.2, dt, 0, kNodes, [&](NodeId n) { return drift[n]; });
  const double mean = 0.3;
  const double on_4 = dt * (mean * 5.0) * -1.0;                                  // y only
  const double on_6 = dt * (0.5 * mean * 10.0 * 2.0 + 0.5 * mean * 5.0 * -1.0);  // x and y
  EXPECT_NEAR(b.load_work(), on_4 + on_6, 1e-15);
  // A process that owns particles [5, 12) measures particle 6's term alone.
  b.measure_load_work(0.1, 0.2, dt, 5, kNodes, [&](NodeId n) { return drift[n]; });
  EXPECT_NEAR(b.load_work(), on_6, 1e-15);
}
