// Gmsh meshes as lattices (latdem_io/setup/gmsh_mesh.hpp): the nodes and triangles
// of a Gmsh mesh are those of the file, tile the geometry's area, come
// numbered by bands of y, and carry the physical groups as node sets on their
// curves; a domain meshed at a target size is tiled exactly, bitwise the same
// every time; every bad file gets a MeshError naming the file and the problem.
// Fixtures: tests/data/gmsh (the .msh files are its .geo files meshed by
// gmsh 4.8.4: gmsh -2 plate_with_hole.geo -format msh41 -o plate_with_hole.msh, and so on).
#include "latdem_io/setup/gmsh_mesh.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/lattice/domain.hpp"
#include "support/files.hpp"
#include "support/lattice_fixtures.hpp"

using latdem::test::read_file;

using namespace latdem;

namespace {

/// Positions compared bitwise (Vec2 has no ==).
std::vector<std::pair<double, double>> xy(const std::vector<Vec2>& p) {
  std::vector<std::pair<double, double>> out;
  for (const Vec2 v : p) out.emplace_back(v.x, v.y);
  return out;
}

std::filesystem::path data(const std::string& name) {
  return std::filesystem::path(LATDEM_SOURCE_DIR) / "tests" / "data" / "gmsh" / name;
}

/// What a Gmsh 4.1 ASCII file says, read here without Gmsh: its node count,
/// its 3-node triangles (element type 2) and the nodes they use.
struct Msh41Counts {
  std::size_t nodes = 0;
  std::size_t triangles = 0;
  std::set<std::size_t> triangle_nodes;
};

Msh41Counts read_msh41_counts(const std::filesystem::path& file) {
  std::ifstream in(file);
  Msh41Counts out;
  std::string line;
  while (std::getline(in, line)) {
    if (line == "$Nodes") {
      std::size_t blocks = 0;
      in >> blocks >> out.nodes;
    } else if (line == "$Elements") {
      std::size_t blocks = 0, elements = 0, min_tag = 0, max_tag = 0;
      in >> blocks >> elements >> min_tag >> max_tag;
      for (std::size_t b = 0; b < blocks; ++b) {
        int dim = 0, entity = 0, type = 0;
        std::size_t count = 0;
        in >> dim >> entity >> type >> count;
        const int nodes_per_element = type == 1 ? 2 : type == 2 ? 3 : type == 15 ? 1 : -1;
        EXPECT_GT(nodes_per_element, 0) << "element type " << type << " in " << file;
        for (std::size_t e = 0; e < count; ++e) {
          std::size_t tag = 0, node = 0;
          in >> tag;
          for (int k = 0; k < nodes_per_element; ++k) {
            in >> node;
            if (type == 2) out.triangle_nodes.insert(node);
          }
          if (type == 2) ++out.triangles;
        }
      }
    }
  }
  return out;
}

/// The area of the polygon through `nodes` in the order of their angle about `centre`.
double polygon_area_about(const Triangulation& t, const std::vector<NodeId>& nodes, Vec2 centre) {
  std::vector<Vec2> p;
  for (const NodeId n : nodes) p.push_back(t.position[n]);
  std::sort(p.begin(), p.end(), [&](Vec2 a, Vec2 b) {
    return std::atan2(a.y - centre.y, a.x - centre.x) < std::atan2(b.y - centre.y, b.x - centre.x);
  });
  double twice = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) twice += cross(p[k], p[(k + 1) % p.size()]);
  return 0.5 * twice;
}

/// Node ids increase with the band floor(y / w), then with x within a band.
void expect_band_order(const MeshLattice& mesh) {
  const auto& x = mesh.triangulation.position;
  const double w = mesh.mean_edge_length;
  for (std::size_t n = 1; n < x.size(); ++n) {
    const double band_before = std::floor(x[n - 1].y / w), band = std::floor(x[n].y / w);
    ASSERT_LE(band_before, band) << "node " << n;
    if (band_before == band) ASSERT_LE(x[n - 1].x, x[n].x) << "node " << n;
  }
}

