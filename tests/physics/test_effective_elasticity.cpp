// The lattice as a continuum: a long strip stretched statically between two
// walls shows, in its middle, the modulus and Poisson's ratio of docs/model.md
// section 3. K1 and K2 give nu = 1/3 and E = 2K/(sqrt(3) s) whatever the
// material; normal+shear springs give the material's own E and nu.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/springs/spring_stiffness.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

struct Measured {
  double youngs_modulus;
  double poisson_ratio;
};

/// Stretches a strip of nx x rows by 1e-4 of its length: left end ux = 0,
/// right end ux = delta, uy free except one node; reads the strain in the
/// middle third and the stress from the wall reaction over the strip's
/// height (rows - 1) L sqrt(3)/2, or `rows` L sqrt(3)/2 with `paper_height`.
Measured stretch(const Material& material, SpringModel model_kind, BoundaryTreatment boundary,
                 bool paper_height = false) {
  const int nx = 90, rows = 15;
  const HexLattice lat = test::small_lattice(nx, rows);
  const LatticeModel model = build_lattice_model(lat, material, {model_kind, Kinematics::small, boundary});
  const double L = lat.geometry.spacing;
  const double length = nx * L;
  const double delta = 1e-4 * length;
  std::vector<PrescribedComponent> fixed;
  for (NodeId n : edge_nodes(lat, LatticeEdge::left)) fixed.push_back({n, 0, 0.0});
  for (NodeId n : edge_nodes(lat, LatticeEdge::right)) fixed.push_back({n, 0, delta});
  fixed.push_back({lat.row_start[rows / 2], 1, 0.0});
  const auto u = solve_linear_static(model, fixed, {});

  std::vector<Vec2> f(lat.node_count());
  compute_lattice_forces(model, u, f);
  double reaction = 0.0;
  for (NodeId n : edge_nodes(lat, LatticeEdge::right)) reaction -= f[n].x;

  // Strain from the middle row between x = L/3 and 2L/3; lateral strain from
  // the top and bottom rows at mid-length.
  const int mid = rows / 2;
  const NodeId a = lat.row_start[mid] + nx / 3, b = lat.row_start[mid] + 2 * nx / 3;
  const double exx = (u[b].x - u[a].x) / (lat.position[b].x - lat.position[a].x);
  const NodeId bottom = lat.row_start[0] + nx / 2, top = lat.row_start[rows - 1] + nx / 2;
  const double eyy = (u[top].y - u[bottom].y) / (lat.position[top].y - lat.position[bottom].y);
  const double height = (paper_height ? rows : rows - 1) * L * std::sqrt(3.0) / 2;
  const double stress = reaction / (height * material.thickness);
  return {stress / exx, -eyy / exx};
}

}  // namespace

TEST(EffectiveElasticity, K1LatticeHasModulus2KOverRoot3sAndPoissonRatioOneThird) {
  for (double nu : {0.1, 0.25, 0.33, 0.4}) {
    const Material m = test::paper_material(nu);
    const auto expected = central_lattice_elastic_constants(spring_stiffness_k1(m), m.thickness);
    const Measured got = stretch(m, SpringModel::k1, BoundaryTreatment::consistent);
    EXPECT_NEAR(got.youngs_modulus / expected.youngs_modulus, 1.0, 1e-3) << "nu = " << nu;
    EXPECT_NEAR(got.poisson_ratio / (1.0 / 3), 1.0, 1e-3) << "nu = " << nu;
  }
}

TEST(EffectiveElasticity, K2LatticeAlsoKeepsPoissonRatioOneThird) {
  const Material m = test::paper_material(0.2);
  const auto expected = central_lattice_elastic_constants(spring_stiffness_k2(m), m.thickness);
  const Measured got = stretch(m, SpringModel::k2, BoundaryTreatment::consistent);
  EXPECT_NEAR(got.youngs_modulus / expected.youngs_modulus, 1.0, 1e-3);
  EXPECT_NEAR(got.poisson_ratio / (1.0 / 3), 1.0, 1e-3);
}

TEST(EffectiveElasticity, NormalShearLatticeHasTheMaterialsModulusAndPoissonRatio) {
  for (double nu : {0.0, 0.1, 0.25, 1.0 / 3}) {
    const Material m = test::paper_material(nu);
    const Measured got = stretch(m, SpringModel::normal_shear, BoundaryTreatment::consistent);
    EXPECT_NEAR(got.youngs_modulus / m.youngs_modulus, 1.0, 1e-3) << "nu = " << nu;
    EXPECT_NEAR(got.poisson_ratio, nu, 1e-3 * std::max(nu, 0.1)) << "nu = " << nu;
  }
}

TEST(EffectiveElasticity, PlaneStrainNormalShearLatticeRespondsWithTheMappedConstants) {
  Material m = test::paper_material(0.2);
  m.plane = PlaneModel::plane_strain;
  // An in-plane stretch of a plane-strain solid has stiffness E/(1-nu^2) and
  // in-plane Poisson's ratio nu/(1-nu).
  const Measured got = stretch(m, SpringModel::normal_shear, BoundaryTreatment::consistent);
  EXPECT_NEAR(got.youngs_modulus / (m.youngs_modulus / (1 - 0.04)), 1.0, 1e-3);
  EXPECT_NEAR(got.poisson_ratio / 0.25, 1.0, 1e-3);
}

TEST(EffectiveElasticity, SpringAreaLatticeHasTheMaterialsModulusAndPoissonRatioForAnyNu) {
  for (auto plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
    for (double nu : {0.1, 0.25, 0.33, 0.45}) {
      Material m = test::paper_material(nu);
      m.plane = plane;
      // In-plane response: plane stress E, nu; plane strain E/(1-nu^2), nu/(1-nu).
      const auto expected = plane_stress_constants(m);
      const Measured got = stretch(m, SpringModel::central_area, BoundaryTreatment::consistent);
      EXPECT_NEAR(got.youngs_modulus / expected.youngs_modulus, 1.0, 1e-3) << "nu = " << nu;
      EXPECT_NEAR(got.poisson_ratio / expected.poisson_ratio, 1.0, 1e-3) << "nu = " << nu;
    }
  }
}

TEST(EffectiveElasticity, PaperBoundaryActsAsIfThePlateWereOneRowTaller) {
  // docs/model.md section 6: with full springs on the free edges, the strip is
  // stiffer than its height says, as if it had one more row spacing.
  const Material m = test::paper_material(1.0 / 3);
  const Measured got = stretch(m, SpringModel::k1, BoundaryTreatment::paper, /*paper_height=*/true);
  EXPECT_NEAR(got.youngs_modulus / m.youngs_modulus, 1.0, 2e-2);
  const Measured naive = stretch(m, SpringModel::k1, BoundaryTreatment::paper, /*paper_height=*/false);
  EXPECT_GT(naive.youngs_modulus / m.youngs_modulus, 1.05);  // 15/14 = 1.071
}
