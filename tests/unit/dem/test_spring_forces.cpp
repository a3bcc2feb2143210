// The force pass: Newton's third law, forces as the gradient of the elastic
// energy, rigid motions, and agreement with the assembled stiffness.
#include <gtest/gtest.h>

#include <cmath>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "support/lattice_fixtures.hpp"
#include "support/param_names.hpp"

using namespace latdem;

namespace {

struct Variant {
  SpringModel model;
  Kinematics kinematics;
  double poisson_ratio;
};

std::string variant_label(const Variant& v) {
  return std::string(spring_model_name(v.model)) + "_" + kinematics_label(v.kinematics) + "_nu" +
         std::to_string(static_cast<int>(std::lround(100 * v.poisson_ratio)));
}
std::string variant_name(const testing::TestParamInfo<Variant>& info) {
  return variant_label(info.param);
}
void PrintTo(const Variant& v, std::ostream* os) {
  *os << variant_label(v);
}

class SpringForces : public testing::TestWithParam<Variant> {
 protected:
  LatticeModel model_ = build_lattice_model(test::small_lattice(6, 5), test::paper_material(GetParam().poisson_ratio),
                                            {GetParam().model, GetParam().kinematics, BoundaryTreatment::paper});
};

}  // namespace

TEST_P(SpringForces, AreEqualAndOppositeSoTheyAddToZero) {
  // Large displacements (10 % of L) so finite kinematics is really nonlinear.
  const auto u = test::random_displacement(model_.node_count(), 1e-3, 1);
  std::vector<Vec2> f(model_.node_count());
  compute_lattice_forces(model_, u, f);
  Vec2 total;
  double moment = 0.0, scale = 0.0;
  for (std::size_t n = 0; n < f.size(); ++n) {
    total += f[n];
    moment += cross(model_.reference_position[n] + u[n], f[n]);
    scale += norm(f[n]);
  }
  EXPECT_LT(norm(total), 1e-12 * scale);
  // Central forces along the current line also conserve angular momentum.
  if (!model_.springs.has_shear() && model_.kinematics == Kinematics::finite) {  // area terms are central too
    EXPECT_LT(std::abs(moment), 1e-12 * scale);
  }
}

TEST_P(SpringForces, AreMinusTheGradientOfTheElasticEnergy) {
  auto u = test::random_displacement(model_.node_count(), 1e-3, 2);
  std::vector<Vec2> f(model_.node_count());
  compute_lattice_forces(model_, u, f);
  const double h = 1e-8;  // m; central difference error ~ h^2 E'''
  double max_force = 0.0;
  for (const Vec2& x : f) max_force = std::max(max_force, norm(x));
  for (std::size_t n = 0; n < model_.node_count(); n += 5) {
    for (int c = 0; c < 2; ++c) {
      double& component = c == 0 ? u[n].x : u[n].y;
      const double saved = component;
      component = saved + h;
      const double e_plus = lattice_elastic_energy(model_, u);
      component = saved - h;
      const double e_minus = lattice_elastic_energy(model_, u);
      component = saved;
      const double numeric = -(e_plus - e_minus) / (2 * h);
      EXPECT_NEAR(c == 0 ? f[n].x : f[n].y, numeric, 1e-6 * max_force) << "node " << n << " component " << c;
    }
  }
}

