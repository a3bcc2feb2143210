// Quasi-static loading by slow wall motion plus damping must be quasi-static:
// on the plate with a hole (cases/plate-with-hole.toml, coarsened), halving
// the loading rate changes the peak reaction of the pulled edge by less than
// 2 %, and the peak is the static reaction of the same end displacement
// (linear statics on the same lattice) within 2 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

namespace {

const std::string kCase = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-with-hole.toml";
constexpr double kEndDisplacement = 2e-5;  // m, the case's top wall

/// The largest pull of the top wall over a run that ramps its displacement
/// at `velocity` and then holds it for 3 ms.
double peak_top_reaction(double velocity) {
  const double ramp = kEndDisplacement / velocity;
  io::BuiltCase b =
      io::build_case(io::load_case(kCase, {"lattice.spacing=0.004", "walls[1].uy.velocity=" + std::to_string(velocity),
                                           "time.end_time=" + std::to_string(ramp + 3e-3), "output.vtu=false"}));
  const std::size_t top = 1;
  EXPECT_EQ(b.setup.walls[top].name, "top");
  Simulation sim(std::move(b.setup));
  double peak = 0.0;
  for (std::int64_t s = 0; s < b.steps; ++s) {
    sim.step();
    peak = std::max(peak, -sim.wall_reaction(top).y);
  }
  return peak;
}

}  // namespace

TEST(QuasiStatic, HalvingTheLoadingRateChangesThePeakReactionByLessThanTwoPercentAndGivesTheStaticOne) {
  const double fast = peak_top_reaction(0.01);  // the case's rate: 1e-4 strain in 2 ms
  const double slow = peak_top_reaction(0.005);

  // The static reaction: bottom on rollers, top pulled by the end
  // displacement, one corner held in x.
  const io::BuiltCase b = io::build_case(io::load_case(kCase, {"lattice.spacing=0.004"}));
  std::vector<PrescribedComponent> prescribed;
  for (NodeId n : b.node_sets.at("bottom")) prescribed.push_back({n, 1, 0.0});
  for (NodeId n : b.node_sets.at("top")) prescribed.push_back({n, 1, kEndDisplacement});
  prescribed.push_back({b.node_sets.at("bottom").front(), 0, 0.0});
  const std::vector<Vec2> none(b.setup.model.node_count());
  const std::vector<Vec2> u = solve_linear_static(b.setup.model, prescribed, none);
  std::vector<Vec2> f(b.setup.model.node_count());
  compute_lattice_forces(b.setup.model, u, f);
  double pull = 0.0;
  for (NodeId n : b.node_sets.at("top")) pull -= f[n].y;

  RecordProperty("peak_fast_N", std::to_string(fast));
  RecordProperty("peak_slow_N", std::to_string(slow));
  RecordProperty("static_N", std::to_string(pull));
  EXPECT_GT(pull, 0.0);
  EXPECT_LT(std::abs(fast - slow), 0.02 * slow) << "fast " << fast << " N, slow " << slow << " N";
  EXPECT_LT(std::abs(slow - pull), 0.02 * pull) << "slow " << slow << " N, static " << pull << " N";
}