double mean_edge(const Triangulation& t) {
  double sum = 0.0;
  for (std::size_t e = 0; e < t.spring_count(); ++e) sum += norm(t.position[t.spring_j[e]] - t.position[t.spring_i[e]]);
  return sum / static_cast<double>(t.spring_count());
}

/// The MeshError's message, or "" (a failure) when the call does not throw one.
template <class Call>
std::string mesh_error(Call&& call) {
  try {
    call();
  } catch (const MeshError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a MeshError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no MeshError";
  return {};
}

void expect_refused(const std::filesystem::path& file, std::initializer_list<const char*> parts) {
  const std::string message = mesh_error([&] { (void)read_gmsh_mesh(file); });
  EXPECT_NE(message.find("'" + file.string() + "'"), std::string::npos) << message;
  for (const char* part : parts)
    EXPECT_NE(message.find(part), std::string::npos) << "\"" << part << "\" in: " << message;
}

/// A scratch folder for files a test writes, removed at the end.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("latdem_gmsh_" + name + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

void write_text(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

constexpr double kHoleRadius = 0.1;
const Vec2 kHoleCentre{0.5, 0.25};

DomainPrimitive rectangle(Vec2 min, Vec2 max) {
  DomainPrimitive p;
  p.kind = DomainPrimitive::Kind::rectangle;
  p.min = min;
  p.max = max;
  p.name = "domain.parts[0]";
  return p;
}

DomainPrimitive disc(Vec2 centre, double radius, bool cut) {
  DomainPrimitive p;
  p.kind = DomainPrimitive::Kind::disc;
  p.cut = cut;
  p.centre = centre;
  p.radius = radius;
  p.name = cut ? "domain.parts[1]" : "domain.parts[0]";
  return p;
}

}  // namespace

TEST(GmshMesh, AMsh41FileGivesTheFilesTrianglesAndTheNodesTheyUse) {
  const auto file = data("plate_with_hole.msh");
  const Msh41Counts counts = read_msh41_counts(file);
  ASSERT_GT(counts.triangles, 100u);
  const MeshLattice mesh = read_gmsh_mesh(file);
  const Triangulation& t = mesh.triangulation;
  EXPECT_EQ(t.triangle_count(), counts.triangles);
  EXPECT_EQ(t.node_count(), counts.triangle_nodes.size());
  // The only node no triangle uses is the hole's centre, a geometry point in a physical group.
  EXPECT_EQ(counts.nodes, counts.triangle_nodes.size() + 1);
  EXPECT_TRUE(isolated_nodes(t).empty());
  for (std::size_t k = 0; k < t.triangle_count(); ++k) ASSERT_GT(test::triangle_area(t, k), 0.0) << "counter-clockwise";
  // Euler: a plate with one hole has V - E + F = 0.
  EXPECT_EQ(t.node_count() + t.triangle_count(), t.spring_count());
}

TEST(GmshMesh, TheTrianglesTileThePlateLessThePolygonOfTheHole) {
  const MeshLattice mesh = read_gmsh_mesh(data("plate_with_hole.msh"));
  const Triangulation& t = mesh.triangulation;
  const std::vector<NodeId>& hole = mesh_node_group(mesh, "hole");
  const double hole_polygon = polygon_area_about(t, hole, kHoleCentre);
  EXPECT_NEAR(test::total_area(t), 1.0 * 0.5 - hole_polygon, 1e-12 * 0.5);
  // The polygon is inscribed in the circle, short of it by about (2 pi / n)^2 / 6.
  const double circle = std::numbers::pi * kHoleRadius * kHoleRadius;
  const double n = static_cast<double>(hole.size());
  EXPECT_LT(hole_polygon, circle);
  EXPECT_NEAR(hole_polygon / circle, 1.0 - std::pow(2 * std::numbers::pi / n, 2) / 6, 1e-3);
}

TEST(GmshMesh, PhysicalGroupsAreNodeSetsOnTheirCurves) {
  const MeshLattice mesh = read_gmsh_mesh(data("plate_with_hole.msh"));
  const Triangulation& t = mesh.triangulation;
  std::set<std::string> names;
  for (const auto& [name, nodes] : mesh.node_groups) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"1:20", "bottom", "centre", "hole", "left", "origin", "plate", "right",
                                          "steel", "top"}));
  const double tol = 1e-12;  // of the plate's size, 1 m
  const auto on = [&](const std::string& name, auto&& test) {
    const auto& nodes = mesh_node_group(mesh, name);
    EXPECT_TRUE(std::is_sorted(nodes.begin(), nodes.end())) << name;
    EXPECT_EQ(std::adjacent_find(nodes.begin(), nodes.end()), nodes.end()) << name;
    for (const NodeId n : nodes) {
      const Vec2 p = t.position[n];
      EXPECT_TRUE(p.x >= -tol && p.x <= 1 + tol && p.y >= -tol && p.y <= 0.5 + tol) << name << " node " << n;
      EXPECT_TRUE(test(p)) << name << " node " << n << " at " << p.x << ", " << p.y;
    }
    return nodes.size();
  };
  EXPECT_GE(on("bottom", [&](Vec2 p) { return std::abs(p.y) < tol; }), 11u);  // size 0.1 on 1 m
  EXPECT_GE(on("top", [&](Vec2 p) { return std::abs(p.y - 0.5) < tol; }), 6u);
  EXPECT_GE(on("left", [&](Vec2 p) { return std::abs(p.x) < tol; }), 6u);
  EXPECT_GE(on("right", [&](Vec2 p) { return std::abs(p.x - 1) < tol; }), 6u);
  EXPECT_GE(on("hole", [&](Vec2 p) { return std::abs(norm(p - kHoleCentre) - kHoleRadius) < tol; }), 16u);
  // The group of a point: the plate's corner.
  ASSERT_EQ(mesh_node_group(mesh, "origin").size(), 1u);
  EXPECT_EQ(xy({t.position[mesh_node_group(mesh, "origin")[0]]}), xy({Vec2{0, 0}}));
  // The hole's centre is in no triangle: its group stays, empty.
  EXPECT_TRUE(mesh_node_group(mesh, "centre").empty());
  // An unnamed group is "dim:tag": Physical Curve(20) = {bottom, right}.
  std::vector<NodeId> bottom_right;
  std::set_union(mesh_node_group(mesh, "bottom").begin(), mesh_node_group(mesh, "bottom").end(),
                 mesh_node_group(mesh, "right").begin(), mesh_node_group(mesh, "right").end(),
                 std::back_inserter(bottom_right));
  EXPECT_EQ(mesh_node_group(mesh, "1:20"), bottom_right);
  // A surface's group holds every node; the boundary is exactly the curves' groups.
  EXPECT_EQ(mesh_node_group(mesh, "plate").size(), t.node_count());
  EXPECT_EQ(mesh_node_group(mesh, "steel"), mesh_node_group(mesh, "plate"));
  std::set<NodeId> curves;
  for (const char* name : {"bottom", "right", "top", "left", "hole"})
    for (const NodeId n : mesh_node_group(mesh, name)) curves.insert(n);
  const std::vector<NodeId> boundary = boundary_nodes(t);
  EXPECT_EQ(std::vector<NodeId>(curves.begin(), curves.end()), boundary);
}

