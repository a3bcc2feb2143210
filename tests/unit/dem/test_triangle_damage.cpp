// The damaged triangle law (dem/triangle_damage.hpp): each triangle's
// energy (1/2) g^T M g in its edges' scaled elongations g = a h stays
// positive semi-definite under any damage (the congruent scaling S M S),
// its forces are that energy's gradient (central, conservative), a crack
// carries nothing in tension and closes to the intact triangle in
// compression, and the onset of a spring under uniaxial stress along it is
// its strength.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "latdem/dem/damaged_triangle_forces.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/triangle_damage.hpp"
#include "latdem/lattice/triangulation.hpp"
#include "latdem/springs/triangle_springs.hpp"

using namespace latdem;

namespace {

Material concrete(double nu = 0.2) {
  return {30e9, nu, 2400.0, 0.01, PlaneModel::plane_stress};
}

/// A 5 x 5 grid of jittered points, two triangles per cell: an irregular triangulation.
Triangulation jittered_grid(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.25, 0.25);
  const int n = 5;
  const double L = 0.002;
  std::vector<Vec2> p;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.push_back({L * (i + jitter(rng)), L * (j + jitter(rng))});
  std::vector<NodeId> triangles;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const auto a = static_cast<NodeId>(j * n + i), b = a + 1, c = a + n, d = c + 1;
      triangles.insert(triangles.end(), {a, b, d, a, d, c});
    }
  return triangulation_from_triangles(std::move(p), std::move(triangles));
}

double energy_with(const LatticeModel& m, const std::vector<Vec2>& u, const std::vector<double>& scale) {
  return lattice_elastic_energy(m, u, {}, {}, scale);
}

std::vector<Vec2> forces_with(const LatticeModel& m, const std::vector<Vec2>& u, const std::vector<double>& scale) {
  std::vector<Vec2> f(u.size());
  RuptureState r;
  r.tension_scale = scale;
  r.tension_scale_before = scale;
  add_damaged_spring_forces_range(m.springs, m.kinematics, u, f, r, 0, m.springs.size(), 0, BandPart::all, false);
  add_damaged_coupling_forces_range(m.couplings, m.springs, m.kinematics, u, f, r, 0, m.couplings.size(), false);
  return f;
}

}  // namespace

TEST(TriangleDamage, ADamagedTriangleStaysPositiveSemiDefinite) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec2 p0{0.0, 0.0}, p1{1.0 + unit(rng), 0.2 * (unit(rng) - 0.5)}, p2{unit(rng) * 1.5, 0.3 + unit(rng)};
    const TriangleEdgeStiffness k = triangle_edge_stiffness(p0, p1, p2, concrete(0.45 * unit(rng)));
    Eigen::Matrix3d M;
    for (int a = 0; a < 3; ++a) M(a, a) = k.spring[static_cast<std::size_t>(a)];
    for (int c = 0; c < 3; ++c) M(c, (c + 1) % 3) = M((c + 1) % 3, c) = k.coupling[static_cast<std::size_t>(c)];
    // Some edges broken (0), some intact (1), the rest in between.
    Eigen::Vector3d s;
    for (int a = 0; a < 3; ++a) {
      const double x = unit(rng);
      s[a] = x < 0.2 ? 0.0 : x > 0.8 ? 1.0 : unit(rng);
    }
    const Eigen::Matrix3d damaged = s.asDiagonal() * M * s.asDiagonal();
    const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(damaged).eigenvalues();
    EXPECT_GE(lambda.minCoeff(), -1e-12 * M.cwiseAbs().maxCoeff()) << "trial " << trial;
    // And the intact one is positive definite.
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().minCoeff(), 0.0);
  }
}

TEST(TriangleDamage, ItsForcesAreTheGradientOfItsEnergy) {
  const LatticeModel m = build_lattice_model(jittered_grid(3), concrete(), {SpringModel::triangle_springs});
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Vec2> u(m.node_count());
  for (Vec2& x : u) x = {2e-6 * (unit(rng) - 0.5), 2e-6 * (unit(rng) - 0.5)};
  std::vector<double> scale(m.springs.size());
  for (double& s : scale) s = unit(rng) < 0.2 ? 0.0 : unit(rng);
  const std::vector<Vec2> f = forces_with(m, u, scale);
  double largest = 0.0;
  for (const Vec2& x : f) largest = std::max(largest, norm(x));
  const double du = 1e-12;  // well inside every edge's sign: the energy is smooth there
  for (std::size_t n = 0; n < u.size(); ++n) {
    for (int axis = 0; axis < 2; ++axis) {
      std::vector<Vec2> plus = u, minus = u;
      (axis == 0 ? plus[n].x : plus[n].y) += du;
      (axis == 0 ? minus[n].x : minus[n].y) -= du;
      const double gradient = (energy_with(m, plus, scale) - energy_with(m, minus, scale)) / (2.0 * du);
      EXPECT_NEAR(-gradient, axis == 0 ? f[n].x : f[n].y, 1e-5 * largest) << "node " << n << " axis " << axis;
    }
  }
  // Central and balanced: the forces sum to nothing, and so do their moments.
  Vec2 sum{};
  double moment = 0.0;
  for (std::size_t n = 0; n < u.size(); ++n) {
    sum += f[n];
    moment += cross(m.reference_position[n], f[n]);
  }
  EXPECT_NEAR(norm(sum), 0.0, 1e-9 * largest);
  EXPECT_NEAR(moment, 0.0, 1e-9 * largest * 0.01);
}

