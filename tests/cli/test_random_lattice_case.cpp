// A plate on a random lattice (lattice.kind = "random"), through the case
// layer and the real command: triangle_springs on the random triangles is the
// linear-triangle FEM on the same triangles, a P-wave runs at the continuum's
// speed, the same seed gives the same run to the bit, and what is not yet
// defined on a random lattice is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "latdem_io/case_setup.hpp"
#include "support/cli.hpp"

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

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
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
    double worst = 0.0, largest = 0.0;
    for (int s = 1; s <= 1500; ++s) {
      dem.step();
      fem.step();
      if (s % 100 != 0) continue;
      for (std::size_t n = 0; n < dem_case.lattice.node_count(); ++n) {
        worst = std::max(worst, norm(dem.displacement()[n] - fem.displacement()[n]));
        largest = std::max(largest, norm(dem.displacement()[n]));
      }
    }
    EXPECT_GT(largest, 1e-4);
    EXPECT_LT(worst, 1e-10 * largest) << "nu = " << nu;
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
  refused(random_plate("", "[fracture]\nstrength = 1e6\n"), "fracture", "not yet defined on a random lattice");
  std::string coarse = random_plate();
  coarse.replace(coarse.find("spacing = 0.005"), 15, "spacing = 0.08");
  refused(coarse, "lattice.spacing", "at most half the plate's smaller side");
}