TEST(GmshMesh, NodesAreNumberedByBandsOfTheMeanEdgeLengthSoTheEngineCutsSlabs) {
  const MeshLattice mesh = read_gmsh_mesh(data("plate_with_hole.msh"));
  EXPECT_EQ(mesh.mean_edge_length, mean_edge(mesh.triangulation));
  EXPECT_GT(mesh.mean_edge_length, 0.04);  // the sizes the .geo asks for: 0.04 at the hole, 0.1 elsewhere
  EXPECT_LT(mesh.mean_edge_length, 0.1);
  expect_band_order(mesh);
}

TEST(GmshMesh, RenumberingByBandPermutesNodesAndKeepsEveryTriangleAndEdge) {
  const MeshLattice mesh = read_gmsh_mesh(data("plate_with_hole.msh"));
  // Renumber the mesh's lattice by much thinner bands: another order of the same lattice.
  const Triangulation& t = mesh.triangulation;
  std::vector<NodeId> new_id;
  const double w = 0.013;
  const Triangulation r = renumbered_by_band(t, w, new_id);
  ASSERT_EQ(new_id.size(), t.node_count());
  EXPECT_EQ(std::set<NodeId>(new_id.begin(), new_id.end()).size(), t.node_count());
  for (std::size_t n = 0; n < t.node_count(); ++n) EXPECT_EQ(xy({r.position[new_id[n]]}), xy({t.position[n]}));
  for (std::size_t n = 1; n < r.node_count(); ++n) {
    const double a = std::floor(r.position[n - 1].y / w), b = std::floor(r.position[n].y / w);
    EXPECT_TRUE(a < b || (a == b && r.position[n - 1].x <= r.position[n].x)) << n;
  }
  const auto triangle_set = [](const Triangulation& tri, const std::vector<NodeId>* map) {
    std::set<std::array<NodeId, 3>> out;
    for (std::size_t k = 0; k < tri.triangle_count(); ++k) {
      std::array<NodeId, 3> v{};
      for (std::size_t c = 0; c < 3; ++c)
        v[c] = map ? (*map)[tri.triangle_nodes[3 * k + c]] : tri.triangle_nodes[3 * k + c];
      std::sort(v.begin(), v.end());
      out.insert(v);
    }
    return out;
  };
  EXPECT_EQ(triangle_set(r, nullptr), triangle_set(t, &new_id));
  EXPECT_EQ(r.spring_count(), t.spring_count());
  EXPECT_NEAR(test::total_area(r), test::total_area(t), 1e-15);
  // Triangles start at their lowest node and come sorted: the band schedule's order.
  for (std::size_t k = 0; k < r.triangle_count(); ++k) {
    EXPECT_LT(r.triangle_nodes[3 * k], r.triangle_nodes[3 * k + 1]);
    EXPECT_LT(r.triangle_nodes[3 * k], r.triangle_nodes[3 * k + 2]);
    if (k > 0) EXPECT_LE(r.triangle_nodes[3 * (k - 1)], r.triangle_nodes[3 * k]);
    EXPECT_GT(test::triangle_area(r, k), 0.0);
  }
  // The two-argument form is the same lattice.
  const Triangulation again = renumbered_by_band(t, w);
  EXPECT_EQ(xy(again.position), xy(r.position));
  EXPECT_EQ(again.triangle_nodes, r.triangle_nodes);
  EXPECT_THROW((void)renumbered_by_band(t, 0.0), std::invalid_argument);
  EXPECT_THROW((void)renumbered_by_band(t, std::nan("")), std::invalid_argument);
}

