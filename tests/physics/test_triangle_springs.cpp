// The triangle_springs law: the linear triangle written in its edges'
// elongations. On any triangle, for any Poisson's ratio, its small-strain
// energy is the constant-strain triangle's; so on any triangulation it
// passes the patch test and its lattice has exactly the material's E and nu.
// Its forces are central, balanced and the gradient of its energy, in small
// and finite kinematics.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/lattice/clipped_hex_lattice.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "latdem/lattice/triangulation.hpp"
#include "latdem/springs/spring_stiffness.hpp"
#include "latdem/springs/triangle_springs.hpp"
#include "latdem_fem/fem_model.hpp"
#include "latdem_fem/linear_triangle.hpp"
#include "support/domain_parts.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/spectrum.hpp"

using namespace latdem;

namespace {

Material material(double nu, PlaneModel plane = PlaneModel::plane_stress) {
  return {17.1e9, nu, 2500.0, 0.010, plane};
}

/// The regular lattice with every interior node moved by up to `jitter` L:
/// an irregular triangulation (no triangle flips for jitter < 0.25).
Triangulation jittered_lattice(int nx, int rows, double jitter, unsigned seed) {
  const HexLattice hex = test::small_lattice(nx, rows);
  std::vector<Vec2> x = hex.position;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-jitter * 0.01, jitter * 0.01);
  const double eps = 1e-9;
  const double right = hex.position[hex.row_start[1] - 1].x, top = hex.position.back().y;
  for (auto& p : x) {
    const bool boundary = p.x < eps || p.x > right - 0.5 * 0.01 - eps || p.y < eps || p.y > top - eps;
    if (!boundary) p += Vec2{uni(gen), uni(gen)};
  }
  return triangulation_from_triangles(std::move(x), hex.triangle_nodes);
}

LatticeModel triangle_springs_model(const Triangulation& t, const Material& m, Kinematics kinematics) {
  return build_lattice_model(t, m, {SpringModel::triangle_springs, kinematics, BoundaryTreatment::consistent});
}

}  // namespace

TEST(TriangleSprings, EnergyIsTheLinearTrianglesForAnyShapeAndPoissonRatio) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> coordinate(-0.01, 0.01), displacement(-1e-5, 1e-5);
  for (const PlaneModel plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
    for (const double nu : {-0.5, 0.0, 0.2, 1.0 / 3.0, 0.45}) {
      for (int trial = 0; trial < 20; ++trial) {
        Vec2 p[3] = {
            {coordinate(gen), coordinate(gen)}, {coordinate(gen), coordinate(gen)}, {coordinate(gen), coordinate(gen)}};
        if (cross(p[1] - p[0], p[2] - p[0]) < 0.0) std::swap(p[1], p[2]);
        if (std::abs(cross(p[1] - p[0], p[2] - p[0])) < 1e-6) continue;  // keep the triangle away from degenerate
        const Material mat = material(nu, plane);
        const TriangleEdgeStiffness m = triangle_edge_stiffness(p[0], p[1], p[2], mat);
        Vec2 u[3];
        fem::ElementVector ue;
        for (int a = 0; a < 3; ++a) {
          u[a] = {displacement(gen), displacement(gen)};
          ue[2 * a] = u[a].x;
          ue[2 * a + 1] = u[a].y;
        }
        double h[3];
        for (int k = 0; k < 3; ++k) {
          const Vec2 edge = p[(k + 1) % 3] - p[k];
          h[k] = dot((1.0 / norm(edge)) * edge, u[(k + 1) % 3] - u[k]);
        }
        double springs_energy = 0.0;
        for (int k = 0; k < 3; ++k) {
          springs_energy += 0.5 * m.spring[static_cast<std::size_t>(k)] * h[k] * h[k] +
                            m.coupling[static_cast<std::size_t>(k)] * h[k] * h[(k + 1) % 3];
        }
        const fem::LinearTriangle cst = fem::LinearTriangle::from_nodes(p[0], p[1], p[2]);
        const double cst_energy =
            0.5 * ue.dot(cst.element_stiffness(fem::voigt_elasticity(elasticity_matrix(mat)), mat.thickness) * ue);
        EXPECT_NEAR(springs_energy, cst_energy, 1e-10 * cst_energy) << "nu " << nu << " trial " << trial;
      }
    }
  }
}

