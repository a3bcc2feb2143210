// solver = "static" (dem/static_equilibrium.hpp, docs/statics.md): the
// lattice's equilibrium at the end time, against the closed form of a bar
// pulled between rollers, against the FEM reference's static solution on the
// same nodes, and against the end state of the damped dynamic run it
// replaces.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/static_equilibrium.hpp"
#include "latdem_fem/fem_model.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/run/case_run.hpp"
#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

namespace {

constexpr double kE = 30e9, kNu = 0.2, kThickness = 0.01;  ///< Pa, -, m
constexpr double kWidth = 0.04, kHeight = 0.08;            ///< m
constexpr double kPull = 4e-6;                             ///< m: the top's displacement at the end

/// A bar on a random lattice between rollers (the bottom's uy held, the top's
/// pulled to kPull at the end time, and on to end_displacement), no ux held anywhere.
std::string bar(const std::string& solver, unsigned seed, double end_displacement = kPull) {
  return fmt::format(
      "solver = \"{}\"\n"
      "[plate]\nlength = {}\nheight = {}\nthickness = {}\n"
      "[lattice]\nkind = \"random\"\nspacing = 0.004\nseed = {}\n"
      "[material]\nyoungs_modulus = {}\npoisson_ratio = {}\ndensity = 2400.0\n"
      "[springs]\nmodel = \"triangle_springs\"\n"
      "[time]\ndt = \"auto\"\nend_time = 4e-4\n"
      "[[walls]]\nname = \"bottom\"\nnodes = \"bottom\"\nux = \"free\"\nuy = \"fixed\"\n"
      "[[walls]]\nname = \"top\"\nnodes = \"top\"\nux = \"free\"\n"
      "uy = {{ velocity = 0.01, end_displacement = {} }}\n",
      solver, kWidth, kHeight, kThickness, seed, kE, kNu, end_displacement);
}

/// Runs a sequentially linear analysis's events (its steps) to its [stop]
/// or its planned last, as the command line's driver does.
void run_events(io::CaseRun& run) {
  while (!run.stop_reason() && run.simulation().steps_done() < run.planned_steps()) run.step();
  if (run.stop_reason()) run.finish_early();
}

io::CaseRun run_without_files(const std::string& text) {
  const io::CaseSpec spec = io::parse_case(text, "case.toml");
  return io::CaseRun(spec, io::build_case(spec), {});
}

}  // namespace

TEST(StaticEquilibrium, ABarBetweenRollersIsUniaxialStressToRoundOffOnAnyRandomLattice) {
  // triangle_springs are exact for a uniform strain: u_y = eps y, u_x = -nu
  // eps (x - x_c) with the centre of mass x_c at rest, and the pull E eps W s.
  const double eps = kPull / kHeight;
  for (const unsigned seed : {1u, 2u, 3u}) {
    io::CaseRun run = run_without_files(bar("static", seed));
    Simulation& sim = run.simulation();
    ASSERT_EQ(sim.steps_done(), run.planned_steps());
    const auto u = sim.displacement();
    const auto& X = sim.model().reference_position;
    double mass = 0.0, x_c = 0.0, mean_ux = 0.0;
    for (std::size_t n = 0; n < u.size(); ++n) {
      mass += sim.model().mass[n];
      x_c += sim.model().mass[n] * X[n].x;
      mean_ux += sim.model().mass[n] * u[n].x;
    }
    x_c /= mass;
    EXPECT_LT(std::abs(mean_ux / mass), 1e-12 * kPull) << "the centre of mass moved along x";
    double worst = 0.0;
    for (std::size_t n = 0; n < u.size(); ++n) {
      worst = std::max(worst, std::abs(u[n].y - eps * X[n].y));
      worst = std::max(worst, std::abs(u[n].x + kNu * eps * (X[n].x - x_c)));
    }
    EXPECT_LT(worst, 1e-12 * kPull) << "seed " << seed;  // measured: 4-8e-15
    const double pull = kE * eps * kWidth * kThickness;
    EXPECT_NEAR(-sim.wall_reaction(1).y, pull, 1e-9 * pull) << "seed " << seed;
    EXPECT_NEAR(sim.wall_reaction(0).y, pull, 1e-9 * pull) << "seed " << seed;
    // At rest, the walls' work the stored energy (Clapeyron).
    EXPECT_NEAR(sim.elastic_energy(), 0.5 * pull * kPull, 1e-9 * pull * kPull);
    EXPECT_EQ(sim.external_work(), sim.elastic_energy());
    EXPECT_EQ(sim.kinetic_energy(), 0.0);
  }
}

