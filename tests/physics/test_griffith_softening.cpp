// Griffith's centre-cracked plate (docs/benchmarks.md) shrunk to a 100 mm
// square at L = 2 mm, the regression test of the benchmark: with springs
// that break at once, calibrated to G_F, a crack starts only when the spring
// at its tip reaches its force, and the plate fails well above Griffith's
// stress (lattice trapping); with springs that soften linearly to the same
// G_F over a process zone several springs long (the cohesive length
// E G_F / f_t^2 between the spacing and the crack), it fails at Griffith's.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <numbers>

#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

namespace {

constexpr double kW = 0.1;           ///< plate width and height, m
constexpr double kS = 0.01;          ///< thickness, m
constexpr double kE = 17.1e9;        ///< Pa (plane stress)
constexpr double kG_F = 40.0;        ///< J/m^2
constexpr double kL = 0.002;         ///< m
constexpr double kPull = 0.01;       ///< m/s, the case's
constexpr double kHalfCrack = 0.02;  ///< a, m

/// LEFM's failure stress with Feddersen's finite-width correction, Pa.
double griffith_stress(double a) {
  return std::sqrt(kE * kG_F / (std::numbers::pi * a)) / std::sqrt(1.0 / std::cos(std::numbers::pi * a / kW));
}

/// The top wall's peak pull over W s, Pa, pulled until `reach` times LEFM's stress.
double failure_stress(double reach, std::vector<std::string> fracture) {
  // The crack between two node rows at mid-height.
  const double row = kL * std::sqrt(3.0) / 2.0;
  const double y = (std::round(0.5 * kW / row - 0.5) + 0.5) * row;
  const double end_time = 1.3 * reach * griffith_stress(kHalfCrack) / kE * kW / kPull;
  std::vector<std::string> o = {
      fmt::format("plate.length={}", kW),
      fmt::format("plate.height={}", kW),
      fmt::format("lattice.spacing={}", kL),
      fmt::format("defects[0].from=[{}, {}]", 0.5 * kW - kHalfCrack, y),
      fmt::format("defects[0].to=[{}, {}]", 0.5 * kW + kHalfCrack, y),
      fmt::format("time.end_time={}", end_time),
  };
  o.insert(o.end(), fracture.begin(), fracture.end());
  const io::BuiltCase c =
      io::build_case(io::load_case(std::string(LATDEM_SOURCE_DIR) + "/cases/griffith-centre-crack.toml", o));
  Simulation sim(c.setup);
  EXPECT_EQ(sim.walls().at(1).name, "top");
  double peak = 0.0;
  for (std::int64_t n = 0; n < c.steps; ++n) {
    sim.step();
    peak = std::max(peak, -sim.wall_reaction(1).y);
  }
  EXPECT_GT(sim.broken_count(), c.setup.initially_broken.size() + 20) << "the crack did not run";
  return peak / (kW * kS);
}

}  // namespace

TEST(GriffithSoftening, SofteningSpringsFailAtGriffithsStressWhereBrittleOnesOvershootIt) {
  const double lefm = griffith_stress(kHalfCrack);
  const double brittle = failure_stress(2.4, {}) / lefm;
  // sigma_0 = 15 MPa: h_c / h_p = 3.9 (the bound for softening is 29.8 MPa
  // here), cohesive length about 7 mm = 3.4 L, a = 20 mm.
  const double softening = failure_stress(1.5, {"fracture.softening=linear", "fracture.strength=15e6"}) / lefm;
  RecordProperty("brittle_over_lefm", fmt::format("{:.3f}", brittle));
  RecordProperty("softening_over_lefm", fmt::format("{:.3f}", softening));
  EXPECT_GT(brittle, 1.5);
  EXPECT_NEAR(softening, 1.0, 0.1);
}