TEST(TriangleSprings, OnAnEquilateralTriangleAtOneThirdAreHalfK1WithoutCouplings) {
  const Material m = material(1.0 / 3.0);
  const TriangleEdgeStiffness s = triangle_edge_stiffness({0, 0}, {0.01, 0}, {0.005, 0.005 * std::sqrt(3.0)}, m);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.spring[static_cast<std::size_t>(k)], 0.5 * spring_stiffness_k1(m), 1e-12 * spring_stiffness_k1(m));
    EXPECT_NEAR(s.coupling[static_cast<std::size_t>(k)], 0.0, 1e-12 * spring_stiffness_k1(m));
  }
}

TEST(TriangleSprings, OnTheRegularLatticeTheStiffnessIsTheFemsForAnyPoissonRatio) {
  const HexLattice hex = test::small_lattice(7, 6);
  for (const double nu : {0.0, 0.25, 0.45}) {
    const Material m = material(nu);
    const LatticeModel model =
        build_lattice_model(hex, m, {SpringModel::triangle_springs, Kinematics::small, BoundaryTreatment::consistent});
    const Eigen::SparseMatrix<double> K = assemble_small_strain_stiffness(model);
    const Eigen::SparseMatrix<double> K_fem =
        fem::LinearTriangleModel::setup(hex, m, Kinematics::small).assemble_stiffness();
    const Eigen::MatrixXd difference = Eigen::MatrixXd(K) - Eigen::MatrixXd(K_fem);
    EXPECT_LT(difference.cwiseAbs().maxCoeff(), 1e-9 * Eigen::MatrixXd(K_fem).cwiseAbs().maxCoeff()) << "nu " << nu;
  }
}

namespace {

/// A uniform strain on the boundary nodes of `t`, the interior relaxed:
/// every interior node must end where the affine field puts it, and the
/// energy must be V W(eps) with W the material's.
void expect_patch_test_passes(const Triangulation& t, const Material& mat, const std::string& what) {
  const LatticeModel model = triangle_springs_model(t, mat, Kinematics::small);
  const double exx = 1e-4, eyy = -3e-5, gxy = 5e-5;
  const auto affine = [&](Vec2 X) { return Vec2{exx * X.x + 0.5 * gxy * X.y, 0.5 * gxy * X.x + eyy * X.y}; };
  std::vector<PrescribedComponent> prescribed;
  std::vector<std::uint8_t> on_boundary(t.node_count(), 0);
  for (std::size_t e = 0; e < t.spring_count(); ++e) {
    if (t.spring_triangles[e] == 1) on_boundary[t.spring_i[e]] = on_boundary[t.spring_j[e]] = 1;
  }
  double size = 0.0;
  for (std::size_t n = 0; n < t.node_count(); ++n) {
    size = std::max(size, norm(t.position[n]));
    if (!on_boundary[n]) continue;
    const Vec2 u = affine(t.position[n]);
    prescribed.push_back({static_cast<NodeId>(n), 0, u.x});
    prescribed.push_back({static_cast<NodeId>(n), 1, u.y});
  }
  const std::vector<Vec2> none(t.node_count());
  const std::vector<Vec2> u = solve_linear_static(model, prescribed, none);
  for (std::size_t n = 0; n < t.node_count(); ++n)
    ASSERT_LT(norm(u[n] - affine(t.position[n])), 1e-11 * 1e-4 * size) << what << ", node " << n;
  const double volume = test::total_area(t) * mat.thickness;
  const ElasticityMatrix2D d = elasticity_matrix(mat);
  const double w = 0.5 * (d.d11 * exx * exx + 2 * d.d12 * exx * eyy + d.d11 * eyy * eyy + d.d33 * gxy * gxy);
  EXPECT_NEAR(lattice_elastic_energy(model, u), volume * w, 1e-10 * volume * w) << what;
}

}  // namespace

TEST(TriangleSprings, EveryLatticeKindPassesThePatchTestAndHasTheMaterialsEAndNu) {
  // On a jittered lattice, the seeded random lattice (CGAL's Delaunay of a
  // Poisson-disc sample) and the hex lattice turned and clipped to a disc,
  // the lattice's E and nu are the material's exactly: no scatter from seed
  // to seed. (The Gmsh mesh lattice: tests/physics/test_mesh_lattice.cpp.)
  std::vector<std::pair<std::string, Triangulation>> lattices;
  for (const unsigned seed : {1u, 2u, 3u})
    lattices.emplace_back("jittered, seed " + std::to_string(seed), jittered_lattice(9, 8, 0.2, seed));
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u})
    lattices.emplace_back("random, seed " + std::to_string(seed), build_random_lattice({0.1, 0.08, 0.01, seed}));
  const DomainBoundary disc = domain_boundary(Domain{{test::disc({0.0, 0.0}, 0.05)}}, 0.01);
  lattices.emplace_back("hex at 17 degrees on a disc", build_clipped_hex_lattice(disc, {0.01, 17.0, {0.001, 0.0}}));
  for (const auto& [name, t] : lattices) {
    for (const PlaneModel plane : {PlaneModel::plane_stress, PlaneModel::plane_strain}) {
      for (const double nu : {0.0, 0.15, 0.3, 0.45}) {
        expect_patch_test_passes(
            t, material(nu, plane),
            fmt::format("{}, nu {}, plane {}", name, nu, plane == PlaneModel::plane_stress ? "stress" : "strain"));
      }
    }
  }
}

