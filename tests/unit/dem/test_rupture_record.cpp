// The springs' rupture in a run (dem/rupture_record.hpp): which springs are
// broken, the break log and what the breaks took into the fracture account.
// A slit cut before the start breaks its springs once each, and a run whose
// springs have no capacity breaks no other; every break is stamped with the
// time it happened and counted once.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "latdem/dem/rupture_record.hpp"
#include "latdem/dem/serial_domain.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

LatticeModel plate() {
  return build_lattice_model(test::small_lattice(6, 5), test::paper_material(1.0 / 3.0),
                             {SpringModel::k1, Kinematics::small, BoundaryTreatment::paper});
}

}  // namespace

TEST(RuptureRecord, WithoutCapacitiesOrASlitSpringsCannotBreak) {
  const RuptureRecord none(plate(), {});
  EXPECT_FALSE(none.enabled());
  EXPECT_TRUE(none.broken().empty());
  EXPECT_EQ(none.broken_count(), 0u);
}

TEST(RuptureRecord, ASlitBreaksEachOfItsSpringsOnceAndNoOtherCanBreak) {
  LatticeModel m = plate();
  const std::vector<SpringId> slit{3, 7, 3};
  RuptureRecord r(m, slit);
  ASSERT_TRUE(r.enabled());
  EXPECT_EQ(r.broken_count(), 2u);
  EXPECT_EQ(r.broken()[3], 1);
  EXPECT_EQ(r.broken()[7], 1);
  EXPECT_EQ(r.broken()[4], 0);
  // The pass with rupture runs on capacities no force reaches.
  const RuptureState s = r.state(m, {}, 1e-7);
  ASSERT_EQ(s.capacity.size(), m.springs.size());
  for (const double c : s.capacity) EXPECT_TRUE(std::isinf(c) && c > 0.0);
  // Counted from the flags on one process: the same two.
  SerialDomain one(m.node_count(), m.springs.size(), 1);
  r.count(one, 0, m.springs.size());
  EXPECT_EQ(r.broken_count(), 2u);
  EXPECT_THROW(RuptureRecord(m, std::vector<SpringId>{static_cast<SpringId>(m.springs.size())}), std::invalid_argument);
}

TEST(RuptureRecord, BreaksAreStampedWithTheirTimeAndTheirEnergyGoesToTheFractureAccount) {
  LatticeModel m = plate();
  m.springs.capacity.assign(m.springs.size(), 1e3);
  RuptureRecord r(m, {});
  RuptureState s = r.state(m, {}, 1e-7);
  EXPECT_EQ(s.capacity.data(), m.springs.capacity.data());  // the model's own capacities
  const std::size_t before = r.breaks().size();
  s.breaks->push_back({0.0, 5, 1.2e3, 2.5e-3});
  s.broken[5] = 1;
  s.breaks->push_back({0.0, 9, 1.1e3, 1.5e-3});
  s.broken[9] = 1;
  EnergyAccounts energy;
  energy.fracture_energy = 1e-3;
  r.account(before, 4.2e-5, energy);
  ASSERT_EQ(r.breaks().size(), 2u);
  EXPECT_EQ(r.breaks()[0].time, 4.2e-5);
  EXPECT_EQ(r.breaks()[1].time, 4.2e-5);
  EXPECT_DOUBLE_EQ(energy.fracture_energy, 1e-3 + 2.5e-3 + 1.5e-3);
  EXPECT_EQ(r.broken_count(), 2u);
  EXPECT_EQ(r.damage(m.springs, 5), 1.0);
  EXPECT_EQ(r.damage(m.springs, 6), 0.0);
}

TEST(RuptureRecord, SofteningSpringsNeedACapacityAndACriticalElongationEach) {
  LatticeModel m = plate();
  m.springs.capacity.assign(m.springs.size(), 1e3);
  m.springs.critical_elongation.assign(m.springs.size() - 1, 1e-4);
  EXPECT_THROW(RuptureRecord(m, {}), std::invalid_argument);
  m.springs.critical_elongation.push_back(1e-4);
  const RuptureRecord softening(m, {});
  EXPECT_TRUE(softening.softening());
  EXPECT_EQ(softening.peak_elongation().size(), m.springs.size());
}