TEST(StaticEquilibrium, IsTheFemReferencesStaticSolutionOnTheSameNodes) {
  // The plate with a hole (Kirsch) at 4 mm: the lattice's solve against
  // K_fem of the linear triangles on its nodes, with the same walls.
  const io::CaseSpec spec = io::load_case(LATDEM_SOURCE_DIR "/cases/plate-with-hole.toml",
                                          {"solver=static", "time.damping=0", "lattice.spacing=0.004"});
  io::BuiltCase built = io::build_case(spec);
  const Triangulation lattice = built.lattice;
  const NodeSet bottom = built.node_sets.at("bottom"), top = built.node_sets.at("top");
  io::CaseRun run(spec, std::move(built), {});
  const Simulation& sim = run.simulation();
  const double t = sim.time(), d = 2e-5;  // the wall reaches 20 um before the end
  std::vector<PrescribedComponent> held;
  for (const NodeId n : bottom) held.push_back({n, 1, 0.0});
  for (const NodeId n : top) held.push_back({n, 1, d});
  held.push_back({0, 0, 0.0});  // then the centre of mass back to x = 0, as the static solve does
  const Eigen::SparseMatrix<double> K_fem =
      fem::LinearTriangleModel::setup(lattice, spec.material, Kinematics::small).assemble_stiffness();
  std::vector<Vec2> u_fem = solve_linear_static(K_fem, held, std::vector<Vec2>(lattice.node_count()));
  double mass = 0.0, moment = 0.0;
  for (std::size_t n = 0; n < u_fem.size(); ++n) {
    mass += sim.model().mass[n];
    moment += sim.model().mass[n] * u_fem[n].x;
  }
  for (Vec2& x : u_fem) x.x -= moment / mass;
  ASSERT_GT(t, 0.0);
  double worst = 0.0;
  for (std::size_t n = 0; n < u_fem.size(); ++n) worst = std::max(worst, norm(sim.displacement()[n] - u_fem[n]));
  EXPECT_LT(worst, 1e-12 * d);  // measured: 4e-15
}

TEST(StaticEquilibrium, IsTheEndStateOfTheDampedDynamicRunWithinThatRunsOwnImbalance) {
  // cases/plate-with-hole.toml at 4 mm: the wall reaches 20 um at 2 ms and
  // holds, damping 4000/s; the dynamic run's end is static only to about
  // 1e-4 (its top and bottom reactions differ by that much).
  const std::vector<std::string> coarse = {"lattice.spacing=0.004"};
  std::vector<std::string> statics = coarse;
  statics.insert(statics.end(), {"solver=static", "time.damping=0"});
  const io::CaseSpec dynamic_spec = io::load_case(LATDEM_SOURCE_DIR "/cases/plate-with-hole.toml", coarse);
  io::CaseRun dynamic(dynamic_spec, io::build_case(dynamic_spec), {});
  while (dynamic.simulation().steps_done() < dynamic.planned_steps()) dynamic.step();
  const io::CaseSpec static_spec = io::load_case(LATDEM_SOURCE_DIR "/cases/plate-with-hole.toml", statics);
  io::CaseRun run(static_spec, io::build_case(static_spec), {});
  const Simulation &a = dynamic.simulation(), &b = run.simulation();
  const double Ry = b.wall_reaction(0).y;
  EXPECT_NEAR(b.wall_reaction(1).y, -Ry, 1e-9 * Ry) << "the static state is in balance";
  const double imbalance = std::abs(a.wall_reaction(0).y + a.wall_reaction(1).y) / Ry;
  EXPECT_LT(imbalance, 1e-3);
  EXPECT_NEAR(a.wall_reaction(0).y, Ry, 3.0 * std::max(imbalance, 1e-5) * Ry);
  double worst = 0.0, largest = 0.0;
  for (std::size_t n = 0; n < b.displacement().size(); ++n) {
    worst = std::max(worst, norm(a.displacement()[n] - b.displacement()[n]));
    largest = std::max(largest, norm(b.displacement()[n]));
  }
  EXPECT_LT(worst, 5e-4 * largest);  // measured: 9e-5, with a reaction 1.1e-4 off and an imbalance of 2.5e-4
}