TEST(TriangleSprings, ForcesAreBalancedCentralAndMinusTheEnergyGradientInBothKinematics) {
  const Triangulation t = jittered_lattice(6, 5, 0.2, 11);
  for (const Kinematics kin : {Kinematics::small, Kinematics::finite}) {
    const LatticeModel model = triangle_springs_model(t, material(0.4), kin);
    auto u = test::random_displacement(t.node_count(), 1e-3, 5);  // 10 % of L: really nonlinear in finite
    std::vector<Vec2> f(t.node_count());
    compute_lattice_forces(model, u, f);
    Vec2 total;
    double moment = 0.0, scale = 0.0, max_force = 0.0;
    for (std::size_t n = 0; n < f.size(); ++n) {
      total += f[n];
      moment += cross(model.reference_position[n] + u[n], f[n]);
      scale += norm(f[n]);
      max_force = std::max(max_force, norm(f[n]));
    }
    EXPECT_LT(norm(total), 1e-12 * scale);
    if (kin == Kinematics::finite) EXPECT_LT(std::abs(moment), 1e-12 * scale);  // forces along the current edges
    const double h = 1e-8;
    for (std::size_t n = 0; n < t.node_count(); n += 3) {
      for (int c = 0; c < 2; ++c) {
        double& component = c == 0 ? u[n].x : u[n].y;
        const double saved = component;
        component = saved + h;
        const double e_plus = lattice_elastic_energy(model, u);
        component = saved - h;
        const double e_minus = lattice_elastic_energy(model, u);
        component = saved;
        EXPECT_NEAR(c == 0 ? f[n].x : f[n].y, -(e_plus - e_minus) / (2 * h), 1e-6 * max_force) << "node " << n;
      }
    }
  }
}

TEST(TriangleSprings, AFiniteRigidRotationGivesNoForce) {
  const Triangulation t = jittered_lattice(6, 5, 0.2, 4);
  const LatticeModel model = triangle_springs_model(t, material(0.45), Kinematics::finite);
  const double angle = 0.7;
  std::vector<Vec2> u(t.node_count());
  for (std::size_t n = 0; n < u.size(); ++n) {
    const Vec2 X = t.position[n];
    u[n] = Vec2{std::cos(angle) * X.x - std::sin(angle) * X.y, std::sin(angle) * X.x + std::cos(angle) * X.y} +
           Vec2{0.02, -0.01} - X;
  }
  std::vector<Vec2> f(t.node_count());
  compute_lattice_forces(model, u, f);
  const double typical = model.springs.stiffness_normal[0] * 1e-4;  // the force of a 1e-4 m elongation
  for (const Vec2& x : f) EXPECT_LT(norm(x), 1e-9 * typical);
  EXPECT_LT(std::abs(lattice_elastic_energy(model, u)), 1e-20);
}

TEST(TriangleSprings, TheStabilityBoundHoldsTheLargestFrequency) {
  // dt_crit = 2 / omega_max must not exceed the exact value from the
  // assembled K and the lumped masses, or explicit runs would blow up.
  const Triangulation t = jittered_lattice(6, 5, 0.2, 9);
  for (const double nu : {0.0, 0.45}) {
    const LatticeModel model = triangle_springs_model(t, material(nu), Kinematics::small);
    const double omega2 = test::exact_max_frequency_squared(model);
    EXPECT_GE(max_frequency_squared_bound(model), omega2);
    EXPECT_LE(max_frequency_squared_bound(model), 4.0 * omega2) << "a bound too loose wastes steps";
  }
}

TEST(TriangleSprings, OnlyPerTriangleModelsAreDefinedOnAnIrregularLattice) {
  const Triangulation t = jittered_lattice(4, 4, 0.2, 1);
  EXPECT_THROW(build_lattice_model(t, material(0.3), {SpringModel::k1, Kinematics::small, BoundaryTreatment::paper}),
               std::invalid_argument);
}
