// The triangles' stress field: a uniform strain gives every triangle, of
// any shape, the stress D eps of the material; a rigid motion none.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/triangle_stress.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

TEST(TriangleStress, AUniformStrainGivesEveryTriangleTheMaterialsStress) {
  const HexLattice lat = test::small_lattice(6, 5);
  std::vector<Vec2> X = lat.position;
  X[10] += Vec2{0.002, -0.001};  // irregular triangles around node 10
  const double exx = 2e-4, eyy = -5e-5, gxy = 1e-4;
  std::vector<Vec2> u(X.size());
  for (std::size_t n = 0; n < X.size(); ++n)
    u[n] = {exx * X[n].x + 0.5 * gxy * X[n].y, 0.5 * gxy * X[n].x + eyy * X[n].y};
  for (const PlaneModel plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
    Material m = test::paper_material(0.3);
    m.plane = plane;
    const ElasticityMatrix2D d = elasticity_matrix(m);
    const double sxx = d.d11 * exx + d.d12 * eyy, syy = d.d12 * exx + d.d11 * eyy, sxy = d.d33 * gxy;
    for (const TriangleStress& s : triangle_stresses(X, lat.triangle_nodes, u, m)) {
      EXPECT_NEAR(s.xx, sxx, 1e-9 * std::abs(sxx));
      EXPECT_NEAR(s.yy, syy, 1e-9 * std::abs(sxx));
      EXPECT_NEAR(s.xy, sxy, 1e-9 * std::abs(sxx));
      EXPECT_NEAR(s.max_principal(), 0.5 * (sxx + syy) + std::hypot(0.5 * (sxx - syy), sxy), 1e-9 * std::abs(sxx));
    }
  }
  // A small rigid rotation (linearised) and a translation carry no stress.
  std::vector<Vec2> rigid(X.size());
  for (std::size_t n = 0; n < X.size(); ++n) rigid[n] = Vec2{-1e-6 * X[n].y, 1e-6 * X[n].x} + Vec2{3e-4, -1e-4};
  for (const TriangleStress& s : triangle_stresses(X, lat.triangle_nodes, rigid, test::paper_material(0.3)))
    EXPECT_LT(s.von_mises(), 1e-9 * 17.1e9 * 1e-6);
}