TEST(StaticEquilibrium, WallsThatLeaveARotationFreeAreRefused) {
  // Rollers at the bottom and a pull at the top hold no x: a balanced load
  // is fine there (the first test). Particles held in x and y around one
  // point, with a pull at the top, leave the rotation about it free.
  const std::string rotating = fmt::format(
      "solver = \"static\"\n"
      "[plate]\nlength = {}\nheight = {}\nthickness = {}\n"
      "[lattice]\nkind = \"random\"\nspacing = 0.004\nseed = 1\n"
      "[material]\nyoungs_modulus = {}\npoisson_ratio = {}\ndensity = 2400.0\n"
      "[time]\ndt = \"auto\"\nend_time = 4e-4\n"
      "[node_sets]\npin = {{ circle = {{ centre = [0.0, 0.0], radius = 0.0001 }} }}\n"
      "[[walls]]\nname = \"pin\"\nnodes = \"pin\"\nux = \"fixed\"\nuy = \"fixed\"\n"
      "[[loads]]\nname = \"pull\"\nnodes = \"top\"\nforce = [0.0, 1.0]\n",
      kWidth, kHeight, kThickness, kE, kNu);
  try {
    (void)run_without_files(rotating);
    ADD_FAILURE() << "a lattice held at one point was solved";
  } catch (const io::CaseError& e) {
    EXPECT_EQ(e.key(), "walls");
    EXPECT_NE(std::string(e.what()).find("rotation"), std::string::npos) << e.what();
  }
  // And a load along a direction no wall holds has no equilibrium at all.
  const std::string pushed = bar("static", 1) + "[[loads]]\nname = \"push\"\nnodes = \"left\"\nforce = [1.0, 0.0]\n";
  try {
    (void)run_without_files(pushed);
    ADD_FAILURE() << "a lattice pushed along x with no x held was solved";
  } catch (const io::CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("no equilibrium"), std::string::npos) << e.what();
  }
}

