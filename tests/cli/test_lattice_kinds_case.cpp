// The lattice kinds of a case file beyond the paper's rectangle: the hex
// lattice turned and clipped, and Gmsh meshes read from a file (physical
// groups as node sets) or made from the domain. Through the case layer and
// the real command: what each builds, that the resolved case reads back to
// the same lattice, and every bad input refused by name with exit 2.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/cli.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;
namespace fs = std::filesystem;

namespace {

const std::string kGmshData = std::string(LATDEM_SOURCE_DIR) + "/tests/data/gmsh/";

std::string plate_case(const std::string& lattice, const std::string& walls_on = "left",
                       const std::string& extra = "") {
  return "[plate]\nlength = 0.2\nheight = 0.1\nthickness = 0.01\n"
         "[lattice]\n" +
         lattice +
         "[material]\nyoungs_modulus = 30e9\npoisson_ratio = 0.2\ndensity = 2400.0\n"
         "[springs]\nmodel = \"triangle_springs\"\n"
         "[time]\ndt = \"auto\"\nsteps = 50\n"
         "[[walls]]\nname = \"held\"\nnodes = \"" +
         walls_on + "\"\nux = \"fixed\"\nuy = \"fixed\"\n" + extra;
}

/// A case on tests/data/gmsh/plate_with_hole.msh (1 x 0.5 m, hole r = 0.1 m).
std::string mesh_case(const std::string& file, const std::string& walls_on = "left", const std::string& extra = "") {
  return "[plate]\nthickness = 0.01\n"
         "[lattice]\nkind = \"mesh\"\nfile = \"" +
         file +
         "\"\n"
         "[material]\nyoungs_modulus = 30e9\npoisson_ratio = 0.2\ndensity = 2400.0\n"
         "[springs]\nmodel = \"triangle_springs\"\n"
         "[time]\ndt = \"auto\"\nsteps = 50\n"
         "[[walls]]\nname = \"held\"\nnodes = \"" +
         walls_on + "\"\nux = \"fixed\"\nuy = \"fixed\"\n" + extra;
}

void expect_refused(const std::string& text, const std::string& key, const std::string& words) {
  latdem::test::TempDir dir("lattice-kinds-bad");
  std::ofstream(dir.path() / "bad.toml") << text;
  const auto r = latdem::test::run_latdem("run bad.toml --out out", dir.path());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("latdem: error: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(key), std::string::npos) << "wanted " << key << " in: " << r.output;
  EXPECT_NE(r.output.find(words), std::string::npos) << "wanted " << words << " in: " << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out")) << "nothing is written";
}

}  // namespace

TEST(LatticeKindsCase, AHexLatticeAtAnAngleIsClippedToThePlateWithSpringsAlongTheTurnedDirections) {
  const io::CaseSpec spec =
      io::parse_case(plate_case("kind = \"hex\"\nspacing = 0.005\nangle = 30.0\n"), "turned.toml");
  EXPECT_TRUE(io::is_triangulated(spec));
  const io::BuiltCase b = io::build_case(spec);
  const auto& x = b.lattice.position;
  ASSERT_GT(b.lattice.spring_count(), 1000u);
  for (std::size_t e = 0; e < b.lattice.spring_count(); ++e) {
    const Vec2 d = x[b.lattice.spring_j[e]] - x[b.lattice.spring_i[e]];
    ASSERT_NEAR(norm(d), 0.005, 1e-12);
    ASSERT_NEAR(std::remainder(std::atan2(d.y, d.x) * 180.0 / M_PI - 30.0, 60.0), 0.0, 1e-9) << e;
  }
  for (const Vec2 p : x) {
    ASSERT_GE(p.x, -1e-12);
    ASSERT_LE(p.x, 0.2 + 1e-12);
    ASSERT_GE(p.y, -1e-12);
    ASSERT_LE(p.y, 0.1 + 1e-12);
  }
  // The resolved case reads back to the same lattice, bit for bit.
  const io::BuiltCase again = io::build_case(io::parse_case(io::resolved_case_toml(spec, b), "resolved.toml"));
  ASSERT_EQ(again.lattice.node_count(), b.lattice.node_count());
  for (std::size_t n = 0; n < x.size(); ++n) {
    ASSERT_EQ(again.lattice.position[n].x, x[n].x);
    ASSERT_EQ(again.lattice.position[n].y, x[n].y);
  }
}

TEST(LatticeKindsCase, AngleZeroOnThePlateIsThePapersLatticeOnItsFastPath) {
  const io::CaseSpec plain = io::parse_case(plate_case("spacing = 0.005\n"), "plain.toml");
  const io::CaseSpec zero = io::parse_case(plate_case("spacing = 0.005\nangle = 0.0\n"), "zero.toml");
  EXPECT_FALSE(io::is_triangulated(zero));
  const io::BuiltCase a = io::build_case(plain), b = io::build_case(zero);
  ASSERT_TRUE(b.hex_rows) << "the regular lattice, with its rows";
  EXPECT_GT(b.hex_rows->geometry.rows, 0);
  EXPECT_EQ(a.lattice.position.size(), b.lattice.position.size());
  EXPECT_EQ(a.setup.model.springs.stiffness_normal, b.setup.model.springs.stiffness_normal);
}

TEST(LatticeKindsCase, AMeshFilesPhysicalGroupsAreNodeSetsThatWallsAndProbesUse) {
  const io::CaseSpec spec = io::parse_case(
      mesh_case(kGmshData + "plate_with_hole.msh", "hole", "[[probes]]\nname = \"p\"\nat = [1.0, 0.5]\non = \"top\"\n"),
      "mesh.toml");
  const io::BuiltCase b = io::build_case(spec);
  EXPECT_NEAR(spec.length, 1.0, 1e-12);
  EXPECT_NEAR(spec.height, 0.5, 1e-12);
  // The wall holds the hole's curve: every node of it at radius 0.1 from (0.5, 0.25).
  ASSERT_EQ(b.setup.walls.size(), 1u);
  ASSERT_GT(b.setup.walls[0].nodes.size(), 10u);
  for (NodeId n : b.setup.walls[0].nodes) EXPECT_NEAR(norm(b.lattice.position[n] - Vec2{0.5, 0.25}), 0.1, 1e-3);
  // The group "top" (the curve y = 0.5) takes the place of the built-in top.
  for (NodeId n : b.node_sets.at("top")) EXPECT_NEAR(b.lattice.position[n].y, 0.5, 1e-12);
  EXPECT_NEAR(norm(b.lattice.position[b.probes[0].node] - Vec2{1.0, 0.5}), 0.0, 1e-12);
  // The unnamed group is "dim:tag".
  EXPECT_TRUE(b.node_sets.contains("1:20"));
}

TEST(LatticeKindsCase, AMeshCaseRunsFromItsFolderAndItsResolvedCaseRunsFromAnywhere) {
  latdem::test::TempDir dir("mesh-run");
  fs::create_directories(dir.path() / "specimen");
  fs::copy_file(kGmshData + "plate_with_hole.msh", dir.path() / "specimen" / "plate.msh");
  std::ofstream(dir.path() / "specimen" / "case.toml") << mesh_case("plate.msh");
  const auto r = latdem::test::run_latdem("run specimen/case.toml --out out -q", dir.path());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  fs::create_directories(dir.path() / "elsewhere");
  const auto again = latdem::test::run_latdem("check ../out/resolved-case.toml", dir.path() / "elsewhere");
  EXPECT_EQ(again.exit_status, 0) << again.output;
  EXPECT_NE(again.output.find("lattice     mesh"), std::string::npos) << again.output;
  // check lists the physical groups a case can name, with their sizes.
  EXPECT_NE(again.output.find("groups      1:20 ("), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("hole ("), std::string::npos) << again.output;
}

TEST(LatticeKindsCase, GmshMeshesTheDomainAtTheElementSizeWithEveryDomainVertexANode) {
  const std::string text =
      "[plate]\nthickness = 0.01\n"
      "[[domain.parts]]\nkind = \"rectangle\"\nmin = [0.0, 0.0]\nmax = [0.2, 0.1]\n"
      "[[domain.parts]]\nkind = \"disc\"\ncentre = [0.1, 0.05]\nradius = 0.02\ncut = true\n"
      "[lattice]\nkind = \"mesh\"\nelement_size = 0.005\n"
      "[material]\nyoungs_modulus = 30e9\npoisson_ratio = 0.2\ndensity = 2400.0\n"
      "[springs]\nmodel = \"triangle_springs\"\n[time]\ndt = \"auto\"\nsteps = 10\n";
  const io::BuiltCase b = io::build_case(io::parse_case(text, "meshed.toml"));
  bool vertex = false;  // the hole polygon's vertex at angle 0
  for (const Vec2 p : b.lattice.position) vertex |= norm(p - Vec2{0.12, 0.05}) < 1e-12;
  EXPECT_TRUE(vertex);
  const double area = test::total_area(b.lattice);
  // The rectangle less the hole's polygon: a 28-gon (disc_polygon_sides) of area (n/2) R^2 sin(2 pi / n).
  ASSERT_EQ(disc_polygon_sides(0.02, 0.005), 28u);
  EXPECT_NEAR(area, 0.02 - 14.0 * 0.02 * 0.02 * std::sin(2.0 * M_PI / 28.0), 1e-12);
}

TEST(LatticeKindsCase, BadLatticeInputIsRefusedByName) {
  expect_refused(mesh_case(kGmshData + "no-such-file.msh"), "lattice.file", "no-such-file.msh");
  expect_refused(mesh_case(kGmshData + "plate_with_hole_truncated.msh"), "lattice.file", "plate_with_hole_truncated");
  expect_refused(mesh_case(kGmshData + "box_tetra.msh"), "lattice.file", "box_tetra");
  expect_refused(mesh_case(kGmshData + "quads.msh"), "lattice.file", "quad");
  expect_refused(mesh_case(kGmshData + "plate_with_hole.msh", "rim"), "walls[0].nodes", "no node set named 'rim'");
  expect_refused(mesh_case(kGmshData + "plate_with_hole.msh", "left", "[node_sets]\nhole = \"boundary\"\n"),
                 "node_sets.hole", "physical group");
  std::string both = mesh_case(kGmshData + "plate_with_hole.msh");
  both.replace(both.find("[material]"), 0, "element_size = 0.01\n");
  expect_refused(both, "lattice.element_size", "is a mesh already: an element size re-meshes a .geo only");
  std::string sized = mesh_case(kGmshData + "plate_with_hole.msh");
  sized.replace(sized.find("[plate]\n"), 8, "[plate]\nlength = 1.0\n");
  expect_refused(sized, "plate.length", "mesh file");
  expect_refused(plate_case("kind = \"hex\"\nspacing = 0.005\nseed = 3\n"), "lattice.seed", "only a random lattice");
  expect_refused(plate_case("kind = \"random\"\nspacing = 0.005\nangle = 10.0\n"), "lattice.angle", "only a hex");
  expect_refused(plate_case("subdivisions = 40\nangle = 10.0\n"), "lattice.subdivisions", "without rows");
  expect_refused(plate_case("spacing = 0.005\nangle = 10.0\nboundary = \"paper\"\n"), "lattice.boundary", "third");
  std::string k1 = plate_case("spacing = 0.005\nangle = 10.0\n");
  k1.replace(k1.find("\"triangle_springs\""), 18, "\"k1\"");
  expect_refused(k1, "springs.model", "at an angle use \"triangle_springs\"");
  expect_refused(plate_case("spacing = 0.005\nangle = 10.0\n", "left",
                            "[[defects]]\nkind = \"hole\"\ncentre = [0.1, 0.05]\nradius = 0.01\n"),
                 "defects[0]", "not on lattice.kind = \"hex\" at an angle");
  expect_refused(plate_case("spacing = 1e-7\nangle = 10.0\n"), "lattice.spacing", "more than");
}

TEST(LatticeKindsCase, AGeoFileIsMeshedAtTheCasesElementSizeAndItsResolvedCaseKeepsIt) {
  // The notched beam's .geo at h and 2h: a mesh of about equilateral
  // triangles of side h holds about A / (sqrt(3)/4 h^2) / 2 nodes, so halving
  // the size quadruples the count (less the boundary's share); the resolved
  // case carries the size, so it builds the same mesh again.
  const std::string beam = std::string(LATDEM_SOURCE_DIR) + "/cases/notched-beam-3pb-mesh.toml";
  const auto nodes = [&](const std::vector<std::string>& overrides) {
    return io::build_case(io::load_case(beam, overrides)).counts.nodes;
  };
  const std::size_t fine = nodes({"lattice.element_size=0.005"});
  const std::size_t coarse = nodes({"lattice.element_size=0.01"});
  EXPECT_NE(nodes({}), coarse) << "the file's own sizes differ";
  EXPECT_NEAR(static_cast<double>(fine) / static_cast<double>(coarse), 4.0, 0.6) << fine << " / " << coarse;
  const io::CaseSpec spec = io::load_case(beam, {"lattice.element_size=0.01"});
  const std::string resolved = io::resolved_case_toml(spec, io::build_case(spec));
  EXPECT_NE(resolved.find("element_size = 0.01"), std::string::npos) << resolved;
  EXPECT_EQ(io::build_case(io::parse_case(resolved, "resolved.toml")).counts.nodes, coarse);
  // (A .msh is meshed already: a size beside it is refused, BadLatticeInputIsRefusedByName.)
}