TEST(GmshMesh, ABandNumberedMeshOfManyNodesIsCutIntoSlabsOfY) {
  // A finer mesh of the plate (4 800 nodes): the engine's connectivity cut finds many bands.
  DomainBoundary plate =
      domain_boundary(Domain{{rectangle({0, 0}, {1, 0.5}), disc(kHoleCentre, kHoleRadius, true)}}, 0.01);
  const MeshLattice mesh = mesh_domain(plate, 0.01, 100000);
  const LatticeModel model =
      build_lattice_model(mesh.triangulation, test::paper_material(0.25),
                          {SpringModel::triangle_springs, Kinematics::small, BoundaryTreatment::consistent});
  EXPECT_GE(model.schedule.bands(), 8u);
  // Each band is a slab: its nodes' y lie within a few edge lengths.
  for (std::size_t b = 0; b < model.schedule.bands(); ++b) {
    double lo = 1e9, hi = -1e9;
    for (NodeId n = model.schedule.node_begin[b]; n < model.schedule.node_begin[b + 1]; ++n) {
      lo = std::min(lo, mesh.triangulation.position[n].y);
      hi = std::max(hi, mesh.triangulation.position[n].y);
    }
    EXPECT_LT(hi - lo, 0.5 / 4) << "band " << b;
  }
}