TEST(StaticEquilibrium, ABreakByUpdatingTheFactorIsTheSolveWithoutThatSpringFromScratch) {
  // A crack cut spring by spring into the middle of the bar, each break a
  // rank <= 8 update of the factor (the spring, and the couplings or area
  // terms of the triangles it borders): the same u as the stiffness without
  // those springs factorised afresh, for every law whose K a break changes
  // by more than its spring's K n n^T.
  struct Law {
    const char* model;
    bool hex;
  };
  for (const Law law : {Law{"triangle_springs", false}, Law{"central_area", true}, Law{"k1", true}}) {
    std::string text = bar("static", 2);
    if (law.hex)
      text.replace(text.find("kind = \"random\""), text.find("[material]") - text.find("kind = \"random\""),
                   "kind = \"hex\"\nspacing = 0.004\n");
    const io::CaseSpec spec = io::parse_case(text, "case.toml", {fmt::format("springs.model={}", law.model)});
    const io::BuiltCase built = io::build_case(spec);
    const LatticeModel& model = built.setup.model;
    const double t = static_cast<double>(built.steps) * built.setup.dt;
    std::vector<SpringId> crack;  // the springs across y = H/2 within the middle half of the width
    for (std::size_t e = 0; e < model.springs.size(); ++e) {
      const Vec2 a = model.reference_position[model.springs.node_i[e]],
                 b = model.reference_position[model.springs.node_j[e]];
      const double mid_x = 0.5 * (a.x + b.x);
      if ((a.y - 0.5 * kHeight) * (b.y - 0.5 * kHeight) < 0.0 && std::abs(mid_x - 0.5 * kWidth) < 0.25 * kWidth)
        crack.push_back(static_cast<SpringId>(e));
    }
    ASSERT_GE(crack.size(), 4u) << law.model;
    // And three springs from the pulled wall's particles into the bar: their
    // breaks change the right-hand side K_fp u_p too.
    const std::vector<NodeId>& top = built.setup.walls[1].nodes;
    const auto on_top = [&](NodeId n) { return std::find(top.begin(), top.end(), n) != top.end(); };
    for (std::size_t e = 0, taken = 0; e < model.springs.size() && taken < 3; ++e)
      if (on_top(model.springs.node_i[e]) != on_top(model.springs.node_j[e])) {
        crack.push_back(static_cast<SpringId>(e));
        ++taken;
      }
    StaticEquilibrium updated(model, built.setup.walls, built.setup.loads, {}, t);
    for (const SpringId e : crack) updated.break_spring(e);
    EXPECT_EQ(updated.factorisations(), 1u) << law.model << ": every break was an update";
    EXPECT_EQ(updated.updates(), crack.size()) << law.model;
    const std::vector<Vec2> fresh = static_equilibrium(model, built.setup.walls, built.setup.loads, crack, t);
    const std::vector<Vec2> intact = static_equilibrium(model, built.setup.walls, built.setup.loads, {}, t);
    double worst = 0.0, largest = 0.0, opened = 0.0;
    for (std::size_t n = 0; n < fresh.size(); ++n) {
      worst = std::max(worst, norm(updated.displacement()[n] - fresh[n]));
      largest = std::max(largest, norm(fresh[n]));
      opened = std::max(opened, norm(fresh[n] - intact[n]));
    }
    EXPECT_LT(worst, 1e-10 * largest) << law.model;
    EXPECT_GT(opened, 1e-3 * largest) << law.model << ": the crack changes u";
  }
}

TEST(SequentiallyLinear, ABrittleBarBreaksFirstWhereItsMostAlignedSpringReachesFtAndComesApart) {
  // Uniaxial stress sigma along y on triangle_springs strains a spring along
  // n by (sigma / E) c, c = n_y^2 - nu n_x^2 (the lattice's strain is uniform,
  // the first test): the spring of the largest c reaches its strength f_t
  // first, at sigma = f_t / c. Then one spring an event until the bar is apart.
  constexpr double kFt = 3e6;
  for (const unsigned seed : {1u, 2u}) {
    const std::string text =
        bar("static", seed, 1.0) + fmt::format("[fracture]\ntensile_strength = {}\n[stop]\nbreaks = 400\n", kFt);
    const io::CaseSpec spec = io::parse_case(text, "case.toml");
    io::CaseRun run(spec, io::build_case(spec), {.keep_history = true});
    EXPECT_TRUE(run.steps_are_events());
    EXPECT_EQ(run.simulation().steps_done(), 0) << "the events are stepped, not run when built";
    run_events(run);
    Simulation& sim = run.simulation();
    const SpringArrays& s = sim.model().springs;
    double largest = 0.0;
    for (std::size_t e = 0; e < s.size(); ++e)
      largest = std::max(
          largest, s.rest_direction[e].y * s.rest_direction[e].y - kNu * s.rest_direction[e].x * s.rest_direction[e].x);
    ASSERT_TRUE(run.stop_reason().has_value());
    EXPECT_NE(run.stop_reason()->find("come apart"), std::string::npos) << *run.stop_reason() << " seed " << seed;
    // A history row an event (after t = 0's), at its peak; the first at f_t / c.
    const std::vector<std::string>& columns = run.history_columns();
    const auto top_Ry = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "top_Ry") - columns.begin());
    const std::vector<double>& rows = run.history_rows();
    ASSERT_EQ(rows.size(), columns.size() * static_cast<std::size_t>(sim.steps_done() + 1));
    const double first_stress = -rows[columns.size() + top_Ry] / (kWidth * kThickness);
    EXPECT_NEAR(first_stress, kFt / largest, 1e-8 * kFt) << "seed " << seed;
    double peak = 0.0;
    for (std::size_t k = 1; k < rows.size() / columns.size(); ++k)
      peak = std::max(peak, -rows[k * columns.size() + top_Ry]);
    EXPECT_EQ(peak, -rows[columns.size() + top_Ry]) << "a brittle bar in uniaxial stress fails at its first break";
    // One spring an event, in the order of the events.
    const auto& breaks = sim.breaks();
    ASSERT_GE(breaks.size(), 10u);
    EXPECT_EQ(static_cast<std::int64_t>(breaks.size()), sim.steps_done());
    for (std::size_t k = 1; k < breaks.size(); ++k) EXPECT_GE(breaks[k].time, breaks[k - 1].time);
    // What the breaks released is what the walls' work left over, and the
    // bar apart carries nothing to the fixed wall. (The pulled one may feel
    // the broken springs of the piece it carries pushing: the solve leaves
    // broken springs out, the force pass lets them push in contact.)
    EXPECT_NEAR(sim.external_work(), sim.elastic_energy() + sim.fracture_energy(), 1e-12 * sim.external_work());
    EXPECT_LT(std::abs(sim.wall_reaction(0).y), 1e-3 * peak) << "seed " << seed;
  }
}