TEST_P(SpringForces, AgreeWithTheAssembledStiffnessForSmallDisplacements) {
  const auto u = test::random_displacement(model_.node_count(), 1e-9, 3);  // tiny: finite ~ linear
  std::vector<Vec2> f(model_.node_count());
  compute_lattice_forces(model_, u, f);
  const auto K = assemble_small_strain_stiffness(model_);
  Eigen::VectorXd uv(2 * u.size());
  for (std::size_t n = 0; n < u.size(); ++n) uv.segment<2>(2 * static_cast<Eigen::Index>(n)) << u[n].x, u[n].y;
  const Eigen::VectorXd Ku = K * uv;
  const double tol = (model_.kinematics == Kinematics::small ? 1e-12 : 1e-6) * Ku.cwiseAbs().maxCoeff();
  for (std::size_t n = 0; n < u.size(); ++n) {
    EXPECT_NEAR(f[n].x, -Ku[2 * static_cast<Eigen::Index>(n)], tol);
    EXPECT_NEAR(f[n].y, -Ku[2 * static_cast<Eigen::Index>(n) + 1], tol);
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, SpringForces,
                         testing::Values(Variant{SpringModel::k1, Kinematics::small, 0.25},
                                         Variant{SpringModel::k1, Kinematics::finite, 0.25},
                                         Variant{SpringModel::k2, Kinematics::small, 0.25},
                                         Variant{SpringModel::k2, Kinematics::finite, 0.25},
                                         Variant{SpringModel::normal_shear, Kinematics::small, 0.2},
                                         Variant{SpringModel::central_area, Kinematics::small, 0.1},
                                         Variant{SpringModel::central_area, Kinematics::finite, 0.1},
                                         Variant{SpringModel::central_area, Kinematics::finite, 0.45},
                                         Variant{SpringModel::triangle_springs, Kinematics::small, 0.1},
                                         Variant{SpringModel::triangle_springs, Kinematics::finite, 0.45}),
                         variant_name);

TEST(FiniteKinematics, ARigidRotationBy30DegreesAndATranslationGiveNoForce) {
  for (auto kind : {SpringModel::k1, SpringModel::central_area}) {
    const LatticeModel model = build_lattice_model(test::small_lattice(8, 6), test::paper_material(0.45),
                                                   {kind, Kinematics::finite, BoundaryTreatment::paper});
    const double angle = M_PI / 6;
    const Vec2 shift{0.013, -0.021};
    std::vector<Vec2> u(model.node_count());
    for (std::size_t n = 0; n < u.size(); ++n) {
      const Vec2 X = model.reference_position[n];
      const Vec2 x{std::cos(angle) * X.x - std::sin(angle) * X.y, std::sin(angle) * X.x + std::cos(angle) * X.y};
      u[n] = x + shift - X;
    }
    std::vector<Vec2> f(model.node_count());
    const double energy = compute_lattice_forces(model, u, f, nullptr, true);
    // Round-off of |d| - L is ~1e-16 L; times K that is ~1e-11 N.
    const double K = model.springs.stiffness_normal[0];
    const double L = model.springs.rest_length[0];
    for (const Vec2& x : f) EXPECT_LT(norm(x), 1e-13 * K * L) << spring_model_name(kind);
    EXPECT_LT(energy, 1e-24 * K * L * L);
  }
}

TEST(SmallKinematics, ARigidRotationDoesLoadTheSprings) {
  // Eq. 5 measures elongation along the rest direction, so a finite rigid
  // rotation by theta reads as h = L (cos theta - 1) in every spring: the
  // small form is only right for small rotations, which is why "finite" exists.
  const LatticeModel model = build_lattice_model(test::small_lattice(4, 3), test::paper_material(),
                                                 {SpringModel::k1, Kinematics::small, BoundaryTreatment::paper});
  const double angle = M_PI / 6;
  std::vector<Vec2> u(model.node_count());
  for (std::size_t n = 0; n < u.size(); ++n) {
    const Vec2 X = model.reference_position[n];
    u[n] = Vec2{std::cos(angle) * X.x - std::sin(angle) * X.y, std::sin(angle) * X.x + std::cos(angle) * X.y} - X;
  }
  EXPECT_GT(elastic_energy(model.springs, model.kinematics, u), 0.0);
}

TEST(LatticeModel, MassesFollowEquation2OrTheTriangleShares) {
  const HexLattice lat = test::small_lattice(6, 5);
  const Material m = test::paper_material();
  const LatticeModel paper = build_lattice_model(lat, m, {});
  const double hexagon = std::sqrt(3.0) / 2 * 0.01 * 0.01 * m.thickness * m.density;
  for (double mass : paper.mass) EXPECT_DOUBLE_EQ(mass, hexagon);

  const LatticeModel consistent =
      build_lattice_model(lat, m, {SpringModel::k1, Kinematics::small, BoundaryTreatment::consistent});
  double total = 0.0;
  for (double mass : consistent.mass) total += mass;
  EXPECT_NEAR(total, static_cast<double>(lat.triangle_count()) * lattice_triangle_area(0.01) * m.thickness * m.density,
              1e-12 * total);
  for (NodeId n : test::interior_nodes(lat)) EXPECT_NEAR(consistent.mass[n], hexagon, 1e-15);
  for (std::size_t e = 0; e < lat.spring_count(); ++e) {
    EXPECT_DOUBLE_EQ(consistent.springs.stiffness_normal[e],
                     paper.springs.stiffness_normal[e] * 0.5 * lat.spring_triangles[e]);
  }
}

TEST(LatticeModel, RefusesNormalShearWithFiniteKinematicsAndAboveOneThird) {
  const HexLattice lat = test::small_lattice(3, 3);
  EXPECT_THROW(build_lattice_model(lat, test::paper_material(0.2), {SpringModel::normal_shear, Kinematics::finite}),
               std::invalid_argument);
  EXPECT_THROW(build_lattice_model(lat, test::paper_material(0.4), {SpringModel::normal_shear, Kinematics::small}),
               std::invalid_argument);
}
