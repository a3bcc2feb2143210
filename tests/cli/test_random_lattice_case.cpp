// A plate on a random lattice (lattice.kind = "random"), through the case
// layer and the real command: triangle_springs on the random triangles is the
// linear-triangle FEM on the same triangles, a P-wave runs at the continuum's
// speed, the same seed gives the same run to the bit, and what is not yet
// defined on a random lattice is refused by name.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "latdem/dem/simulation.hpp"
#include "latdem/fracture/fracture_energy.hpp"
#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/cli.hpp"
#include "support/energy_balance.hpp"
#include "support/files.hpp"
#include "support/side_by_side.hpp"

using latdem::test::read_file;

using namespace latdem;
namespace fs = std::filesystem;

namespace {

/// The Section 4 plate on a random lattice of mean spacing 5 mm.
std::string random_plate(const std::string& extra_lattice = "", const std::string& extra = "") {
  return "[plate]\nlength = 0.4\nheight = 0.1\nthickness = 0.01\n"
         "[lattice]\nkind = \"random\"\nspacing = 0.005\nseed = 7\n" +
         extra_lattice +
         "[material]\nyoungs_modulus = 17.1e9\npoisson_ratio = 0.25\ndensity = 2500.0\n"
         "[springs]\nmodel = \"triangle_springs\"\n"
         "[time]\ndt = 2e-7\nsteps = 1500\n"
         "[[walls]]\nname = \"AB\"\nnodes = \"left\"\nux = \"fixed\"\nuy = \"fixed\"\n"
         "[[walls]]\nname = \"CD\"\nnodes = \"right\"\nux = { velocity = -1.0, end_displacement = -2e-3 }\n"
         "uy = \"fixed\"\n"
         "[[probes]]\nname = \"E\"\nat = [0.2, 0.1]\non = \"top\"\n" +
         extra;
}

io::BuiltCase built(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return io::build_case(io::parse_case(text, "random.toml", overrides));
}

}  // namespace

TEST(RandomLatticeCase, EdgesAreTheNodesOnTheRectanglesSides) {
  const io::BuiltCase b = built(random_plate());
  const auto& x = b.lattice.position;
  for (NodeId n : b.node_sets.at("left")) EXPECT_EQ(x[n].x, 0.0);
  for (NodeId n : b.node_sets.at("right")) EXPECT_EQ(x[n].x, 0.4);
  for (NodeId n : b.node_sets.at("top")) EXPECT_EQ(x[n].y, 0.1);
  // Every node on a side is in its set (and no other node is).
  std::size_t on_left = 0;
  for (const Vec2& p : x) on_left += p.x == 0.0;
  EXPECT_EQ(b.node_sets.at("left").size(), on_left);
  EXPECT_GT(on_left, 15u);  // 0.1 m at about 5 mm
  EXPECT_EQ(x[b.probes.front().node].y, 0.1);
  EXPECT_NEAR(x[b.probes.front().node].x, 0.2, 0.005);
}

TEST(RandomLatticeCase, TriangleSpringsAreTheFemOnTheSameRandomTriangles) {
  // Same nodes, same lumped masses (a third of each triangle), same
  // stiffness matrix element by element: the histories agree to round-off.
  for (const char* nu : {"0.05", "0.45"}) {
    const std::vector<std::string> common = {std::string("material.poisson_ratio=") + nu};
    auto fem_overrides = common;
    fem_overrides.push_back("solver=fem");
    const io::BuiltCase dem_case = built(random_plate(), common);
    Simulation dem(dem_case.setup);
    Simulation fem(built(random_plate(), fem_overrides).setup);
    const test::SideBySide r = test::run_side_by_side(dem, fem, 1500, 100);
    EXPECT_GT(r.largest_displacement, 1e-4);
    EXPECT_LT(r.worst_displacement, 1e-10 * r.largest_displacement) << "nu = " << nu;
    EXPECT_LT(r.worst_reaction, 1e-10 * r.largest_reaction) << "nu = " << nu;
  }
}

