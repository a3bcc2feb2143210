#pragma once
// A simulation's whole observable state after a run, and the bitwise
// comparison of two of them: the tests that promise the same bits (thread
// counts, the fused step against the step by passes) share it.
#include <gtest/gtest.h>

#include <vector>

#include "latdem/dem/simulation.hpp"

namespace latdem::test {

struct SimulationOutcome {
  std::vector<Vec2> u, v, f, reactions;
  double external_work = 0.0, damping_work = 0.0, elastic_energy = 0.0;
  std::vector<SpringBreak> breaks;
};

inline SimulationOutcome outcome_of(Simulation& sim) {
  SimulationOutcome o{{sim.displacement().begin(), sim.displacement().end()},
                      {sim.velocity().begin(), sim.velocity().end()},
                      {sim.force().begin(), sim.force().end()},
                      {},
                      sim.external_work(),
                      sim.damping_work(),
                      sim.elastic_energy(),
                      sim.breaks()};
  for (std::size_t w = 0; w < sim.walls().size(); ++w) o.reactions.push_back(sim.wall_reaction(w));
  return o;
}

/// Every field equal to the bit (EQ on doubles, no tolerance).
inline void expect_bitwise_equal(const SimulationOutcome& a, const SimulationOutcome& b) {
  ASSERT_EQ(a.u.size(), b.u.size());
  for (std::size_t n = 0; n < a.u.size(); ++n) {
    ASSERT_EQ(a.u[n].x, b.u[n].x) << n;
    ASSERT_EQ(a.u[n].y, b.u[n].y) << n;
    ASSERT_EQ(a.v[n].x, b.v[n].x) << n;
    ASSERT_EQ(a.v[n].y, b.v[n].y) << n;
    ASSERT_EQ(a.f[n].x, b.f[n].x) << n;
    ASSERT_EQ(a.f[n].y, b.f[n].y) << n;
  }
  ASSERT_EQ(a.reactions.size(), b.reactions.size());
  for (std::size_t w = 0; w < a.reactions.size(); ++w) {
    EXPECT_EQ(a.reactions[w].x, b.reactions[w].x);
    EXPECT_EQ(a.reactions[w].y, b.reactions[w].y);
  }
  EXPECT_EQ(a.external_work, b.external_work);
  EXPECT_EQ(a.damping_work, b.damping_work);
  EXPECT_EQ(a.elastic_energy, b.elastic_energy);
  ASSERT_EQ(a.breaks.size(), b.breaks.size());
  for (std::size_t k = 0; k < a.breaks.size(); ++k) {
    ASSERT_EQ(a.breaks[k].spring, b.breaks[k].spring) << k;
    ASSERT_EQ(a.breaks[k].time, b.breaks[k].time) << k;
    ASSERT_EQ(a.breaks[k].force, b.breaks[k].force) << k;
    ASSERT_EQ(a.breaks[k].energy, b.breaks[k].energy) << k;
  }
}

}  // namespace latdem::test
