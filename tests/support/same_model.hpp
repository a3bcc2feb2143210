#pragma once
// Bit-for-bit comparisons of lattice models: what a rank's window must be
// of the whole (model_window.hpp).
#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>
#include <vector>

#include "latdem/dem/lattice_model.hpp"

namespace latdem::test {

inline bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

inline bool same_bits(Vec2 a, Vec2 b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y);
}

template <typename T>
void expect_same(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if constexpr (std::is_floating_point_v<T> || std::is_same_v<T, Vec2>) {
      ASSERT_TRUE(same_bits(a[k], b[k])) << what << " differs at " << k;
    } else {
      ASSERT_EQ(a[k], b[k]) << what << " differs at " << k;
    }
  }
}

inline void expect_same_schedule(const BandSchedule& a, const BandSchedule& b) {
  expect_same(a.node_begin, b.node_begin, "node_begin");
  expect_same(a.spring_begin, b.spring_begin, "spring_begin");
  expect_same(a.spring_last_row, b.spring_last_row, "spring_last_row");
  expect_same(a.triangle_begin, b.triangle_begin, "triangle_begin");
  expect_same(a.triangle_last_row, b.triangle_last_row, "triangle_last_row");
}

inline void expect_same_model(const LatticeModel& a, const LatticeModel& b) {
  expect_same(a.reference_position, b.reference_position, "reference_position");
  expect_same(a.mass, b.mass, "mass");
  expect_same(a.inverse_mass, b.inverse_mass, "inverse_mass");
  expect_same(a.springs.node_i, b.springs.node_i, "node_i");
  expect_same(a.springs.node_j, b.springs.node_j, "node_j");
  expect_same(a.springs.rest_direction, b.springs.rest_direction, "rest_direction");
  expect_same(a.springs.rest_length, b.springs.rest_length, "rest_length");
  expect_same(a.springs.stiffness_normal, b.springs.stiffness_normal, "stiffness_normal");
  expect_same(a.springs.stiffness_shear, b.springs.stiffness_shear, "stiffness_shear");
  expect_same(a.springs.capacity, b.springs.capacity, "capacity");
  expect_same(a.springs.critical_elongation, b.springs.critical_elongation, "critical_elongation");
  expect_same(a.springs.softening_energy, b.springs.softening_energy, "softening_energy");
  expect_same(a.springs.onset_elongation, b.springs.onset_elongation, "onset_elongation");
  expect_same(a.area.nodes, b.area.nodes, "area.nodes");
  expect_same(a.area.springs, b.area.springs, "area.springs");
  expect_same(a.area.rest_area, b.area.rest_area, "area.rest_area");
  expect_same(a.area.stiffness, b.area.stiffness, "area.stiffness");
  expect_same(a.couplings.springs, b.couplings.springs, "couplings.springs");
  expect_same(a.couplings.coupling, b.couplings.coupling, "couplings.coupling");
  expect_same(a.couplings.edge_stiffness, b.couplings.edge_stiffness, "couplings.edge_stiffness");
  expect_same(a.couplings.corner_mass, b.couplings.corner_mass, "couplings.corner_mass");
  // The softening law (one per model): the same curve, criterion and constants.
  ASSERT_EQ(a.triangle_damage.has_value(), b.triangle_damage.has_value()) << "triangle_damage";
  if (a.triangle_damage) {
    const TriangleDamageLaw &x = *a.triangle_damage, &y = *b.triangle_damage;
    EXPECT_EQ(x.curve, y.curve);
    EXPECT_EQ(x.criterion, y.criterion);
    for (const auto& [p, q] : {std::pair{x.elasticity.d11, y.elasticity.d11},
                               {x.elasticity.d12, y.elasticity.d12},
                               {x.elasticity.d33, y.elasticity.d33},
                               {x.modulus, y.modulus},
                               {x.compressive_strength, y.compressive_strength},
                               {x.tensile_strength, y.tensile_strength},
                               {x.friction_slope, y.friction_slope},
                               {x.thickness, y.thickness}})
      EXPECT_TRUE(same_bits(p, q)) << "triangle_damage";
  }
  expect_same_schedule(a.schedule, b.schedule);
}

}  // namespace latdem::test