TEST(TriangleDamage, ABrokenLatticeCarriesNoTensionAndClosesToTheIntactOneInCompression) {
  const LatticeModel m = build_lattice_model(jittered_grid(5), concrete(), {SpringModel::triangle_springs});
  const std::vector<double> broken(m.springs.size(), 0.0), intact(m.springs.size(), 1.0);
  std::vector<Vec2> stretched(m.node_count()), squeezed(m.node_count());
  for (std::size_t n = 0; n < m.node_count(); ++n) {
    stretched[n] = 1e-4 * m.reference_position[n];
    squeezed[n] = -1e-4 * m.reference_position[n];
  }
  EXPECT_EQ(energy_with(m, stretched, broken), 0.0);
  EXPECT_GT(energy_with(m, stretched, intact), 0.0);
  EXPECT_DOUBLE_EQ(energy_with(m, squeezed, broken), energy_with(m, squeezed, intact));
  for (const Vec2& f : forces_with(m, stretched, broken)) EXPECT_EQ(norm(f), 0.0);
}

TEST(TriangleDamage, UnderUniaxialStressAlongItASpringStartsAtItsStrength) {
  // h_p = sqrt(h N / K) with h and N those of the uniaxial stress f_t,e along
  // the spring: an interior spring of a uniformly strained lattice has
  // exactly them, whatever its triangles' shapes and couplings.
  LatticeModel m = build_lattice_model(jittered_grid(9), concrete(), {SpringModel::triangle_springs});
  const double ft = 3e6, E = 30e9, nu = 0.2;
  m.springs.capacity.resize(m.springs.size());
  for (std::size_t e = 0; e < m.springs.size(); ++e)
    m.springs.capacity[e] = m.springs.stiffness_normal[e] * m.springs.rest_length[e] * ft / E;
  m.triangle_damage = TriangleDamageLaw{
      SofteningCurveKind::linear, DamageCriterion::energy, elasticity_matrix(concrete()), E, 0.0, ft, 1.0, 0.01};
  const std::vector<double> onset = triangle_spring_onsets(m);
  std::size_t interior = 0;
  for (std::size_t e = 0; e < m.springs.size(); ++e) {
    const Vec2 n = m.springs.rest_direction[e];
    // The uniform strain of the uniaxial stress f_t along n: eps = (f_t / E)(n n - nu t t).
    const Vec2 t = perpendicular(n);
    const double exx = ft / E * (n.x * n.x - nu * t.x * t.x), eyy = ft / E * (n.y * n.y - nu * t.y * t.y);
    const double exy = ft / E * (n.x * n.y - nu * t.x * t.y);
    std::vector<Vec2> u(m.node_count());
    for (std::size_t k = 0; k < u.size(); ++k) {
      const Vec2 X = m.reference_position[k];
      u[k] = {exx * X.x + exy * X.y, exy * X.x + eyy * X.y};
    }
    // The edge's force with its couplings, from the intact law's gradient
    // along the edge: f on node i is N n for tension N.
    const std::vector<double> intact(m.springs.size(), 1.0);
    RuptureState r;
    r.tension_scale = intact;
    r.tension_scale_before = intact;
    std::vector<Vec2> f(u.size());
    // N of edge e alone: its spring and the couplings of its triangles.
    add_damaged_spring_forces_range(m.springs, m.kinematics, u, f, r, e, e + 1, 0, BandPart::all, false);
    double N = dot(f[m.springs.node_i[e]], n);
    for (std::size_t tri = 0; tri < m.couplings.size(); ++tri) {
      for (std::size_t k = 0; k < 3; ++k) {
        if (m.couplings.springs[3 * tri + k] != e) continue;
        double h[3];
        for (std::size_t l = 0; l < 3; ++l) {
          const SpringId el = m.couplings.springs[3 * tri + l];
          h[l] = dot(m.springs.rest_direction[el], u[m.springs.node_j[el]] - u[m.springs.node_i[el]]);
        }
        const double m01 = m.couplings.coupling[3 * tri], m12 = m.couplings.coupling[3 * tri + 1],
                     m20 = m.couplings.coupling[3 * tri + 2];
        const double coupled[3] = {m01 * h[1] + m20 * h[2], m01 * h[0] + m12 * h[2], m12 * h[1] + m20 * h[0]};
        N += coupled[k];
      }
    }
    const double h = dot(n, u[m.springs.node_j[e]] - u[m.springs.node_i[e]]);
    const double K = m.springs.stiffness_normal[e];
    EXPECT_NEAR(h, m.springs.capacity[e] / K, 1e-9 * h);
    // Two triangles: the edge's force is that of the stress; on the boundary half of it is the border's.
    const bool two_triangles = std::count(m.couplings.springs.begin(), m.couplings.springs.end(), e) == 2;
    if (!two_triangles) continue;
    ++interior;
    EXPECT_NEAR(std::sqrt(h * N / K), onset[e], 1e-9 * onset[e]) << "spring " << e;
  }
  EXPECT_GT(interior, 20u);
}

