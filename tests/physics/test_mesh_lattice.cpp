// Physics on a Gmsh mesh lattice (latdem_io/setup/gmsh_mesh.hpp): the
// triangle_springs model on a mesh of a plate with a hole, read from a .msh
// file or meshed from the domain, passes the patch test for any Poisson's
// ratio, plane stress and plane strain. A uniform strain leaves every interior
// node without net force, the lattice's energy is the continuum's
// 1/2 eps:C:eps times the volume, the boundary nodes carry the consistent
// loads of the uniform stress, and with only the boundary held the interior
// relaxes onto the affine field.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/lattice/domain.hpp"
#include "latdem_io/setup/gmsh_mesh.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

struct Strain {
  double xx, yy, gamma_xy;  // engineering shear strain
};

Material material(double nu, PlaneModel plane) {
  Material m = test::paper_material(nu);
  m.plane = plane;
  return m;
}

/// u = eps X + omega x X + b: a uniform strain, a small rotation and a shift.
Vec2 affine(const Strain& e, Vec2 X) {
  const double omega = 3e-5;
  return Vec2{e.xx * X.x + 0.5 * e.gamma_xy * X.y - omega * X.y, 0.5 * e.gamma_xy * X.x + e.yy * X.y + omega * X.x} +
         Vec2{2e-5, -1e-5};
}

/// The plate with a hole, 1 m x 0.5 m with a hole of radius 0.1 m at (0.5, 0.25): the .msh fixture and the domain
/// meshed by mesh_domain at 0.05 m. "right" names the nodes on x = 1 in both.
std::vector<std::pair<std::string, MeshLattice>> meshes() {
  std::vector<std::pair<std::string, MeshLattice>> out;
  out.emplace_back("plate_with_hole.msh",
                   read_gmsh_mesh(std::filesystem::path(LATDEM_SOURCE_DIR) / "tests/data/gmsh/plate_with_hole.msh"));
  DomainPrimitive plate, hole;
  plate.kind = DomainPrimitive::Kind::rectangle;
  plate.min = {0, 0};
  plate.max = {1, 0.5};
  hole.kind = DomainPrimitive::Kind::disc;
  hole.cut = true;
  hole.centre = {0.5, 0.25};
  hole.radius = 0.1;
  MeshLattice meshed = mesh_domain(domain_boundary(Domain{{plate, hole}}, 0.05), 0.05, 100000);
  auto& right = meshed.node_groups["right"];
  for (NodeId n = 0; n < meshed.triangulation.node_count(); ++n)
    if (meshed.triangulation.position[n].x == 1.0) right.push_back(n);
  out.emplace_back("mesh_domain", std::move(meshed));
  return out;
}

std::vector<std::uint8_t> on_boundary(const Triangulation& t) {
  std::vector<std::uint8_t> out(t.node_count(), 0);
  for (std::size_t e = 0; e < t.spring_count(); ++e)
    if (t.spring_triangles[e] == 1) out[t.spring_i[e]] = out[t.spring_j[e]] = 1;
  return out;
}

double area(const Triangulation& t) {
  double a = 0.0;
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    const Vec2 p = t.position[t.triangle_nodes[3 * k]], q = t.position[t.triangle_nodes[3 * k + 1]],
               r = t.position[t.triangle_nodes[3 * k + 2]];
    a += 0.5 * cross(q - p, r - p);
  }
  return a;
}

/// The length of the boundary segment from the corner `corner` along y = corner.y.
double first_segment_along_x(const Triangulation& t, Vec2 corner) {
  double best = 1e9;
  for (const Vec2 p : t.position)
    if (p.y == corner.y && p.x != corner.x) best = std::min(best, std::abs(p.x - corner.x));
  return best;
}

const Strain kStrains[] = {{1e-4, -3e-5, 5e-5}, {-2e-5, 7e-5, -1e-4}};

}  // namespace