TEST(SequentiallyLinear, GivesTheSameEventsBitwiseOnOneAndThreeThreads) {
  // The notched beam's first 40 events, brittle on the hex lattice and
  // softening triangle springs by saw-tooth on a random one: the force pass
  // (on threads from the first particle here) and CHOLMOD's factorisation,
  // update and solves (with the reference BLAS) do their sums in an order
  // the thread count does not change.
  const std::vector<std::string> softening = {"lattice.kind=random",
                                              "lattice.seed=2",
                                              "springs.model=triangle_springs",
                                              "material.poisson_ratio=0.2",
                                              "fracture.softening=linear",
                                              "fracture.tensile_strength=3e6",
                                              "defects[0].from=[0.225,-0.001]",
                                              "defects[0].to=[0.225,0.05]"};
  for (const bool soft : {false, true}) {
    const auto run_on = [&](int threads) {
      omp_set_num_threads(threads);
      std::vector<std::string> overrides = {"solver=static", "time.damping=0",
                                            soft ? "stop.load_fraction=0.99" : "stop.breaks=40"};
      if (soft) overrides.insert(overrides.end(), softening.begin(), softening.end());
      const io::CaseSpec spec =
          io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/notched-beam-3pb-fracture.toml", overrides);
      io::BuiltCase built = io::build_case(spec);
      built.setup.parallel_from_particles = 0;
      io::CaseRun run(spec, std::move(built), {.keep_history = true});
      while (!run.stop_reason() && run.simulation().steps_done() < 40) run.step();
      omp_set_num_threads(1);
      std::vector<double> breaks;
      for (const auto& b : run.simulation().breaks())
        breaks.insert(breaks.end(), {b.time, static_cast<double>(b.spring), b.energy});
      return std::make_tuple(run.history_rows(), breaks, run.simulation().steps_done());
    };
    const auto one = run_on(1), three = run_on(3);
    EXPECT_EQ(std::get<2>(one), 40) << "softening " << soft;
    if (!soft) EXPECT_EQ(std::get<1>(one).size(), 3u * 40u);
    EXPECT_EQ(std::get<0>(one), std::get<0>(three)) << "history rows, softening " << soft;
    EXPECT_EQ(std::get<1>(one), std::get<1>(three)) << "break log, softening " << soft;
  }
}
