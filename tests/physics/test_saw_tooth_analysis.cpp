// Softening triangle springs solved statically (solver = "static",
// docs/statics.md, "Softening by saw-tooth"): each spring's curve a
// saw-tooth of linear teeth (fracture/saw_tooth.hpp), one tooth an event.
// A tooth is a change of the secant stiffness that the kept factor takes by
// an update, the same u as the secant stiffness solved afresh; a bar pulled
// apart across a prescribed straight crack takes G_F per unit area at L and
// L/2 with every curve and number of teeth, and its peak approaches the
// slow dynamic run's as the teeth grow in number.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/static_equilibrium.hpp"
#include "latdem_io/run/case_run.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/softening_bar.hpp"

using namespace latdem;

namespace {

/// The softening bar (support/softening_bar.hpp) at spacing L, by sequentially
/// linear analysis (or another solver): the top pulled 10 um at the end time.
std::string bar(double L, int seed, const std::string& curve, const std::string& bottom_ux = "free",
                const std::string& solver = "static") {
  return test::softening_bar_case({.spacing = L,
                                   .seed = seed,
                                   .curve = curve,
                                   .solver = solver,
                                   .time = "dt = \"auto\"\nend_time = 2e-4\n",
                                   .bottom_ux = bottom_ux,
                                   .extra = "[stop]\nbreaks = 100000\n"});
}

struct Analysed {
  double fracture_per_area = 0.0;  ///< J/m^2
  double peak_stress = 0.0;        ///< the top's largest pull over the bar's section, Pa
  std::int64_t events = 0;
  std::size_t breaks = 0;
  std::string stop;
};

Analysed analyse(double L, int seed, const std::string& curve, const std::vector<std::string>& overrides = {}) {
  const io::CaseSpec spec = io::parse_case(bar(L, seed, curve), "bar.toml", overrides);
  io::CaseRun run(spec, io::build_case(spec), {.keep_history = true});
  while (!run.stop_reason() && run.simulation().steps_done() < run.planned_steps()) run.step();
  if (run.stop_reason()) run.finish_early();
  const std::vector<std::string>& columns = run.history_columns();
  const auto top_Ry = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "top_Ry") - columns.begin());
  const std::vector<double>& rows = run.history_rows();
  Analysed a;
  for (std::size_t k = 1; k < rows.size() / columns.size(); ++k)
    a.peak_stress =
        std::max(a.peak_stress, -rows[k * columns.size() + top_Ry] / (test::kBarWidth * test::kBarThickness));
  const Simulation& sim = run.simulation();
  a.fracture_per_area = sim.fracture_energy() / (test::kBarWidth * test::kBarThickness);
  a.events = sim.steps_done();
  a.breaks = sim.breaks().size();
  a.stop = run.stop_reason().value_or("");
  return a;
}

}  // namespace

TEST(SawToothAnalysis, ASoftenedSpringByUpdatingTheFactorIsTheSecantStiffnessSolvedAfresh) {
  // Springs across the middle take teeth of every depth, some break, and
  // some at the pulled wall too: each a rank <= 8 update of the kept factor
  // (its spring's s^2 K and its coupling pairs' s s_l M), against the
  // secant stiffness of those scales assembled and solved from scratch.
  const io::CaseSpec spec = io::parse_case(bar(0.002, 3, "linear", "fixed"), "bar.toml");
  const io::BuiltCase built = io::build_case(spec);
  const LatticeModel& model = built.setup.model;
  ASSERT_TRUE(model.triangle_damage.has_value());
  const double t = static_cast<double>(built.steps) * built.setup.dt;
  StaticEquilibrium updated(model, built.setup.walls, built.setup.loads, {}, t);
  std::vector<double> scale(model.springs.size(), 1.0);
  std::size_t changed = 0;
  const std::vector<NodeId>& top = built.setup.walls[1].nodes;
  const auto on_top = [&](NodeId n) { return std::find(top.begin(), top.end(), n) != top.end(); };
  for (std::size_t e = 0; e < model.springs.size(); ++e) {
    const Vec2 a = model.reference_position[model.springs.node_i[e]],
               b = model.reference_position[model.springs.node_j[e]];
    const bool across = (a.y - 0.5 * test::kBarHeight) * (b.y - 0.5 * test::kBarHeight) < 0.0;
    const bool at_top = on_top(model.springs.node_i[e]) != on_top(model.springs.node_j[e]) && e % 5 == 0;
    if (!across && !at_top) continue;
    // Twice for some: a tooth after a tooth.
    for (const double s : {0.7, changed % 3 == 0 ? 0.0 : 0.3 + 0.01 * static_cast<double>(changed % 7)}) {
      updated.set_spring_scale(static_cast<SpringId>(e), s);
      scale[e] = s;
    }
    ++changed;
  }
  ASSERT_GE(changed, 10u);
  EXPECT_EQ(updated.factorisations(), 1u) << "every tooth was an update";
  EXPECT_EQ(updated.updates(), 2 * changed);
  std::vector<PrescribedComponent> held;
  for (const RigidWall& wall : built.setup.walls) {
    const WallMotion motion = wall_motion_at(wall, t);
    for (const NodeId n : wall.nodes) {
      if (wall.ux) held.push_back({n, 0, motion.value.x});
      if (wall.uy) held.push_back({n, 1, motion.value.y});
    }
  }
  const std::vector<Vec2> fresh =
      solve_linear_static(assemble_secant_stiffness(model, scale), held, std::vector<Vec2>(model.node_count()));
  double worst = 0.0, largest = 0.0;
  for (std::size_t n = 0; n < fresh.size(); ++n) {
    worst = std::max(worst, norm(updated.displacement()[n] - fresh[n]));
    largest = std::max(largest, norm(fresh[n]));
  }
  EXPECT_LT(worst, 1e-10 * largest);
  for (std::size_t e = 0; e < scale.size(); ++e) ASSERT_EQ(updated.tension_scale()[e], scale[e]);
}