TEST(GmshMesh, VersionTwoAndBinaryFilesGiveTheSameLattice) {
  const MeshLattice ascii = read_gmsh_mesh(data("plate_with_hole.msh"));
  for (const char* name : {"plate_with_hole_v2.msh", "plate_with_hole_binary.msh"}) {
    const MeshLattice other = read_gmsh_mesh(data(name));
    ASSERT_EQ(other.triangulation.node_count(), ascii.triangulation.node_count()) << name;
    for (std::size_t n = 0; n < ascii.triangulation.node_count(); ++n)
      EXPECT_LT(norm(other.triangulation.position[n] - ascii.triangulation.position[n]), 1e-15) << name << " " << n;
    // A v2 file writes the surface's triangles once per physical group ("plate", "steel"): counted once.
    EXPECT_EQ(other.triangulation.triangle_nodes, ascii.triangulation.triangle_nodes) << name;
    EXPECT_EQ(other.node_groups, ascii.node_groups) << name;
  }
}

TEST(GmshMesh, AGeoFileIsMeshedInTwoDimensionsWithItsPhysicalGroups) {
  const auto file = data("plate_with_hole.geo");
  const MeshLattice mesh = read_gmsh_mesh(file);
  const Triangulation& t = mesh.triangulation;
  EXPECT_GT(t.node_count(), 100u);
  const auto& hole = mesh_node_group(mesh, "hole");
  for (const NodeId n : hole) EXPECT_NEAR(norm(t.position[n] - kHoleCentre), kHoleRadius, 1e-12);
  EXPECT_NEAR(test::total_area(t), 0.5 - polygon_area_about(t, hole, kHoleCentre), 1e-12 * 0.5);
  for (const NodeId n : mesh_node_group(mesh, "top")) EXPECT_EQ(t.position[n].y, 0.5);
  expect_band_order(mesh);
  // Meshing is deterministic: a second read is bitwise the same.
  const MeshLattice again = read_gmsh_mesh(file);
  EXPECT_EQ(xy(again.triangulation.position), xy(t.position));
  EXPECT_EQ(again.triangulation.triangle_nodes, t.triangle_nodes);
  EXPECT_EQ(again.node_groups, mesh.node_groups);
}

TEST(GmshMesh, MissingUnreadableAndUnknownFilesAreRefusedByName) {
  expect_refused(data("no_such_mesh.msh"), {"does not exist"});
  expect_refused(data(""), {"is not a regular file"});  // the folder
  const ScratchDir dir("files");
  write_text(dir.path / "plate.stl", read_file(data("plate_with_hole.msh")));
  expect_refused(dir.path / "plate.stl", {"unknown extension '.stl'", ".msh", ".geo"});
  write_text(dir.path / "empty.msh", "");
  expect_refused(dir.path / "empty.msh", {"is empty"});
  // The extension's case does not matter.
  write_text(dir.path / "PLATE.MSH", read_file(data("plate_with_hole.msh")));
  EXPECT_EQ(xy(read_gmsh_mesh(dir.path / "PLATE.MSH").triangulation.position),
            xy(read_gmsh_mesh(data("plate_with_hole.msh")).triangulation.position));
}

TEST(GmshMesh, FilesGmshCannotParseOrThatEndTooSoonAreRefusedWithGmshsReason) {
  // Cut in the elements (the fixture), in the nodes, in the header.
  expect_refused(data("plate_with_hole_truncated.msh"),
                 {"Gmsh cannot read it", "truncated", "Could not read elements"});
  const std::string whole = read_file(data("plate_with_hole.msh"));
  const ScratchDir dir("truncated");
  write_text(dir.path / "nodes.msh", whole.substr(0, whole.find("$Nodes") + 200));
  expect_refused(dir.path / "nodes.msh", {"Could not read nodes"});
  write_text(dir.path / "header.msh", whole.substr(0, 100));
  expect_refused(dir.path / "header.msh", {"Gmsh cannot read it"});
  // Cut just before "$EndElements": every element is there, and Gmsh 4.8 reads it as it is.
  write_text(dir.path / "all_elements.msh", whole.substr(0, whole.find("$EndElements")));
  EXPECT_EQ(read_gmsh_mesh(dir.path / "all_elements.msh").triangulation.triangle_nodes,
            read_gmsh_mesh(data("plate_with_hole.msh")).triangulation.triangle_nodes);
  write_text(dir.path / "version.msh", "$MeshFormat\n9.9 0 8\n$EndMeshFormat\n");
  expect_refused(dir.path / "version.msh", {"Unknown MSH file version 9.9"});
}

