// A traction on a boundary part ([[loads]] traction, Pa) becomes the nodal
// forces of linear edges (each particle its tributary length): it adds up to
// traction x thickness x length, and, on triangle_springs, pulls a plate into
// exactly the uniform stress it prescribes (the patch test with loads).
#include <gtest/gtest.h>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/triangle_stress.hpp"
#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

namespace {

const char* kPlate =
    "[plate]\nlength = 0.2\nheight = 0.1\nthickness = 0.01\n"
    "[lattice]\nkind = \"random\"\nspacing = 0.006\nseed = 5\n"
    "[material]\nyoungs_modulus = 30e9\npoisson_ratio = 0.2\ndensity = 2400.0\n"
    "[springs]\nmodel = \"triangle_springs\"\n[time]\ndt = \"auto\"\nsteps = 10\n"
    "[node_sets]\npulled = { segment = { from = [0.2, 0.0], to = [0.2, 0.1] } }\n"
    "[[loads]]\nname = \"pull\"\nnodes = \"pulled\"\ntraction = [2e6, 5e5]\n";

}  // namespace

TEST(Traction, AddsUpToTractionTimesAreaAndPullsAUniformStress) {
  const io::BuiltCase b = io::build_case(io::parse_case(kPlate, "traction.toml"));
  const NodalLoad& load = b.setup.loads.at(0);
  std::vector<Vec2> f(b.lattice.node_count());
  add_nodal_load(load, 0.0, f);
  Vec2 total;
  for (const Vec2& x : f) total += x;
  EXPECT_NEAR(total.x, 2e6 * 0.01 * 0.1, 1e-9 * 2e3);
  EXPECT_NEAR(total.y, 5e5 * 0.01 * 0.1, 1e-9 * 2e3);

  // Held on the left edge by the reaction of the same traction (so the plate
  // is in equilibrium without walls), one corner pinned against rigid motion,
  // and the stress must be (sxx, sxy) = (2, 0.5) MPa, syy = 0, everywhere.
  std::vector<Vec2> external = f;
  std::vector<double> hold_length(b.lattice.node_count(), 0.0);
  const NodeSet& left = b.node_sets.at("left");
  double left_length = 0.0;
  for (std::size_t e = 0; e < b.lattice.spring_count(); ++e) {
    const NodeId i = b.lattice.spring_i[e], j = b.lattice.spring_j[e];
    if (b.lattice.spring_triangles[e] != 1 || b.lattice.position[i].x != 0.0 || b.lattice.position[j].x != 0.0)
      continue;
    const double half = 0.5 * norm(b.lattice.position[j] - b.lattice.position[i]);
    hold_length[i] += half;
    hold_length[j] += half;
    left_length += 2 * half;
  }
  EXPECT_NEAR(left_length, 0.1, 1e-12);
  for (NodeId n : left) external[n] -= (hold_length[n] * 0.01) * Vec2{2e6, 5e5};
  // The shear along the edges turns the plate: balance the moment by the
  // top and bottom edges' shear, as the uniform stress needs (sxy on y = 0, B).
  for (std::size_t e = 0; e < b.lattice.spring_count(); ++e) {
    const NodeId i = b.lattice.spring_i[e], j = b.lattice.spring_j[e];
    const double yi = b.lattice.position[i].y, yj = b.lattice.position[j].y;
    if (b.lattice.spring_triangles[e] != 1 || yi != yj || (yi != 0.0 && yi != 0.1)) continue;
    const double half = 0.5 * norm(b.lattice.position[j] - b.lattice.position[i]) * 0.01;
    const Vec2 t = yi == 0.0 ? Vec2{-5e5, 0.0} : Vec2{5e5, 0.0};  // sigma . n with n = -y, +y
    external[i] += half * t;
    external[j] += half * t;
  }
  const NodeId corner = left.front();
  const std::vector<PrescribedComponent> pin = {{corner, 0, 0.0}, {corner, 1, 0.0}, {left.back(), 0, 0.0}};
  const std::vector<Vec2> u = solve_linear_static(b.setup.model, pin, external);
  const Material m{30e9, 0.2, 2400.0, 0.01, PlaneModel::plane_stress};
  for (const TriangleStress& s : triangle_stresses(b.lattice.position, b.lattice.triangle_nodes, u, m)) {
    EXPECT_NEAR(s.xx, 2e6, 1e-6 * 2e6);
    EXPECT_NEAR(s.yy, 0.0, 1e-6 * 2e6);
    EXPECT_NEAR(s.xy, 5e5, 1e-6 * 2e6);
  }
}

TEST(Traction, NeedsAStretchOfBoundaryAndOneOfForceOrTraction) {
  std::string lonely = kPlate;
  lonely.replace(lonely.find("pulled = { segment"), 0,
                 "pulled_point = { circle = { centre = [0.1, 0.05], radius = 0.004 } }\n");
  lonely.replace(lonely.find("nodes = \"pulled\""), 16, "nodes = \"pulled_point\"");
  EXPECT_THROW(io::build_case(io::parse_case(lonely, "traction.toml")), io::CaseError);
  std::string both = kPlate;
  both += "force = [1.0, 0.0]\n";
  EXPECT_THROW(io::parse_case(both, "traction.toml"), io::CaseError);
}
