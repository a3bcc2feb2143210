// Rupture by fracture energy (fracture_energy.hpp): the energy a straight
// crack takes out of the lattice, counted spring by spring over the springs
// the crack line crosses, is G_F per unit area: along a row of the hex
// lattice (its calibration), and in the mean over lines of every direction
// and place on a random lattice (the isotropic calibration); and a spring
// that breaks at R = sqrt(2 K e) holds e.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "latdem/fracture/fracture_energy.hpp"
#include "latdem/fracture/spring_strength.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "support/lattice_fixtures.hpp"

using namespace latdem;

namespace {

constexpr double kFractureEnergy = 40.0;  // J/m^2
constexpr double kThickness = 0.01;       // m

/// Whether the spring from a to b crosses the line through p along unit d.
bool crosses(Vec2 a, Vec2 b, Vec2 p, Vec2 d) {
  const double sa = cross(d, a - p), sb = cross(d, b - p);
  return (sa < 0.0) != (sb < 0.0);
}

template <class Lattice>
std::vector<double> energies(const Lattice& l, CrackCalibration calibration, double spacing) {
  return spring_break_energies(calibration, kFractureEnergy, kThickness, spacing, l.position, l.spring_i, l.spring_j,
                               l.triangle_nodes, l.triangle_springs);
}

/// The energy of the springs a line crosses, over G_F s times the line's
/// length between x0 and x1 (a line along x) or y0 and y1 (along y).
template <class Lattice>
double crack_energy_over_gf(const Lattice& l, const std::vector<double>& e, Vec2 p, Vec2 d, double length) {
  double sum = 0.0;
  for (std::size_t s = 0; s < l.spring_i.size(); ++s) {
    if (crosses(l.position[l.spring_i[s]], l.position[l.spring_j[s]], p, d)) sum += e[s];
  }
  return sum / (kFractureEnergy * kThickness * length);
}

}  // namespace

TEST(FractureEnergy, ACrackAlongARowOfTheHexLatticeTakesGfPerUnitArea) {
  const double L = 0.002;
  const HexLattice l = test::small_lattice(200, 21, L);  // 0.4 m wide
  const auto e = energies(l, CrackCalibration::lattice_rows, L);
  // Between rows 10 and 11: two inclined springs per spacing.
  const double y = 10.5 * L * std::sqrt(3.0) / 2.0;
  const double width = l.geometry.length;
  EXPECT_NEAR(crack_energy_over_gf(l, e, {0.0, y}, {1.0, 0.0}, width), 1.0, 0.02);
  // Across the rows (a zigzag): 2/sqrt(3) as much, stated in the header.
  const double height = l.position.back().y - l.position.front().y;
  const double zigzag = crack_energy_over_gf(l, e, {0.2 + 0.25 * L, 0.0}, {0.0, 1.0}, height);
  EXPECT_NEAR(zigzag, 2.0 / std::sqrt(3.0), 0.05 * zigzag);
}

TEST(FractureEnergy, TheIsotropicSharesAreTheAreaAndGiveTheHexSpringItsDualEdge) {
  const double L = 0.002;
  const HexLattice l = test::small_lattice(40, 21, L);
  const auto e = energies(l, CrackCalibration::isotropic, L);
  // e = (pi/2) G_F s a_e / l_e; an interior spring's a_e is 2/3 of a triangle
  // (sqrt(3)/4 L^2), so e = (pi/4) G_F s L / sqrt(3).
  const double interior = M_PI / 4.0 * kFractureEnergy * kThickness * L / std::sqrt(3.0);
  double shares = 0.0;
  for (std::size_t s = 0; s < l.spring_count(); ++s) {
    const double length = norm(l.position[l.spring_j[s]] - l.position[l.spring_i[s]]);
    shares += e[s] * length / (M_PI / 2.0 * kFractureEnergy * kThickness);
    if (l.spring_triangles[s] == 2) EXPECT_NEAR(e[s], interior, 1e-12 * interior) << s;
  }
  EXPECT_NEAR(shares, test::total_area(l), 1e-12 * test::total_area(l));
}

