// The linear-triangle FEM reference on the lattice: patch test, forces as
// -dW/du, rigid motions, balance, the exact DEM identity at nu = 1/3
// (docs/model.md section 6), lumped masses and the stability bound.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem/springs/spring_stiffness.hpp"
#include "latdem_fem/fem_model.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/param_names.hpp"

using namespace latdem;
using namespace latdem::fem;

namespace {

HexLattice patch_lattice() {
  return build_hex_lattice(lattice_geometry_from_spacing(0.12, 0.07, 0.01));
}

Material material(double nu, PlaneModel plane = PlaneModel::plane_stress) {
  Material m = test::paper_material(nu);
  m.plane = plane;
  return m;
}

/// u = G X + c for every node.
std::vector<Vec2> affine_displacement(const HexLattice& lat, double gxx, double gxy, double gyx, double gyy, Vec2 c) {
  std::vector<Vec2> u(lat.node_count());
  for (std::size_t n = 0; n < u.size(); ++n) {
    const Vec2 X = lat.position[n];
    u[n] = {gxx * X.x + gxy * X.y + c.x, gyx * X.x + gyy * X.y + c.y};
  }
  return u;
}

double max_norm(const std::vector<Vec2>& v) {
  double m = 0.0;
  for (Vec2 x : v) m = std::max(m, norm(x));
  return m;
}

/// Force scale of a unit strain on one element edge, E s L (N).
double unit_strain_force(const Material& m, double spacing) {
  return m.youngs_modulus * m.thickness * spacing;
}

class FemKinematics : public testing::TestWithParam<Kinematics> {};

std::string kinematics_name(const testing::TestParamInfo<Kinematics>& info) {
  return kinematics_label(info.param);
}

}  // namespace

TEST_P(FemKinematics, AffineDisplacementLeavesInteriorNodesUnloaded) {
  // Patch test: a constant strain is reproduced exactly, so only the free
  // edges, where the stress meets no neighbour, carry force. The finite case
  // uses a large gradient so the Green strain's quadratic part matters.
  const HexLattice lat = patch_lattice();
  const auto model = LinearTriangleModel::setup(lat, material(0.25), GetParam());
  const double scale = GetParam() == Kinematics::small ? 1e-3 : 0.1;
  const auto u = affine_displacement(lat, 1.0 * scale, 0.4 * scale, -0.7 * scale, -0.5 * scale, {1e-4, -2e-4});
  std::vector<Vec2> f(lat.node_count());
  (void)model.compute(u, f, false);
  const double reference = max_norm(f);
  ASSERT_GT(reference, 0.0);
  const NodeSet interior = test::interior_nodes(lat);
  ASSERT_FALSE(interior.empty());
  for (NodeId n : interior) EXPECT_LT(norm(f[n]), 1e-12 * reference) << "node " << n;
}

TEST_P(FemKinematics, ForcesAreMinusTheEnergyGradient) {
  // Displacements of 1e-3 m on L = 1e-2 m: strains of order 0.1, where the
  // finite kinematics is far from linear.
  const HexLattice lat = test::small_lattice(5, 4);
  const auto model = LinearTriangleModel::setup(lat, material(0.3, PlaneModel::plane_strain), GetParam());
  auto u = test::random_displacement(lat.node_count(), 1e-3, 7);
  std::vector<Vec2> f(lat.node_count()), scratch(lat.node_count());
  (void)model.compute(u, f, false);
  const double scale = max_norm(f);
  const double h = 1e-8;  // m; central difference error ~ (h/L)^2 of the force
  for (std::size_t n = 0; n < u.size(); ++n) {
    for (double Vec2::*c : {&Vec2::x, &Vec2::y}) {
      const double saved = u[n].*c;
      u[n].*c = saved + h;
      const double w_plus = model.compute(u, scratch, true);
      u[n].*c = saved - h;
      const double w_minus = model.compute(u, scratch, true);
      u[n].*c = saved;
      EXPECT_NEAR(f[n].*c, -(w_plus - w_minus) / (2.0 * h), 1e-7 * scale) << "node " << n;
    }
  }
}