// A file that is not a Gmsh mesh, Gmsh reads as its geometry language (.geo).
// One such parse error per test (ctest runs each test in its own process):
// Gmsh 4.8's parser leaks a token's string from the second syntax error in a
// process on, which LeakSanitizer reports (scripts/test-sanitizers.sh).
TEST(GmshMesh, TextThatIsNotAMeshIsRefusedWithGmshsParseError) {
  expect_refused(data("not_a_mesh.msh"), {"Gmsh cannot read it", "line 1: syntax error"});
}

TEST(GmshMesh, BytesThatAreNotAMeshAreRefusedWithGmshsParseError) {
  expect_refused(data("binary_garbage.msh"), {"Gmsh cannot read it", "line 1: syntax error"});
}

TEST(GmshMesh, AGeoFileWithASyntaxErrorIsRefusedWithItsLine) {
  expect_refused(data("syntax_error.geo"), {"Gmsh cannot read it", "line 3: syntax error"});
  // Gmsh's parser is left clean: the next .geo reads.
  EXPECT_GT(read_gmsh_mesh(data("plate_with_hole.geo")).triangulation.node_count(), 100u);
}

TEST(GmshMesh, MeshesThatAreNotPlanarFirstOrderTrianglesAreRefusedWithTheWayOut) {
  expect_refused(data("box_tetra.msh"), {"not a 2D mesh", "3D elements", "Tetrahedron 4"});
  expect_refused(data("tilted.msh"), {"not a 2D mesh", "not in one plane z = const", "z from 0 to 0.5"});
  expect_refused(data("tilted.geo"), {"not a 2D mesh", "not in one plane z = const"});
  expect_refused(data("quads.msh"), {"not triangles", "Quadrilateral 4", "Recombine"});
  expect_refused(data("quads.geo"), {"not triangles", "Quadrilateral 4", "Recombine"});
  expect_refused(data("square_order2.msh"), {"second- or higher-order", "Triangle 6", "Mesh.ElementOrder = 1"});
  expect_refused(data("square_order2.geo"), {"second- or higher-order", "Mesh.ElementOrder = 1"});
  expect_refused(data("lines_only.geo"), {"no surface to mesh", "1D"});
  // A geometry with a volume is refused before it is meshed.
  const ScratchDir dir("lines");
  write_text(dir.path / "box.geo",
             "Point(1) = {0, 0, 0, 0.05}; Point(2) = {0.1, 0, 0, 0.05}; Point(3) = {0.1, 0.1, 0, 0.05};\n"
             "Point(4) = {0, 0.1, 0, 0.05}; Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};\n"
             "Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1}; Extrude {0, 0, 0.1} { Surface{1}; }\n");
  expect_refused(dir.path / "box.geo", {"not a 2D geometry", "volumes"});
  // A mesh of curves only has no triangles.
  write_text(dir.path / "lines.msh",
             "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 1 2\n1 1 0 2\n1\n2\n0 0 0\n1 0 0\n$EndNodes\n"
             "$Elements\n1 1 1 1\n1 1 1 1\n1 1 2\n$EndElements\n");
  expect_refused(dir.path / "lines.msh", {"has no triangles", "1D"});
}

TEST(GmshMesh, AnUnknownGroupIsRefusedWithTheKnownNames) {
  const MeshLattice mesh = read_gmsh_mesh(data("plate_with_hole.msh"));
  const std::string message = mesh_error([&] { (void)mesh_node_group(mesh, "Left"); });
  EXPECT_NE(message.find("no physical group 'Left'"), std::string::npos) << message;
  for (const char* known : {"'left'", "'hole'", "'1:20'", "'plate'"})
    EXPECT_NE(message.find(known), std::string::npos) << message;
  EXPECT_NO_THROW((void)mesh_node_group(mesh, "left"));
}