TEST(TriangleDamage, ProcessesUpdatingTheirOwnSpringsAndSharingWhatChangedHaveTheWholeUpdate) {
  // Over MPI ranks each process updates its own springs (set_own_springs),
  // reading its neighbours' scales of the last step, and takes theirs of
  // this one (adopt_scale): two halves of the springs, stepped so, must give
  // every scale, flag and break of one update of them all, bit for bit.
  LatticeModel m = build_lattice_model(jittered_grid(11), concrete(), {SpringModel::triangle_springs});
  const double ft = 3e6, E = 30e9;
  const std::size_t n = m.springs.size();
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> spread(0.8, 1.2), jitter(-1.0, 1.0);
  m.springs.capacity.resize(n);
  for (std::size_t e = 0; e < n; ++e)
    m.springs.capacity[e] = spread(rng) * m.springs.stiffness_normal[e] * m.springs.rest_length[e] * ft / E;
  m.triangle_damage = TriangleDamageLaw{
      SofteningCurveKind::linear, DamageCriterion::rankine, elasticity_matrix(concrete()), E, 0.0, ft, 1.0, 0.01};
  m.springs.onset_elongation = triangle_spring_onsets(m);
  m.springs.softening_energy.resize(n);
  for (std::size_t e = 0; e < n; ++e)  // a softening length of 3 h_p: it breaks within the run
    m.springs.softening_energy[e] = 1.5 * m.springs.stiffness_normal[e] * std::pow(m.springs.onset_elongation[e], 2);
  // A growing tension along x with a jitter: springs start, soften and break at different steps.
  std::vector<Vec2> u0(m.node_count());
  for (std::size_t k = 0; k < u0.size(); ++k) {
    const Vec2 X = m.reference_position[k];
    u0[k] = {ft / E * X.x + 0.3 * ft / E * 0.002 * jitter(rng),
             -0.2 * ft / E * X.y + 0.3 * ft / E * 0.002 * jitter(rng)};
  }
  const std::size_t half = n / 2;
  std::vector<std::uint8_t> broken(n, 0), broken_low(n, 0), broken_high(n, 0);
  TriangleDamage whole(m, broken), low(m, broken), high(m, broken);
  low.set_own_springs(m, 0, half);
  high.set_own_springs(m, half, n);
  std::vector<SpringBreak> breaks, breaks_low, breaks_high;
  std::size_t softening = 0;
  for (int step = 1; step <= 40; ++step) {
    std::vector<Vec2> u(u0.size());
    for (std::size_t k = 0; k < u.size(); ++k) u[k] = (0.15 * step) * u0[k];
    whole.update(m, u, broken, breaks, 1);
    low.update(m, u, broken_low, breaks_low, 2);
    high.update(m, u, broken_high, breaks_high, 1);
    const auto share = [&](const TriangleDamage& from, TriangleDamage& to, std::vector<std::uint8_t>& flags) {
      for (const auto& [e, scale] : from.changes()) {
        to.adopt_scale(e, scale);
        if (scale == 0.0) flags[e] = 1;
      }
    };
    share(low, high, broken_high);
    share(high, low, broken_low);
    for (std::size_t e = 0; e < n; ++e) {
      ASSERT_EQ(low.scale()[e], whole.scale()[e]) << "step " << step << ", spring " << e;
      ASSERT_EQ(high.scale()[e], whole.scale()[e]) << "step " << step << ", spring " << e;
      ASSERT_EQ(broken_low[e], broken[e]);
      ASSERT_EQ(broken_high[e], broken[e]);
    }
    softening = std::max<std::size_t>(softening, std::count_if(whole.scale().begin(), whole.scale().end(),
                                                               [](double s) { return s > 0.0 && s < 1.0; }));
  }
  // Each half logs its own breaks in spring order: the low half's, then the high half's, are the whole's.
  std::vector<SpringBreak> both = breaks_low;
  both.insert(both.end(), breaks_high.begin(), breaks_high.end());
  std::sort(both.begin(), both.end(), [](const SpringBreak& a, const SpringBreak& b) { return a.spring < b.spring; });
  std::vector<SpringBreak> sorted = breaks;
  std::sort(sorted.begin(), sorted.end(),
            [](const SpringBreak& a, const SpringBreak& b) { return a.spring < b.spring; });
  ASSERT_EQ(both.size(), sorted.size());
  for (std::size_t k = 0; k < both.size(); ++k) {
    EXPECT_EQ(both[k].spring, sorted[k].spring);
    EXPECT_EQ(both[k].force, sorted[k].force);
  }
  // The run exercised what it claims: springs softening, and breaks in both halves.
  EXPECT_GT(softening, 10u);
  EXPECT_GT(breaks_low.size(), 0u);
  EXPECT_GT(breaks_high.size(), 0u);
}
