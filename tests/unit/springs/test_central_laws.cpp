// What every central law of springs/central_laws.hpp must be, checked for
// each law LATDEM_CENTRAL_LAWS lists (a new law is checked by being listed):
// its forces are minus the gradients of its energies, intact and broken; a
// broken spring never pulls; the rupture criterion, once met, stays met as
// the spring is stretched further; and a break within a still step releases
// what the spring held. The passes' agreement with each other (one slot
// against eight) is checked by the SpringRuns, IndexedSprings and FusedStep
// suites.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "latdem/springs/central_laws.hpp"
#include "latdem/springs/spring_law_parameters.hpp"
#include "latdem/springs/spring_model.hpp"

namespace latdem {
namespace {

constexpr double kStiffness = 3.0e7;  // N/m
constexpr double kCapacity = 1.2e3;   // N: it breaks at h = 4e-5 m

/// The law of one spring with K and R, as a pass would load it.
template <class Law>
Law one_spring() {
  SpringLawParameters p;
  p.stiffness_normal = {kStiffness};
  p.capacity = {kCapacity};
  return Law::template load<true>(p, [](const std::vector<double>& field) { return field[0]; });
}

/// -dE/dh by a central difference, against the force on the i end's
/// direction: F(h) is the tension, so F = dE/dh.
template <class Energy>
double energy_slope(Energy&& energy, double h) {
  const double dh = 1e-9;
  return (energy(h + dh) - energy(h - dh)) / (2 * dh);
}

template <class Law>
void check_law(const std::string& name) {
  SCOPED_TRACE(name);
  const Law law = one_spring<Law>();
  const double h_break = kCapacity / kStiffness;
  for (double h : {-2.0 * h_break, -0.3 * h_break, 0.2 * h_break, 0.9 * h_break}) {
    // Intact and broken, the force is the energy's slope.
    EXPECT_NEAR(law.force(h), energy_slope([&](double x) { return law.energy(x); }, h), 1e-6 * kCapacity);
    EXPECT_NEAR(law.force(h, 1.0), energy_slope([&](double x) { return law.energy(x, 1.0); }, h), 1e-6 * kCapacity);
    // Across rupture with broken = 0 is the intact law, bit for bit.
    EXPECT_EQ(law.force(h, 0.0), law.force(h));
    EXPECT_EQ(law.energy(h, 0.0), law.energy(h));
    // Still, a break releases what the spring held.
    EXPECT_DOUBLE_EQ(law.released_energy(h, h), law.energy(h));
  }
  // A broken spring never pulls, and never holds energy in tension.
  for (double h : {1e-12, 0.5 * h_break, 3.0 * h_break}) {
    EXPECT_LE(law.force(h, 1.0), 0.0);
    EXPECT_EQ(law.energy(h, 1.0), 0.0);
  }
  // The criterion: not below the capacity, and for ever beyond it.
  EXPECT_FALSE(law.breaks(0.99 * h_break));
  for (double stretch : {1.0, 1.01, 2.0, 100.0}) EXPECT_TRUE(law.breaks(stretch * h_break)) << stretch;
  EXPECT_FALSE(law.breaks(-10.0 * h_break));
  // Where springs cannot break, load<false> leaves the capacity out.
  SpringLawParameters elastic;
  elastic.stiffness_normal = {kStiffness};
  const Law unbreakable = Law::template load<false>(elastic, [](const std::vector<double>& field) { return field[0]; });
  EXPECT_EQ(unbreakable.force(0.5 * h_break), law.force(0.5 * h_break));
}

TEST(CentralLaws, EachIsConservativeNeverPullsOnceBrokenAndBreaksForGood) {
#define LATDEM_CHECK_LAW(LAW, NAME) check_law<LAW<double>>(#NAME);
  LATDEM_CENTRAL_LAWS(LATDEM_CHECK_LAW)
#undef LATDEM_CHECK_LAW
}

TEST(CentralLaws, ThePapersLawIsLinearAndBreaksAtItsCapacity) {
  // Eq. 4 and Eq. 25: F = K h, E = K h^2 / 2; the spring breaks when K h = R.
  const auto law = one_spring<BrittleLinearSpring<double>>();
  const double h = 1.7e-5;
  EXPECT_DOUBLE_EQ(law.force(h), kStiffness * h);
  EXPECT_DOUBLE_EQ(law.energy(h), 0.5 * kStiffness * h * h);
  EXPECT_TRUE(law.breaks(kCapacity / kStiffness));
  // Re-contact: in compression a broken spring is the intact one.
  EXPECT_EQ(law.force(-h, 1.0), law.force(-h));
  // The energy a break within a step takes: (1/2) K h0 h1.
  EXPECT_DOUBLE_EQ(law.released_energy(1e-5, 3e-5), 0.5 * kStiffness * 1e-5 * 3e-5);
}

TEST(CentralLaws, EveryModelNamesALawThePassesAreCompiledFor) {
  // The passes index their tables by CentralLaw; a model's law must be one.
  int listed = 0;
#define LATDEM_COUNT_LAW(LAW, NAME) ++listed;
  LATDEM_CENTRAL_LAWS(LATDEM_COUNT_LAW)
#undef LATDEM_COUNT_LAW
  for (const auto& m : spring_models()) {
    EXPECT_GE(static_cast<int>(m.terms.central_law), 0) << m.name;
    EXPECT_LT(static_cast<int>(m.terms.central_law), listed) << m.name;
  }
}

}  // namespace
}  // namespace latdem