TEST(GmshMesh, GmshPrintsNothingAndLeavesTheThreadCountAlone) {
  omp_set_num_threads(3);
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  (void)read_gmsh_mesh(data("plate_with_hole.geo"));
  (void)mesh_error([&] { (void)read_gmsh_mesh(data("plate_with_hole_truncated.msh")); });
  (void)mesh_error([&] { (void)read_gmsh_mesh(data("syntax_error.geo")); });
  (void)mesh_domain(domain_boundary(Domain{{disc({0, 0}, 1.0, false)}}, 0.2), 0.2, 10000);
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
  // gmsh::initialize sets OpenMP's thread count to 1: put back.
  EXPECT_EQ(omp_get_max_threads(), 3);
  omp_set_num_threads(omp_get_num_procs());
}

TEST(GmshMesh, ConcurrentCallsAreSerializedAndGiveTheSameLattices) {
  const MeshLattice expected = read_gmsh_mesh(data("plate_with_hole.geo"));
  std::vector<MeshLattice> got(4);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < got.size(); ++k)
    threads.emplace_back([&, k] { got[k] = read_gmsh_mesh(data("plate_with_hole.geo")); });
  for (auto& thread : threads) thread.join();
  for (const MeshLattice& mesh : got) {
    EXPECT_EQ(xy(mesh.triangulation.position), xy(expected.triangulation.position));
    EXPECT_EQ(mesh.triangulation.triangle_nodes, expected.triangulation.triangle_nodes);
  }
}

// ---- mesh_domain ------------------------------------------------------------

namespace {

/// Every boundary node of the lattice lies on the domain's boundary; every loop vertex is a node;
/// the triangles tile the domain's area; every triangle lies in the domain.
void expect_tiles_domain(const MeshLattice& mesh, const DomainBoundary& boundary) {
  const Triangulation& t = mesh.triangulation;
  const DomainLocator locator(boundary);
  const Vec2 size = locator.upper_right() - locator.lower_left();
  const double tol = 1e-12 * std::max(size.x, size.y);
  const std::vector<NodeId> on_boundary = boundary_nodes(t);
  for (const NodeId n : on_boundary)
    EXPECT_EQ(locator.locate(t.position[n], tol), DomainLocator::Where::on_boundary) << "node " << n;
  EXPECT_EQ(mesh_node_group(mesh, "boundary"), on_boundary);
  std::set<std::pair<double, double>> nodes;
  for (const Vec2 p : t.position) nodes.insert({p.x, p.y});
  for (const auto& loop : boundary.loops)
    for (const Vec2 v : loop) EXPECT_TRUE(nodes.count({v.x, v.y})) << "vertex " << v.x << ", " << v.y;
  const double area = domain_area(boundary);
  EXPECT_NEAR(test::total_area(t), area, 1e-12 * area);
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    const Vec2 c = (1.0 / 3) * (t.position[t.triangle_nodes[3 * k]] + t.position[t.triangle_nodes[3 * k + 1]] +
                                t.position[t.triangle_nodes[3 * k + 2]]);
    EXPECT_EQ(locator.locate(c, tol), DomainLocator::Where::inside) << "triangle " << k;
    EXPECT_GT(test::triangle_area(t, k), 0.0);
  }
  expect_band_order(mesh);
}

void expect_bitwise_equal(const MeshLattice& a, const MeshLattice& b) {
  EXPECT_EQ(xy(a.triangulation.position), xy(b.triangulation.position));
  EXPECT_EQ(a.triangulation.triangle_nodes, b.triangulation.triangle_nodes);
  EXPECT_EQ(a.node_groups, b.node_groups);
  EXPECT_EQ(a.mean_edge_length, b.mean_edge_length);
}

}  // namespace

TEST(MeshDomain, ADiscIsTiledAtTheTargetSizeWithItsBoundaryNodesOnItsPolygon) {
  const double radius = 0.05, h = 0.004;
  const DomainBoundary boundary = domain_boundary(Domain{{disc({0.1, -0.2}, radius, false)}}, h);
  const MeshLattice mesh = mesh_domain(boundary, h, 100000);
  expect_tiles_domain(mesh, boundary);
  EXPECT_NEAR(mesh.mean_edge_length / h, 1.0, 0.15);
  const double estimate = 2 * domain_area(boundary) / (std::sqrt(3.0) * h * h) + domain_perimeter(boundary) / (2 * h) +
                          static_cast<double>(boundary.loops[0].size());
  EXPECT_NEAR(static_cast<double>(mesh.triangulation.node_count()) / estimate, 1.0, 0.25);
  expect_bitwise_equal(mesh_domain(boundary, h, 100000), mesh);
}

