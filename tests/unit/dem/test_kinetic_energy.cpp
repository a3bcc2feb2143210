// The kinetic energy of a band of particles (dem/kinetic_energy.hpp), the
// term the damping power and the history's kinetic_energy column sum.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "latdem/core/exact_sum.hpp"
#include "latdem/core/vec2.hpp"
#include "latdem/dem/kinetic_energy.hpp"

namespace {

using latdem::Vec2;

TEST(KineticEnergy, IsHalfTheMassTimesTheSpeedSquaredForARigidTranslation) {
  // Any count of particles (the lanes take four at a time, the rest one by
  // one) and any first particle of the band.
  for (const std::size_t n : {1u, 3u, 4u, 7u, 64u, 1001u}) {
    std::vector<double> mass(n);
    for (std::size_t k = 0; k < n; ++k) mass[k] = 1e-3 * (1.0 + 0.5 * std::sin(static_cast<double>(k)));
    const Vec2 velocity{0.3, -1.7};
    const std::vector<Vec2> v(n, velocity), free(n, Vec2{1.0, 1.0});
    for (const std::size_t begin : {std::size_t{0}, n / 3}) {
      const double M = latdem::exactly_rounded_sum(mass.begin() + static_cast<std::ptrdiff_t>(begin), mass.end());
      const double expected = M * (velocity.x * velocity.x + velocity.y * velocity.y);
      EXPECT_NEAR(latdem::twice_kinetic_energy(mass, v, free, begin, n), expected, 1e-14 * expected)
          << n << " particles from " << begin;
    }
  }
}

TEST(KineticEnergy, LeavesOutTheComponentsAWallPrescribes) {
  // A wall holding x of every other particle: only their y motion and the
  // others' full motion count.
  const std::size_t n = 10;
  const std::vector<double> mass(n, 2.0);
  std::vector<Vec2> v(n, Vec2{3.0, 4.0}), free(n, Vec2{1.0, 1.0});
  for (std::size_t k = 0; k < n; k += 2) free[k] = {0.0, 1.0};
  // 5 particles at 2 (9 + 16) and 5 at 2 * 16.
  EXPECT_DOUBLE_EQ(latdem::twice_kinetic_energy(mass, v, free, 0, n), 5 * 2.0 * 25.0 + 5 * 2.0 * 16.0);
  EXPECT_EQ(latdem::twice_kinetic_energy(mass, v, free, 4, 4), 0.0);  // an empty band
}

}  // namespace