TEST(RandomLatticeCase, APWaveRunsAtTheContinuumSpeed) {
  // A strip on rollers pushed at one end: uniaxial strain, c = sqrt(d11 / rho)
  // (plane stress d11 = E / (1 - nu^2)). The front's arrival at mid-length,
  // from the displacement there (u = v0 (t - D / c) once it has passed).
  const std::string strip =
      "[plate]\nlength = 0.6\nheight = 0.05\nthickness = 0.01\n"
      "[lattice]\nkind = \"random\"\nspacing = 0.004\nseed = 2\n"
      "[material]\nyoungs_modulus = 17.1e9\npoisson_ratio = 0.3\ndensity = 2500.0\n"
      "[springs]\nmodel = \"triangle_springs\"\n[time]\ndt = \"auto\"\nend_time = 1e-4\n"
      "[[walls]]\nname = \"push\"\nnodes = \"left\"\nux = { velocity = 0.01, end_displacement = 1.0 }\n"
      "[[walls]]\nname = \"bottom\"\nnodes = \"bottom\"\nuy = \"fixed\"\n"
      "[[walls]]\nname = \"top\"\nnodes = \"top\"\nuy = \"fixed\"\n";
  const io::BuiltCase b = built(strip);
  Simulation sim(b.setup);
  const double c = std::sqrt(17.1e9 / (1 - 0.09) / 2500.0);
  const auto probe = *nearest_node(b.lattice, b.node_sets.at("all"), {0.3, 0.025});
  const double D = b.lattice.position[probe].x;
  while (sim.time() < 2.0 * D / c) sim.step();
  // The average over the nodes near x = D smooths the lattice's local scatter.
  double u = 0.0;
  int count = 0;
  for (NodeId n = 0; n < b.lattice.node_count(); ++n) {
    if (std::abs(b.lattice.position[n].x - D) < 0.004) {
      u += sim.displacement()[n].x;
      ++count;
    }
  }
  const double arrival = sim.time() - (u / count) / 0.01;
  EXPECT_NEAR(arrival / (D / c), 1.0, 0.02);
}

TEST(RandomLatticeCase, TheSameSeedGivesTheSameRunToTheBitAndAnotherSeedAnotherLattice) {
  latdem::test::TempDir dir("random-case");
  std::ofstream(dir.path() / "random.toml") << random_plate();
  const auto run = [&](const std::string& out, const std::string& extra) {
    const auto r = latdem::test::run_latdem(
        "run random.toml --set time.steps=300 --set output.vtu=false -q --out " + out + " " + extra, dir.path());
    EXPECT_EQ(r.exit_status, 0) << r.output;
    return read_file(dir.path() / out / "history.csv");
  };
  const std::string a = run("a", ""), b = run("b", ""), c = run("c", "--set lattice.seed=8");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // The resolved case names the kind and the seed, and reruns to the same bits.
  const std::string resolved = read_file(dir.path() / "a" / "resolved-case.toml");
  EXPECT_NE(resolved.find("kind = 'random'"), std::string::npos) << resolved;
  EXPECT_NE(resolved.find("seed = 7"), std::string::npos) << resolved;
  const auto again = latdem::test::run_latdem("run a/resolved-case.toml -q --out again", dir.path());
  ASSERT_EQ(again.exit_status, 0) << again.output;
  EXPECT_EQ(read_file(dir.path() / "again" / "history.csv"), a);
}