TEST(MeshLattice, UniformStrainLeavesInteriorNodesForceFreeWithTheContinuumsEnergyAndEdgeLoads) {
  for (const auto& [name, mesh] : meshes()) {
    const Triangulation& t = mesh.triangulation;
    const std::vector<std::uint8_t> boundary = on_boundary(t);
    const std::vector<NodeId>& right = mesh_node_group(mesh, "right");
    ASSERT_GE(right.size(), 6u) << name;
    for (const PlaneModel plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
      for (const double nu : {0.0, 0.25, 0.45}) {
        const Material m = material(nu, plane);
        const LatticeModel model = build_lattice_model(
            t, m, {SpringModel::triangle_springs, Kinematics::small, BoundaryTreatment::consistent});
        const ElasticityMatrix2D d = elasticity_matrix(m);
        for (const Strain& e : kStrains) {
          std::vector<Vec2> u(t.node_count()), f(t.node_count());
          for (std::size_t n = 0; n < u.size(); ++n) u[n] = affine(e, t.position[n]);
          compute_lattice_forces(model, u, f);
          double edge_scale = 0.0;
          for (const Vec2 x : f) edge_scale = std::max(edge_scale, norm(x));
          ASSERT_GT(edge_scale, 0.0);
          for (std::size_t n = 0; n < f.size(); ++n)
            if (!boundary[n]) EXPECT_LT(norm(f[n]), 1e-12 * edge_scale) << name << " nu " << nu << " node " << n;

          // Energy: V W, W = 1/2 eps:C:eps.
          const double sxx = d.d11 * e.xx + d.d12 * e.yy, syy = d.d12 * e.xx + d.d11 * e.yy, sxy = d.d33 * e.gamma_xy;
          const double w = 0.5 * (sxx * e.xx + syy * e.yy + sxy * e.gamma_xy);
          const double volume = area(t) * m.thickness;
          EXPECT_NEAR(lattice_elastic_energy(model, u), volume * w, 1e-10 * volume * w) << name << " nu " << nu;

          // The right edge x = 1 carries sigma n over its height 0.5, plus at its two corners half of the
          // first top and bottom segments' tractions sigma (0, +-1): the consistent loads of a uniform stress.
          Vec2 applied;
          for (const NodeId n : right) applied -= f[n];
          const double top = first_segment_along_x(t, {1, 0.5}), bottom = first_segment_along_x(t, {1, 0});
          const Vec2 expected =
              m.thickness * (0.5 * Vec2{sxx, sxy} + 0.5 * top * Vec2{sxy, syy} - 0.5 * bottom * Vec2{sxy, syy});
          EXPECT_NEAR(applied.x, expected.x, 1e-10 * edge_scale) << name << " nu " << nu;
          EXPECT_NEAR(applied.y, expected.y, 1e-10 * edge_scale) << name << " nu " << nu;
        }
      }
    }
  }
}

TEST(MeshLattice, WithItsBoundaryHeldTheInteriorRelaxesOntoTheAffineField) {
  for (const auto& [name, mesh] : meshes()) {
    const Triangulation& t = mesh.triangulation;
    const std::vector<std::uint8_t> boundary = on_boundary(t);
    for (const PlaneModel plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
      for (const double nu : {0.0, 0.25, 0.45}) {
        const Material m = material(nu, plane);
        const LatticeModel model = build_lattice_model(
            t, m, {SpringModel::triangle_springs, Kinematics::small, BoundaryTreatment::consistent});
        const Strain& e = kStrains[0];
        std::vector<PrescribedComponent> held;
        for (std::size_t n = 0; n < t.node_count(); ++n) {
          if (!boundary[n]) continue;
          const Vec2 u = affine(e, t.position[n]);
          held.push_back({static_cast<NodeId>(n), 0, u.x});
          held.push_back({static_cast<NodeId>(n), 1, u.y});
        }
        const std::vector<Vec2> none(t.node_count());
        const std::vector<Vec2> u = solve_linear_static(model, held, none);
        for (std::size_t n = 0; n < t.node_count(); ++n)
          EXPECT_LT(norm(u[n] - affine(e, t.position[n])), 1e-12 * 1e-4) << name << " nu " << nu << " node " << n;
      }
    }
  }
}
