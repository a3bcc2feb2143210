// The plate with a circular hole in uniaxial tension (cases/plate-with-hole.toml)
// on a random lattice and on Gmsh's mesh of the same domain: the hoop stress at the hole's edge, where the tension
// crosses it, is about 3 times the remote stress (Kirsch's solution for an
// infinite plate; Heywood's finite-width factor gives 3.03 for d/W = 0.1).
// Static, from the assembled stiffness.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/files.hpp"

using namespace latdem;

namespace {

/// The hoop stress at the hole's edge over the remote stress, static.
double stress_concentration(const io::BuiltCase& b) {
  const LatticeModel& model = b.setup.model;
  const auto& x = b.lattice.position;
  // Bottom on rollers, top pulled by delta; one corner held in x.
  const double delta = 2e-5, width = 0.2, thickness = 0.01, radius = 0.01;
  const Vec2 centre{0.1, 0.1};
  std::vector<PrescribedComponent> prescribed;
  for (NodeId n : b.node_sets.at("bottom")) prescribed.push_back({n, 1, 0.0});
  for (NodeId n : b.node_sets.at("top")) prescribed.push_back({n, 1, delta});
  prescribed.push_back({b.node_sets.at("bottom").front(), 0, 0.0});
  const std::vector<Vec2> none(model.node_count());
  const std::vector<Vec2> u = solve_linear_static(model, prescribed, none);

  // The remote stress from the force the top wall needs: the sum of the
  // springs' pull on its nodes, over the section W s.
  std::vector<Vec2> f(model.node_count());
  compute_lattice_forces(model, u, f);
  double pull = 0.0;
  for (NodeId n : b.node_sets.at("top")) pull -= f[n].y;
  const double remote = pull / (width * thickness);
  EXPECT_GT(remote, 0.0);

  // At the free edge sigma_rr = tau = 0, so the hoop stress is E times the
  // hoop strain: that of the hole's two boundary springs at theta = 0, the
  // polygon's vertex (centre.x + a, centre.y).
  NodeId edge_node = 0;
  double best = 1.0;
  for (NodeId n : b.node_sets.at("boundary")) {
    const double d = norm(x[n] - (centre + Vec2{radius, 0.0}));
    if (d < best) best = d, edge_node = n;
  }
  EXPECT_LT(best, 1e-12);
  double strain = 0.0;
  int springs = 0;
  for (std::size_t e = 0; e < model.springs.size(); ++e) {
    const NodeId i = model.springs.node_i[e], j = model.springs.node_j[e];
    if (b.lattice.spring_triangles[e] != 1 || (i != edge_node && j != edge_node)) continue;
    const NodeId other = i == edge_node ? j : i;
    if (std::abs(norm(x[other] - centre) - radius) > 1e-9) continue;  // on the hole, not the outer edge
    strain += dot(model.springs.rest_direction[e], u[j] - u[i]) / model.springs.rest_length[e];
    ++springs;
  }
  EXPECT_EQ(springs, 2);
  const double hoop = 30e9 * strain / springs;
  return hoop / remote;
}

const std::string kCase = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-with-hole.toml";

}  // namespace

TEST(Kirsch, TheHoopStressAtTheHoleIsThreeTimesTheRemoteStressOnAFineRandomLattice) {
  const double kt = stress_concentration(io::build_case(io::load_case(kCase, {"lattice.spacing=0.001"})));
  RecordProperty("stress_concentration", std::to_string(kt));
  EXPECT_NEAR(kt, 3.03, 0.05 * 3.03);
}

TEST(Kirsch, TheHoopStressAtTheHoleIsThreeTimesTheRemoteStressOnAGmshMesh) {
  // The same case with Gmsh's triangles of the domain at the same size.
  std::string mesh = test::read_file(kCase);
  // [lattice]'s random keys, up to [material], become the mesh's.
  const std::size_t from = mesh.find("kind = \"random\""), to = mesh.find("[material]");
  ASSERT_LT(from, to);
  mesh.replace(from, to - from, "kind = \"mesh\"\nelement_size = 0.001\n\n");
  const double kt = stress_concentration(io::build_case(io::parse_case(mesh, "plate-with-hole-mesh.toml")));
  RecordProperty("stress_concentration", std::to_string(kt));
  EXPECT_NEAR(kt, 3.03, 0.05 * 3.03);
}