TEST(RandomLatticeCase, WhatARandomLatticeCannotTakeIsRefusedByName) {
  latdem::test::TempDir dir("random-bad");
  const auto refused = [&](const std::string& text, const std::string& key, const std::string& words) {
    std::ofstream(dir.path() / "bad.toml") << text;
    const auto r = latdem::test::run_latdem("run bad.toml --out out", dir.path());
    EXPECT_EQ(r.exit_status, 2) << r.output;
    EXPECT_NE(r.output.find("latdem: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << "nothing is written";
  };
  refused(random_plate("subdivisions = 80\n"), "lattice.subdivisions", "has no rows");
  refused(random_plate("boundary = \"paper\"\n"), "lattice.boundary", "third of each");
  refused(random_plate("seed = -1\n").replace(random_plate().find("seed = 7\n"), 9, ""), "lattice.seed", ">= 0");
  std::string k1 = random_plate();
  k1.replace(k1.find("\"triangle_springs\""), 18, "\"k1\"");
  refused(k1, "springs.model", "use \"triangle_springs\"");
  refused(random_plate("", "[[defects]]\nkind = \"hole\"\ncentre = [0.1, 0.05]\nradius = 0.01\n"), "defects[0]",
          "cut a disc from the [domain] instead");
  std::string coarse = random_plate();
  coarse.replace(coarse.find("spacing = 0.005"), 15, "spacing = 0.08");
  refused(coarse, "lattice.spacing", "at most half the plate's smaller side");
}

TEST(RandomLatticeCase, TheShippedSpecimensBuildWithTheirBoundaryParts) {
  const std::string cases = std::string(LATDEM_SOURCE_DIR) + "/cases/";
  // Brazilian disc: the platens' arcs hold the disc's boundary nodes within
  // 2.5 degrees of its poles, a node exactly at each pole among them.
  const io::BuiltCase disc = io::build_case(io::load_case(cases + "brazilian-disc.toml"));
  for (const char* arc : {"top_arc", "bottom_arc"}) {
    const NodeSet& set = disc.node_sets.at(arc);
    EXPECT_GE(set.size(), 3u) << arc;
    bool pole = false;
    for (NodeId n : set) {
      const Vec2 p = disc.lattice.position[n];
      EXPECT_NEAR(norm(p), 0.05, 1e-12) << arc;
      EXPECT_LT(std::abs(p.x), 0.05 * std::sin(2.5 * M_PI / 180) + 1e-12) << arc;
      pole |= p.x == 0.0;
    }
    EXPECT_TRUE(pole) << arc;
  }
  // Notched beam: no spring crosses the notch, and the supports and the load
  // point are the few boundary nodes where the case puts them.
  const io::BuiltCase beam = io::build_case(io::load_case(cases + "notched-beam-3pb.toml"));
  const auto& x = beam.lattice.position;
  for (std::size_t e = 0; e < beam.lattice.spring_count(); ++e) {
    const Vec2 a = x[beam.lattice.spring_i[e]], c = x[beam.lattice.spring_j[e]];
    const bool crosses = (a.x < 0.199 && c.x > 0.201) || (c.x < 0.199 && a.x > 0.201);
    EXPECT_FALSE(crosses && std::max(a.y, c.y) < 0.05) << "spring " << e << " bridges the notch";
  }
  for (const char* set : {"left_support", "right_support", "load_point"}) {
    EXPECT_GE(beam.node_sets.at(set).size(), 1u) << set;
    EXPECT_LE(beam.node_sets.at(set).size(), 4u) << set;
  }
  // Plate with a hole: the hole's nodes are on its circle.
  const io::BuiltCase plate = io::build_case(io::load_case(cases + "plate-with-hole.toml"));
  EXPECT_GE(plate.node_sets.at("hole").size(), 32u);
  for (NodeId n : plate.node_sets.at("hole"))
    EXPECT_NEAR(norm(plate.lattice.position[n] - Vec2{0.1, 0.1}), 0.01, 1e-12);
}

TEST(RandomLatticeCase, ADomainReadsBackFromTheResolvedCase) {
  const std::string file = std::string(LATDEM_SOURCE_DIR) + "/cases/notched-beam-3pb.toml";
  const io::CaseSpec first = io::load_case(file, {"lattice.spacing=0.005"});
  const io::BuiltCase b = io::build_case(first);
  const io::CaseSpec again = io::parse_case(io::resolved_case_toml(first, b), "resolved-case.toml");
  const io::BuiltCase rebuilt = io::build_case(again);
  ASSERT_EQ(rebuilt.lattice.node_count(), b.lattice.node_count());
  for (std::size_t n = 0; n < b.lattice.node_count(); ++n) {
    EXPECT_EQ(rebuilt.lattice.position[n].x, b.lattice.position[n].x);
    EXPECT_EQ(rebuilt.lattice.position[n].y, b.lattice.position[n].y);
  }
  EXPECT_EQ(rebuilt.lattice.triangle_nodes, b.lattice.triangle_nodes);
  EXPECT_EQ(rebuilt.node_sets, b.node_sets);
}

TEST(RandomLatticeCase, BadGeometryIsRefusedByName) {
  latdem::test::TempDir dir("random-geometry");
  const std::string head =
      "[plate]\nthickness = 0.01\n[lattice]\nkind = \"random\"\nspacing = 0.005\n"
      "[material]\nyoungs_modulus = 17.1e9\npoisson_ratio = 0.25\ndensity = 2500.0\n"
      "[springs]\nmodel = \"triangle_springs\"\n[time]\ndt = \"auto\"\nsteps = 10\n";
  const auto refused = [&](const std::string& domain, const std::string& key, const std::string& words) {
    std::ofstream(dir.path() / "bad.toml") << head << domain;
    const auto r = latdem::test::run_latdem("run bad.toml --out out", dir.path());
    EXPECT_EQ(r.exit_status, 2) << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
  };
  const std::string square = "[[domain.parts]]\nkind = \"rectangle\"\nmin = [0, 0]\nmax = [0.1, 0.1]\n";
  refused("[[domain.parts]]\nkind = \"polygon\"\nvertices = [[0, 0], [0.1, 0.1], [0.1, 0], [0, 0.1]]\n",
          "domain.parts[0]", "not simple");
  refused(square + "[[domain.parts]]\nkind = \"disc\"\ncentre = [0.5, 0.5]\nradius = 0.01\ncut = true\n",
          "domain.parts[1]", "outside");
  refused("[[domain.parts]]\nkind = \"disc\"\ncentre = [0.5, 0.5]\nradius = 0.01\ncut = true\n", "domain.parts[0].cut",
          "must add");
  refused(
      square + "[[domain.parts]]\nkind = \"notch\"\nfrom = [-0.1, 0.05]\nto = [0.2, 0.05]\nwidth = 0.3\ncut = true\n",
      "domain", "empty");
  refused(square + "[[domain.parts]]\nkind = \"triangle\"\n", "domain.parts[1].kind", "not one of");
  // [plate] gives the thickness only: a length would be ignored.
  std::ofstream(dir.path() / "bad.toml") << "[plate]\nlength = 0.1\n" << head.substr(8) << square;
  const auto r = latdem::test::run_latdem("check bad.toml", dir.path());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("plate.length: with a [domain]"), std::string::npos) << r.output;
  // The regular lattice on a domain is clipped to it: it has no rows.
  std::string hex = head + square;
  hex.replace(hex.find("kind = \"random\"\n"), 16, "");
  hex.replace(hex.find("spacing = 0.005"), 15, "subdivisions = 20");
  std::ofstream(dir.path() / "bad.toml") << hex;
  const auto h = latdem::test::run_latdem("check bad.toml", dir.path());
  EXPECT_EQ(h.exit_status, 2) << h.output;
  EXPECT_NE(h.output.find("lattice.subdivisions"), std::string::npos) << h.output;
  EXPECT_NE(h.output.find("without rows"), std::string::npos) << h.output;
}

TEST(RandomLatticeCase, InitialVelocitiesComeFromTheCaseAndReadBack) {
  const std::string text = random_plate("", "[[initial_velocities]]\nnodes = \"top\"\nvelocity = [0.0, -5.0]\n");
  const io::CaseSpec spec = io::parse_case(text, "impact.toml");
  const io::BuiltCase b = io::build_case(spec);
  ASSERT_EQ(b.setup.initial_velocities.size(), 1u);
  EXPECT_EQ(b.setup.initial_velocities[0].nodes, b.node_sets.at("top"));
  EXPECT_EQ(b.setup.initial_velocities[0].velocity.y, -5.0);
  const std::string resolved = io::resolved_case_toml(spec, b);
  EXPECT_NE(resolved.find("[[initial_velocities]]"), std::string::npos) << resolved;
  EXPECT_EQ(io::parse_case(resolved, "resolved.toml").initial_velocities.at(0).velocity.y, -5.0);
  EXPECT_THROW(io::parse_case(random_plate("", "[[initial_velocities]]\nnodes = \"top\"\n"), "bad.toml"),
               io::CaseError);
}

// Rupture on a random lattice: each spring's capacity is sigma_0 times its
// own cross-section s d_e (d_e = 2 a_e / l_e, which on the regular
// lattice's interior is the paper's A_eff / s), or sqrt(2 K e) from G_F; a
// slit's springs start broken; springs break under a pull, and the energy
// balance kinetic + elastic + fracture = work closes through the breaks.
TEST(RandomLatticeCase, SpringsBreakOnARandomLatticeAndTheBalanceCloses) {
  const std::string pulled =
      "[fracture]\nstrength = 4e6\n"
      "[[defects]]\nkind = \"slit\"\nfrom = [0.15, 0.05]\nto = [0.25, 0.05]\n";
  std::string text = random_plate("", pulled);
  // Pull CD away at 0.2 m/s instead of pushing it.
  text.replace(text.find("velocity = -1.0, end_displacement = -2e-3"), 41, "velocity = 0.2, end_displacement = 1.0");
  io::BuiltCase b = io::build_case(io::parse_case(text, "random-fracture.toml"));
  const auto& cap = b.setup.model.springs.capacity;
  ASSERT_EQ(cap.size(), b.lattice.spring_count());
  const std::vector<double> dual = dual_edge_lengths(b.lattice.position, b.lattice.spring_i, b.lattice.spring_j,
                                                     b.lattice.triangle_nodes, b.lattice.triangle_springs);
  for (std::size_t e = 0; e < cap.size(); ++e) EXPECT_DOUBLE_EQ(cap[e], 4e6 * (0.01 * dual[e])) << e;
  EXPECT_FALSE(b.setup.initially_broken.empty());
  Simulation sim(std::move(b.setup));
  for (int s = 0; s < 6000; ++s) sim.step();
  ASSERT_GT(sim.breaks().size(), 100u);
  // A break takes its spring's (1/2) K h0 h1 and its triangles' couplings'
  // trapezoid (1/2) M_kl (h_k0 h_l1 + h_k1 h_l0), what velocity Verlet's
  // balance needs. Measured 1.3e-4 of the work, velocity Verlet's O(dt^2)
  // through the breaks (credited at the step's end positions instead, the
  // gap was 5.7e-3).
  const double balance = test::energy_balance(sim);
  RecordProperty("balance", fmt::format("{:.3e}", balance / sim.external_work()));
  EXPECT_LT(std::abs(balance), 5e-4 * sim.external_work());

  // With G_F: R = sqrt(2 K e), e = (pi/4) G_F s d_e.
  std::string gf = text;
  gf.replace(gf.find("strength = 4e6"), 14, "fracture_energy = 40.0");
  const io::BuiltCase g = io::build_case(io::parse_case(gf, "random-gf.toml"));
  for (std::size_t e = 0; e < cap.size(); ++e) {
    const double energy = M_PI / 4.0 * 40.0 * 0.01 * dual[e];
    EXPECT_NEAR(g.setup.model.springs.capacity[e], std::sqrt(2.0 * g.setup.model.springs.stiffness_normal[e] * energy),
                1e-12 * g.setup.model.springs.capacity[e]);
  }
}

TEST(RandomLatticeCase, WithoutASpringsTableItTakesTheLawItNeedsAndCheckSaysSo) {
  // k1 is calibrated on the hex lattice's rows; a random lattice left to its
  // default gets triangle_springs, bit for bit the run that names it.
  latdem::test::TempDir dir("random-default-law");
  std::string defaulted = random_plate();
  defaulted.erase(defaulted.find("[springs]\n"), std::string("[springs]\nmodel = \"triangle_springs\"\n").size());
  std::ofstream(dir.path() / "default.toml") << defaulted;
  std::ofstream(dir.path() / "named.toml") << random_plate();
  const auto check = latdem::test::run_latdem("check default.toml", dir.path());
  ASSERT_EQ(check.exit_status, 0) << check.output;
  EXPECT_NE(check.output.find("springs     triangle_springs"), std::string::npos) << check.output;
  EXPECT_NE(check.output.find("springs.model not given: the default on this lattice"), std::string::npos)
      << check.output;
  for (const char* name : {"default", "named"}) {
    const auto r =
        latdem::test::run_latdem(fmt::format("run {}.toml -q --out {} --set time.steps=200", name, name), dir.path());
    ASSERT_EQ(r.exit_status, 0) << r.output;
  }
  EXPECT_EQ(read_file(dir.path() / "default/history.csv"), read_file(dir.path() / "named/history.csv"));
  // The summary says what lattice it was, with no rows of a lattice that has none.
  const std::string summary = read_file(dir.path() / "default/summary.json");
  EXPECT_NE(summary.find("\"kind\": \"random\""), std::string::npos);
  EXPECT_NE(summary.find("\"rows\": null"), std::string::npos);
}

TEST(RandomLatticeCase, ALatticeTooFineForMemoryIsRefusedWithWhatItWouldNeed) {
  // The 100 mm Brazilian disc at 1 um: 1e10 particles. Its domain's disc has
  // 3e5 sides (a sum of that many lazy exact terms once overflowed the stack).
  const auto r =
      latdem::test::run_latdem("check cases/brazilian-disc.toml --set lattice.spacing=1e-6", LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("lattice.spacing: a random lattice of about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("GiB, more than the"), std::string::npos) << r.output;
}

TEST(RandomLatticeCase, ADomainPartAnOverrideBrokeIsReportedAsTheOverrideWithTheDomainsExtent) {
  // The plate-with-hole case's hole grown past the plate by --set: the
  // error is the --set's, not the case file's line, and says how large the domain is.
  const auto r = latdem::test::run_latdem("check cases/plate-with-hole.toml --set 'domain.parts[1].radius=0.5'",
                                          LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("latdem: error: --set domain.parts[1].radius=0.5: domain: domain.parts[1] (cut) leaves "
                          "nothing"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("span [0, 0.2] x [0, 0.2] m"), std::string::npos) << r.output;
}