TEST(MeshDomain, APlateWithAHoleIsTiledWithNoTriangleInTheHole) {
  const double h = 0.025;
  const DomainBoundary boundary =
      domain_boundary(Domain{{rectangle({0, 0}, {1, 0.5}), disc(kHoleCentre, kHoleRadius, true)}}, h);
  ASSERT_EQ(boundary.loops.size(), 2u);
  const MeshLattice mesh = mesh_domain(boundary, h, 100000);
  expect_tiles_domain(mesh, boundary);
  EXPECT_NEAR(mesh.mean_edge_length / h, 1.0, 0.15);
  // The hole's polygon is exact: area = plate - polygon.
  EXPECT_NEAR(test::total_area(mesh.triangulation), 0.5 - std::abs(domain_area(DomainBoundary{{boundary.loops[1]}})),
              1e-12 * 0.5);
  expect_bitwise_equal(mesh_domain(boundary, h, 100000), mesh);
  // Two separate pieces (each outer loop followed by its holes) are meshed alike.
  DomainBoundary two = boundary;
  for (const auto& loop : boundary.loops) {
    std::vector<Vec2> shifted;
    for (const Vec2 v : loop) shifted.push_back(v + Vec2{2.0, 0.0});
    two.loops.push_back(shifted);
  }
  const MeshLattice both = mesh_domain(two, h, 100000);
  expect_tiles_domain(both, two);
  // (The shifted copy's coordinates round otherwise, so Gmsh's mesh of it may differ by a node or two.)
  EXPECT_NEAR(static_cast<double>(both.triangulation.node_count()) /
                  (2.0 * static_cast<double>(mesh.triangulation.node_count())),
              1.0, 0.01);
}

TEST(MeshDomain, SizesThatAreNotPositiveOrGiveTooManyNodesAreRefused) {
  const DomainBoundary boundary =
      domain_boundary(Domain{{rectangle({0, 0}, {1, 0.5}), disc(kHoleCentre, kHoleRadius, true)}}, 0.05);
  for (const double h : {0.0, -0.1, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const std::string message = mesh_error([&] { (void)mesh_domain(boundary, h, 100000); });
    EXPECT_NE(message.find("mesh_domain: the element size"), std::string::npos) << message;
    EXPECT_NE(message.find("not finite and positive"), std::string::npos) << message;
  }
  // 1e-4 m on half a square metre: about 6e7 nodes, refused before meshing.
  const std::string message = mesh_error([&] { (void)mesh_domain(boundary, 1e-4, 1000000); });
  EXPECT_NE(message.find("gives about 5.4"), std::string::npos) << message;
  EXPECT_NE(message.find("at most 1e+06"), std::string::npos) << message;
  EXPECT_NE(message.find("element size >= about 0.0007"), std::string::npos) << message;
  // The estimate is above the count of a mesh that fits.
  EXPECT_NO_THROW((void)mesh_domain(boundary, 0.05, 400));
  EXPECT_THROW((void)mesh_domain(boundary, 0.05, 100), MeshError);
}

TEST(MeshDomain, BoundariesThatAreNotLoopsAroundAnAreaAreRefused) {
  const auto refused = [](const DomainBoundary& b, const char* part) {
    const std::string message = mesh_error([&] { (void)mesh_domain(b, 0.1, 100000); });
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  refused(DomainBoundary{}, "no boundary loops");
  refused(DomainBoundary{{{{0, 0}, {1, 0}}}}, "at least 3");
  refused(DomainBoundary{{{{0, 0}, {0, 1}, {1, 1}, {1, 0}}}}, "not counter-clockwise");
  refused(DomainBoundary{{{{0, 0}, {1, 0}, {1, 0}, {0, 1}}}}, "zero length");
  refused(DomainBoundary{{{{0, 0}, {1, 0}, {std::nan(""), 1}}}}, "not finite");
}