TEST(FractureEnergy, StraightCracksOfEveryDirectionTakeGfPerUnitAreaInTheMeanOnARandomLattice) {
  const double spacing = 0.002, side = 0.2;
  const Triangulation t = build_random_lattice({side, side, spacing, 7});
  const auto e = energies(t, CrackCalibration::isotropic, spacing);
  // Lines through the middle half of the square, uniform in direction and
  // offset, each counted over its chord of the square's inner part (away
  // from the edges, whose springs have one triangle).
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> angle(0.0, M_PI), offset(0.35 * side, 0.65 * side);
  double sum = 0.0, sum2 = 0.0;
  const int lines = 400;
  for (int k = 0; k < lines; ++k) {
    const double a = angle(gen);
    const Vec2 d{std::cos(a), std::sin(a)}, p{offset(gen), offset(gen)};
    // The chord of the square [m, side - m]^2, m = 2 spacings, and its springs.
    const double m = 2 * spacing;
    double t0 = -1e9, t1 = 1e9;
    for (int c = 0; c < 2; ++c) {
      const double pc = c == 0 ? p.x : p.y, dc = c == 0 ? d.x : d.y;
      if (std::abs(dc) < 1e-12) continue;
      double lo = (m - pc) / dc, hi = (side - m - pc) / dc;
      if (lo > hi) std::swap(lo, hi);
      t0 = std::max(t0, lo);
      t1 = std::min(t1, hi);
    }
    const Vec2 q0 = p + t0 * d, q1 = p + t1 * d;
    double crossed = 0.0;
    for (std::size_t s = 0; s < t.spring_count(); ++s) {
      const Vec2 a0 = t.position[t.spring_i[s]], b0 = t.position[t.spring_j[s]];
      // The spring crosses the segment q0 q1: each is split by the other's line.
      if (crosses(a0, b0, q0, d) && crosses(q0, q1, a0, (1.0 / norm(b0 - a0)) * (b0 - a0))) crossed += e[s];
    }
    const double ratio = crossed / (kFractureEnergy * kThickness * (t1 - t0));
    sum += ratio;
    sum2 += ratio * ratio;
  }
  const double mean = sum / lines, sd = std::sqrt(sum2 / lines - mean * mean);
  // The mean is 1 (Cauchy-Crofton); 400 lines put its standard error near 1 %.
  EXPECT_NEAR(mean, 1.0, 0.03) << "sd of one line " << sd;
  EXPECT_LT(sd, 0.2);
}

TEST(FractureEnergy, ASpringBreakingAtItsCapacityHoldsItsEnergy) {
  const double K = 3.7e8, e = 1.9e-3;
  const double R = capacity_for_break_energy(K, e);
  EXPECT_NEAR(R * R / (2.0 * K), e, 1e-15);
}

TEST(FractureEnergy, RefusesAFractureEnergyThicknessOrSpacingThatIsNotPositive) {
  const HexLattice l = test::small_lattice(4, 3);
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROW(spring_break_energies(CrackCalibration::lattice_rows, bad, kThickness, 0.01, l.position, l.spring_i,
                                       l.spring_j, l.triangle_nodes, l.triangle_springs),
                 std::invalid_argument);
    EXPECT_THROW(spring_break_energies(CrackCalibration::isotropic, kFractureEnergy, bad, 0.01, l.position, l.spring_i,
                                       l.spring_j, l.triangle_nodes, l.triangle_springs),
                 std::invalid_argument);
    EXPECT_THROW(spring_break_energies(CrackCalibration::lattice_rows, kFractureEnergy, kThickness, bad, l.position,
                                       l.spring_i, l.spring_j, l.triangle_nodes, l.triangle_springs),
                 std::invalid_argument);
  }
}

// The dual edge is the paper's effective cross-section on the regular
// lattice: s d_e = A_eff = (sqrt(3)/3) L s for every interior spring, half
// of it on a free edge.
TEST(FractureEnergy, TheDualEdgeIsThePapersEffectiveAreaOnTheHexLattice) {
  const double L = 0.002;
  const HexLattice l = test::small_lattice(30, 11, L);
  const auto d = dual_edge_lengths(l.position, l.spring_i, l.spring_j, l.triangle_nodes, l.triangle_springs);
  for (std::size_t s = 0; s < l.spring_count(); ++s) {
    const double expected = (l.spring_triangles[s] == 2 ? 1.0 : 0.5) * effective_area(L, kThickness) / kThickness;
    EXPECT_NEAR(d[s], expected, 1e-12 * expected) << s;
  }
}
