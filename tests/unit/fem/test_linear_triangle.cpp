// One linear triangle: its shape-function gradients reproduce linear fields,
// and its stiffness reproduces the material for a uniform strain.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "latdem_fem/linear_triangle.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;
using namespace latdem::fem;

namespace {

// A lattice triangle (L = 10 mm, counter-clockwise) and a skewed one, so the
// checks do not rest on the equilateral symmetry.
struct Nodes {
  Vec2 x0, x1, x2;
};
const Nodes kLatticeTriangle{{0.0, 0.0}, {0.01, 0.0}, {0.005, 0.01 * 0.8660254037844386}};
const Nodes kSkewTriangle{{0.003, -0.001}, {0.014, 0.002}, {-0.002, 0.009}};

LinearTriangle make(const Nodes& n) { return LinearTriangle::from_nodes(n.x0, n.x1, n.x2); }

/// Nodal displacements of the uniform strain field u = eps X (eps symmetric,
/// built from the Voigt strain with engineering shear).
ElementVector uniform_strain_field(const Nodes& n, const Eigen::Vector3d& e) {
  ElementVector u;
  int a = 0;
  for (Vec2 x : {n.x0, n.x1, n.x2}) {
    u[2 * a] = e[0] * x.x + 0.5 * e[2] * x.y;
    u[2 * a + 1] = 0.5 * e[2] * x.x + e[1] * x.y;
    ++a;
  }
  return u;
}

Material material(PlaneModel plane) {
  Material m = test::paper_material(0.25);
  m.plane = plane;
  return m;
}

}  // namespace

TEST(LinearTriangle, AreaAndGradientsReproduceLinearFields) {
  for (const Nodes& n : {kLatticeTriangle, kSkewTriangle}) {
    const LinearTriangle t = make(n);
    EXPECT_NEAR(t.area, 0.5 * cross(n.x1 - n.x0, n.x2 - n.x0), 1e-20);
    // sum_a grad N_a = 0 (a constant field has no gradient) and
    // sum_a X_a (x) grad N_a = I (the field X has gradient I).
    Vec2 sum;
    double xx = 0, xy = 0, yx = 0, yy = 0;
    int a = 0;
    for (Vec2 x : {n.x0, n.x1, n.x2}) {
      const Vec2 g = t.shape_gradient[static_cast<std::size_t>(a++)];
      sum += g;
      xx += x.x * g.x;
      xy += x.x * g.y;
      yx += x.y * g.x;
      yy += x.y * g.y;
    }
    EXPECT_LT(norm(sum), 1e-12 * norm(t.shape_gradient[0]));
    EXPECT_NEAR(xx, 1.0, 1e-13);
    EXPECT_NEAR(yy, 1.0, 1e-13);
    EXPECT_NEAR(xy, 0.0, 1e-13);
    EXPECT_NEAR(yx, 0.0, 1e-13);
  }
  // The lattice triangle's area is sqrt(3)/4 L^2.
  EXPECT_NEAR(make(kLatticeTriangle).area, lattice_triangle_area(0.01), 1e-12 * lattice_triangle_area(0.01));
}

TEST(LinearTriangle, RefusesClockwiseAndDegenerateNodes) {
  const Nodes n = kLatticeTriangle;
  EXPECT_THROW((void)LinearTriangle::from_nodes(n.x0, n.x2, n.x1), std::invalid_argument);
  EXPECT_THROW((void)LinearTriangle::from_nodes(n.x0, n.x1, 2.0 * n.x1), std::invalid_argument);
}

TEST(LinearTriangle, VoigtMatrixIsTheMaterialsElasticityMatrix) {
  const ElasticityMatrix2D d = elasticity_matrix(material(PlaneModel::plane_strain));
  const Eigen::Matrix3d D = voigt_elasticity(d);
  EXPECT_EQ(D(0, 0), d.d11);
  EXPECT_EQ(D(1, 1), d.d11);
  EXPECT_EQ(D(0, 1), d.d12);
  EXPECT_EQ(D(1, 0), d.d12);
  EXPECT_EQ(D(2, 2), d.d33);
  EXPECT_EQ(D(0, 2), 0.0);
  EXPECT_EQ(D(1, 2), 0.0);
}

TEST(LinearTriangle, UniformStrainGivesTheMaterialsEnergyAndForces) {
  const Eigen::Vector3d eps(1.2e-3, -0.7e-3, 0.9e-3);  // exx, eyy, gxy
  for (PlaneModel plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
    const Material m = material(plane);
    const Eigen::Matrix3d D = voigt_elasticity(elasticity_matrix(m));
    for (const Nodes& n : {kLatticeTriangle, kSkewTriangle}) {
      const LinearTriangle t = make(n);
      const ElementVector u = uniform_strain_field(n, eps);
      const ElementMatrix Ke = t.element_stiffness(D, m.thickness);
      // B recovers the imposed strain exactly: the element is exact for it.
      const Eigen::Vector3d e = t.strain_displacement() * u;
      EXPECT_LT((e - eps).norm(), 1e-13 * eps.norm());
      // W = (1/2) eps^T D eps A s.
      const double expected_energy = 0.5 * eps.dot(D * eps) * t.area * m.thickness;
      EXPECT_NEAR(0.5 * u.dot(Ke * u), expected_energy, 1e-13 * expected_energy);
      // K_e u = A s B^T sigma, sigma = D eps: the nodal forces of the stress.
      const ElementVector expected_force = t.area * m.thickness * t.strain_displacement().transpose() * (D * eps);
      EXPECT_LT((Ke * u - expected_force).norm(), 1e-13 * expected_force.norm());
    }
  }
}

TEST(LinearTriangle, StiffnessIsSymmetricWithThreeRigidModes) {
  const Material m = material(PlaneModel::plane_stress);
  const ElementMatrix Ke = make(kSkewTriangle).element_stiffness(voigt_elasticity(elasticity_matrix(m)), m.thickness);
  EXPECT_LT((Ke - Ke.transpose()).norm(), 1e-14 * Ke.norm());
  const Eigen::SelfAdjointEigenSolver<ElementMatrix> solver(Ke);
  const auto lambda = solver.eigenvalues();  // ascending
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(lambda[k]), 1e-12 * lambda[5]) << k;
  for (int k = 3; k < 6; ++k) EXPECT_GT(lambda[k], 1e-3 * lambda[5]) << k;
  // The three zero modes are the small rigid motions: two translations and
  // the rotation u = (-y, x).
  ElementVector rotation;
  const Nodes n = kSkewTriangle;
  rotation << -n.x0.y, n.x0.x, -n.x1.y, n.x1.x, -n.x2.y, n.x2.x;
  EXPECT_LT((Ke * rotation).norm(), 1e-12 * Ke.norm() * rotation.norm());
}