TEST_P(FemKinematics, ForcesAddToZero) {
  const HexLattice lat = test::small_lattice(6, 5);
  const auto model = LinearTriangleModel::setup(lat, material(0.2), GetParam());
  const auto u = test::random_displacement(lat.node_count(), 1e-3, 3);
  std::vector<Vec2> f(lat.node_count());
  (void)model.compute(u, f, false);
  Vec2 total;
  double moment = 0.0, scale = 0.0;
  for (std::size_t n = 0; n < f.size(); ++n) {
    total += f[n];
    moment += cross(lat.position[n] + u[n], f[n]);
    scale += norm(f[n]);
  }
  EXPECT_LT(norm(total), 1e-12 * scale);
  // P F^T is symmetric (the Cauchy stress), so the finite forces also carry
  // no moment about the current positions.
  if (GetParam() == Kinematics::finite) EXPECT_LT(std::abs(moment), 1e-12 * scale * 0.1);
}

TEST_P(FemKinematics, SmallKinematicsIsMinusKu) {
  // Matrix-free forces against the assembled stiffness; for finite
  // kinematics at tiny displacements, K is the tangent at u = 0.
  const HexLattice lat = test::small_lattice(6, 5);
  const auto model = LinearTriangleModel::setup(lat, material(0.25), GetParam());
  const double amplitude = GetParam() == Kinematics::small ? 1e-3 : 1e-9;
  const auto u = test::random_displacement(lat.node_count(), amplitude, 5);
  std::vector<Vec2> f(lat.node_count());
  const double energy = model.compute(u, f, true);
  Eigen::VectorXd uv(2 * static_cast<Eigen::Index>(u.size()));
  for (std::size_t n = 0; n < u.size(); ++n) uv.segment<2>(2 * static_cast<Eigen::Index>(n)) << u[n].x, u[n].y;
  const Eigen::VectorXd Ku = model.assemble_stiffness() * uv;
  const double tolerance = GetParam() == Kinematics::small ? 1e-12 : 1e-6;  // finite: strain 1e-7
  for (std::size_t n = 0; n < u.size(); ++n) {
    const auto i = 2 * static_cast<Eigen::Index>(n);
    EXPECT_NEAR(f[n].x, -Ku[i], tolerance * Ku.cwiseAbs().maxCoeff());
    EXPECT_NEAR(f[n].y, -Ku[i + 1], tolerance * Ku.cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(energy, 0.5 * uv.dot(Ku), tolerance * 0.5 * uv.dot(Ku));
}

INSTANTIATE_TEST_SUITE_P(Kinematics, FemKinematics, testing::Values(Kinematics::small, Kinematics::finite),
                         kinematics_name);

TEST(FemModel, FiniteRigidRotationAndTranslationCarryNoForceOrEnergy) {
  const HexLattice lat = patch_lattice();
  const Material m = material(0.25);
  const auto model = LinearTriangleModel::setup(lat, m, Kinematics::finite);
  const double angle = std::numbers::pi / 6.0;
  const double c = std::cos(angle), s = std::sin(angle);
  // x = R X + t, so u = (R - I) X + t.
  const auto u = affine_displacement(lat, c - 1.0, -s, s, c - 1.0, {0.03, -0.02});
  std::vector<Vec2> f(lat.node_count());
  const double energy = model.compute(u, f, true);
  // Round-off only: the equivalent of a strain of 1e-12.
  const double force_scale = unit_strain_force(m, 0.01);
  EXPECT_LT(max_norm(f), 1e-12 * force_scale);
  const double volume = 0.12 * 0.07 * m.thickness;
  EXPECT_LT(std::abs(energy), 1e-24 * m.youngs_modulus * volume);
  // The same motion is far from force-free for small kinematics, which
  // reads (R - I) as a strain: the check above is not vacuous.
  const auto linear = LinearTriangleModel::setup(lat, m, Kinematics::small);
  EXPECT_GT(linear.compute(u, f, true), 1e-3 * m.youngs_modulus * volume);
}

TEST(FemModel, SmallRigidMotionsCarryNoForce) {
  const HexLattice lat = patch_lattice();
  const Material m = material(0.25);
  const auto model = LinearTriangleModel::setup(lat, m, Kinematics::small);
  // Translation plus an infinitesimal rotation u = theta (-y, x).
  const double theta = 1e-3;
  const auto u = affine_displacement(lat, 0.0, -theta, theta, 0.0, {1e-4, 2e-4});
  std::vector<Vec2> f(lat.node_count());
  (void)model.compute(u, f, true);
  EXPECT_LT(max_norm(f), 1e-12 * unit_strain_force(m, 0.01) * theta);
}

TEST(FemModel, LumpedMassesAddUpToThePlate) {
  const HexLattice lat = patch_lattice();
  const Material m = material(0.25);
  const auto model = LinearTriangleModel::setup(lat, m, Kinematics::small);
  EXPECT_EQ(model.node_count(), lat.node_count());
  EXPECT_EQ(model.element_count(), lat.triangle_count());
  const auto mass = model.lumped_mass();
  double total = 0.0;
  for (double x : mass) total += x;
  const double area = static_cast<double>(lat.triangle_count()) * lattice_triangle_area(lat.geometry.spacing);
  EXPECT_NEAR(total, m.density * m.thickness * area, 1e-12 * total);
  // Interior nodes carry a whole hexagon, the paper's Eq. 2.
  for (NodeId n : test::interior_nodes(lat)) EXPECT_NEAR(mass[n], particle_mass(0.01, m), 1e-12 * mass[n]);
}

TEST(FemModel, EqualsConsistentK1LatticeAtOneThird) {
  // docs/model.md section 6: at nu = 1/3, plane stress, small kinematics, one
  // triangle's three half-springs K1/2 have exactly the linear triangle's
  // energy, so the consistent-boundary DEM and the FEM are one system.
  const HexLattice lat = patch_lattice();
  const auto relative_difference = [&](double nu) {
    const Material m = material(nu);
    const auto fem = LinearTriangleModel::setup(lat, m, Kinematics::small);
    const LatticeModel dem =
        build_lattice_model(lat, m, {SpringModel::k1, Kinematics::small, BoundaryTreatment::consistent});
    const Eigen::SparseMatrix<double> K_dem = assemble_small_strain_stiffness(dem.springs, dem.node_count());
    const Eigen::SparseMatrix<double> diff = fem.assemble_stiffness() - K_dem;
    const auto fem_mass = fem.lumped_mass();
    for (std::size_t n = 0; n < fem_mass.size(); ++n) EXPECT_NEAR(fem_mass[n], dem.mass[n], 1e-12 * dem.mass[n]);
    return diff.coeffs().cwiseAbs().maxCoeff() / K_dem.coeffs().cwiseAbs().maxCoeff();
  };
  EXPECT_LT(relative_difference(1.0 / 3.0), 1e-12);
  // Away from 1/3 the element adds a term in the square of its area change:
  // the identity is not a triviality of the comparison.
  EXPECT_GT(relative_difference(0.25), 1e-2);
}

TEST(FemModel, HistoriesEqualConsistentK1LatticeAtOneThird) {
  // The same identity seen by the integrator: a free plate released from a
  // random shape moves the same under both force laws, to round-off.
  const HexLattice lat = test::small_lattice(8, 6);
  const Material m = material(1.0 / 3.0);
  const LatticeModel dem =
      build_lattice_model(lat, m, {SpringModel::k1, Kinematics::small, BoundaryTreatment::consistent});
  auto fem = std::make_shared<LinearTriangleModel>(LinearTriangleModel::setup(lat, m, Kinematics::small));
  LatticeModel particles = dem;
  particles.springs = {};
  particles.mass = fem->lumped_mass();
  for (std::size_t n = 0; n < particles.mass.size(); ++n) particles.inverse_mass[n] = 1.0 / particles.mass[n];
  const double dt = 0.5 * 2.0 / std::sqrt(fem->max_frequency_squared_bound(particles.mass));
  Simulation a(SimulationSetup{dem, {}, {}, dt, 0.0});
  Simulation b(SimulationSetup{particles, {}, {}, dt, 0.0, fem});
  const auto u0 = test::random_displacement(lat.node_count(), 1e-6, 11);
  std::copy(u0.begin(), u0.end(), a.mutable_displacement().begin());
  std::copy(u0.begin(), u0.end(), b.mutable_displacement().begin());
  a.refresh();
  b.refresh();
  for (int step = 0; step < 500; ++step) {
    a.step();
    b.step();
  }
  double worst = 0.0;
  for (std::size_t n = 0; n < lat.node_count(); ++n)
    worst = std::max(worst, norm(a.displacement()[n] - b.displacement()[n]));
  EXPECT_LT(worst, 1e-10 * 1e-6);
  EXPECT_NEAR(a.elastic_energy(), b.elastic_energy(), 1e-10 * a.elastic_energy());
}

TEST(FemModel, StabilityBoundIsSafeAndWithinAFactorTwo) {
  // Exact lambda_max(M^-1 K) of a small mesh (102 dof) from the dense
  // symmetric problem M^-1/2 K M^-1/2, several materials. With the FEM's own
  // lumped masses the bound is 1.32-1.54 times the exact value. The paper's
  // uniform masses make the edge particles heavier, which lowers the exact
  // value but not the bound (set at interior nodes): up to 2.0 times, at
  // plane strain nu = 0.4 on this plate; safe all the same.
  const HexLattice lat = test::small_lattice(8, 6);
  for (const Material& m : {material(0.25), material(1.0 / 3.0), material(0.4, PlaneModel::plane_strain)}) {
    const auto model = LinearTriangleModel::setup(lat, m, Kinematics::small);
    const std::vector<double> lumped = model.lumped_mass();
    const std::vector<double> uniform(lat.node_count(), particle_mass(lat.geometry.spacing, m));
    for (const auto* mass : {&lumped, &uniform}) {
      const Eigen::MatrixXd K = Eigen::MatrixXd(model.assemble_stiffness());
      Eigen::VectorXd inv_sqrt_m(K.rows());
      for (Eigen::Index d = 0; d < K.rows(); ++d)
        inv_sqrt_m[d] = 1.0 / std::sqrt((*mass)[static_cast<std::size_t>(d / 2)]);
      const Eigen::MatrixXd A = inv_sqrt_m.asDiagonal() * K * inv_sqrt_m.asDiagonal();
      const double exact =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
      const double bound = model.max_frequency_squared_bound(*mass);
      EXPECT_GE(bound, exact * (1.0 - 1e-12));
      EXPECT_LE(bound, (mass == &lumped ? 2.0 : 2.5) * exact);
      std::printf("nu = %.4f %s, %s masses: bound / exact = %.4f\n", m.poisson_ratio,
                  m.plane == PlaneModel::plane_stress ? "plane stress" : "plane strain",
                  mass == &lumped ? "lumped" : "uniform", bound / exact);
    }
  }
}

TEST(FemModel, RefusesMismatchedArrays) {
  const HexLattice lat = test::small_lattice(4, 3);
  const auto model = LinearTriangleModel::setup(lat, material(0.25), Kinematics::small);
  std::vector<Vec2> u(lat.node_count()), f(lat.node_count() - 1);
  EXPECT_THROW((void)model.compute(u, f, false), std::invalid_argument);
  EXPECT_THROW((void)model.max_frequency_squared_bound(std::vector<double>(3, 1.0)), std::invalid_argument);
}
