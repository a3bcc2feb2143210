// Patch test: a lattice deformed by an affine displacement field carries no
// net force on any particle with a full set of neighbours, whatever the
// spring model; under uniform uniaxial stress at nu = 1/3 only the loaded
// ends feel a force.
#include <gtest/gtest.h>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/springs/spring_stiffness.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

std::vector<Vec2> affine(const LatticeModel& model, double a11, double a12, double a21, double a22, Vec2 b) {
  std::vector<Vec2> u(model.node_count());
  for (std::size_t n = 0; n < u.size(); ++n) {
    const Vec2 X = model.reference_position[n];
    u[n] = Vec2{a11 * X.x + a12 * X.y, a21 * X.x + a22 * X.y} + b;
  }
  return u;
}

double largest(const std::vector<Vec2>& f) {
  double m = 0.0;
  for (const Vec2& x : f) m = std::max(m, norm(x));
  return m;
}

}  // namespace

TEST(PatchTest, AffineDisplacementLeavesInteriorParticlesInEquilibrium) {
  const HexLattice lat = test::small_lattice(12, 9);
  const NodeSet interior = test::interior_nodes(lat);
  ASSERT_GT(interior.size(), 50u);
  for (auto model_kind : {SpringModel::k1, SpringModel::k2, SpringModel::normal_shear, SpringModel::central_area}) {
    for (auto kinematics : {Kinematics::small, Kinematics::finite}) {
      if (model_kind == SpringModel::normal_shear && kinematics == Kinematics::finite) continue;
      const LatticeModel model = build_lattice_model(lat, test::paper_material(0.25), {model_kind, kinematics});
      // Strains of 1e-3 with shear and a rigid shift.
      const auto u = affine(model, 1.0e-3, 0.4e-3, -0.7e-3, 0.6e-3, {2e-4, -1e-4});
      std::vector<Vec2> f(model.node_count());
      compute_lattice_forces(model, u, f);
      const double edge_scale = largest(f);  // edge particles are loaded
      ASSERT_GT(edge_scale, 0.0);
      for (NodeId n : interior)
        EXPECT_LT(norm(f[n]), 1e-12 * edge_scale) << spring_model_name(model_kind) << " node " << n;
    }
  }
}

TEST(PatchTest, UniaxialStressAtOneThirdLeavesFreeEdgesUnloadedAndTheEndsCarryTheStress) {
  // Strain (eps, -eps/3): the diagonal springs do not stretch
  // (eps/4 - eps/3 * 3/4 = 0), only the horizontal ones carry K eps L.
  const int nx = 12, rows = 9;
  const HexLattice lat = test::small_lattice(nx, rows);
  const Material m = test::paper_material(1.0 / 3);
  const NodeSet left = edge_nodes(lat, LatticeEdge::left);
  const NodeSet right = edge_nodes(lat, LatticeEdge::right);
  const auto on_end = [&](NodeId n) {
    return std::binary_search(left.begin(), left.end(), n) || std::binary_search(right.begin(), right.end(), n);
  };
  const double eps = 1e-3;
  std::vector<Vec2> f(lat.node_count());
  double reaction[2] = {0.0, 0.0};
  for (int pass = 0; pass < 2; ++pass) {
    const auto boundary = pass == 0 ? BoundaryTreatment::consistent : BoundaryTreatment::paper;
    const LatticeModel model = build_lattice_model(lat, m, {SpringModel::k1, Kinematics::small, boundary});
    compute_spring_forces(model.springs, model.kinematics, affine(model, eps, 0, 0, -eps / 3, {}), f);
    const double scale = largest(f);
    for (NodeId n = 0; n < lat.node_count(); ++n)
      if (!on_end(n)) EXPECT_LT(norm(f[n]), 1e-12 * scale) << n;
    for (NodeId n : right) reaction[pass] -= f[n].x;
  }
  // sigma = E eps over the height (rows - 1) L sqrt(3)/2 (consistent), as if
  // one row spacing taller with the paper's full edge springs (docs/model.md section 6).
  const double K = spring_stiffness_k1(m);
  const double sigma = 2 * K / (std::sqrt(3.0) * m.thickness) * eps;
  const double height = (rows - 1) * lat.geometry.spacing * std::sqrt(3.0) / 2;
  EXPECT_NEAR(reaction[0], sigma * height * m.thickness, 1e-12 * reaction[0]);
  EXPECT_NEAR(reaction[1] / reaction[0], static_cast<double>(rows) / (rows - 1), 1e-12);
}