TEST(SawToothAnalysis, AStraightCrackTakesGfPerUnitAreaAtLAndHalfL) {
  const Analysed coarse = analyse(0.002, 1, "linear"), fine = analyse(0.001, 1, "linear");
  RecordProperty("G_over_GF_L2mm", fmt::format("{:.4f}", coarse.fracture_per_area / test::kBarFractureEnergy));
  RecordProperty("G_over_GF_L1mm", fmt::format("{:.4f}", fine.fracture_per_area / test::kBarFractureEnergy));
  // Each spring that breaks takes exactly its share e of G_F (its jumps'
  // releases); the band's springs that soften and then unload add 1-8 %
  // (more at L/2, whose band holds more of them), the dynamic law's 0-3 %.
  for (const Analysed& a : {coarse, fine}) {
    EXPECT_NE(a.stop.find("come apart"), std::string::npos) << a.stop;
    EXPECT_NEAR(a.fracture_per_area / test::kBarFractureEnergy, 1.0, 0.1);
    // Teeth, not one break an event: most events soften a spring.
    EXPECT_GT(static_cast<double>(a.events), 5.0 * static_cast<double>(a.breaks));
  }
  EXPECT_NEAR(fine.fracture_per_area / coarse.fracture_per_area, 1.0, 0.1);
  EXPECT_NEAR(fine.peak_stress / coarse.peak_stress, 1.0, 0.05);
}

TEST(SawToothAnalysis, ApproachesTheSlowDynamicRunsPeakAsTheTeethGrowInNumber) {
  // The same bar pulled at 0.01 m/s with damping (its peak, 1.27 f_t: the
  // stronger bar about the band holds the crack's springs back, is the
  // same at 0.002 m/s to 0.4 %). Each tooth's jump drops the force by rho
  // of the peak (0.3 at 10 teeth, 0.09 at 40): the saw-tooth's peak comes
  // short of the curve's by about rho / 4, and less as the teeth grow.
  const io::CaseSpec spec = io::parse_case(bar(0.002, 1, "linear", "free", "dem"), "bar.toml",
                                           {"time.end_time=0.015", "time.damping=1000.0", "time.safety=0.3",
                                            "walls[1].uy.velocity=0.01", "stop.breaks=100000"});
  const io::BuiltCase built = io::build_case(spec);
  Simulation sim(built.setup);
  double dynamic_peak = 0.0;
  for (std::int64_t n = 1; n <= built.steps; ++n) {
    sim.step(false);
    dynamic_peak = std::max(dynamic_peak, -sim.wall_reaction(1).y / (test::kBarWidth * test::kBarThickness));
  }
  ASSERT_GT(sim.breaks().size(), 30u) << "pulled apart";
  const Analysed ten = analyse(0.002, 1, "linear", {"fracture.teeth=10"});
  const Analysed forty = analyse(0.002, 1, "linear", {"fracture.teeth=40"});
  RecordProperty("dynamic_peak_over_ft", fmt::format("{:.4f}", dynamic_peak / test::kBarTensileStrength));
  RecordProperty("teeth10_over_dynamic", fmt::format("{:.4f}", ten.peak_stress / dynamic_peak));
  RecordProperty("teeth40_over_dynamic", fmt::format("{:.4f}", forty.peak_stress / dynamic_peak));
  EXPECT_LT(ten.peak_stress, forty.peak_stress);
  EXPECT_LT(forty.peak_stress, dynamic_peak * 1.01);
  EXPECT_NEAR(forty.peak_stress / dynamic_peak, 1.0, 0.04);
  EXPECT_NEAR(ten.peak_stress / dynamic_peak, 1.0, 0.15);
}

TEST(SawToothAnalysis, EveryCurveTakesGfWithAnyNumberOfTeeth) {
  for (const char* curve : {"bilinear", "exponential"})
    for (const char* teeth : {"4", "20"}) {
      const Analysed a = analyse(0.002, 2, curve, {fmt::format("fracture.teeth={}", teeth)});
      RecordProperty(fmt::format("G_over_GF_{}_{}", curve, teeth),
                     fmt::format("{:.4f}", a.fracture_per_area / test::kBarFractureEnergy));
      EXPECT_NEAR(a.fracture_per_area / test::kBarFractureEnergy, 1.0, 0.1) << curve << " teeth " << teeth;
    }
}
