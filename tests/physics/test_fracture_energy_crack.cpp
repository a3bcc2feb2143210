// With fracture.fracture_energy = G_F, a crack that runs along a row of the
// hex lattice takes G_F per unit area out of the plate: a plate with a
// pre-cracked row (a slit), every other spring made much stronger, is pulled
// apart across the row until the crack has run through; the fracture account
// (what the breaks took with them, with the dynamic overshoot of each
// spring's last step) over the crack's area is G_F to 2 %. With strength-based rupture the same crack takes less and
// less as the lattice is refined (sigma_0^2 A_eff^2 / 2K per spring, A_eff ~ L), with G_F it does not.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "latdem/dem/simulation.hpp"
#include "latdem/fracture/crack_tracker.hpp"
#include "latdem/material/wave_speeds.hpp"
#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;

namespace {

constexpr double kWidth = 0.2, kThickness = 0.01, kSlit = 0.05;
constexpr double kGf = 40.0;  // J/m^2

/// The plate at spacing L with its crack row near mid-height, pulled by the
/// top wall (the bottom one held); `rupture` is the [fracture] table's body.
std::string plate(double L, int rows, const std::string& rupture) {
  const double row = L * std::sqrt(3.0) / 2.0;
  const double crack_y = (rows / 2 - 0.5) * row;  // between two rows
  return fmt::format(
      "[plate]\nlength = {0}\nheight = {1}\nthickness = {2}\n"
      "[lattice]\nspacing = {3}\nrows = {4}\n"
      "[material]\nyoungs_modulus = 17.1e9\npoisson_ratio = 0.33\ndensity = 2500.0\n"
      "[time]\ndt = \"auto\"\nsafety = 0.1\nend_time = 6e-3\n"
      "[fracture]\n{5}\n"
      "[[defects]]\nkind = \"slit\"\nfrom = [-0.001, {6}]\nto = [{7}, {6}]\n"
      // Every spring but the crack row's 100 times stronger: the crack
      // cannot leave the row (where it goes by itself is the benchmarks').
      "[[defects]]\nkind = \"weak_zone\"\nfactor = 100.0\nbox = {{ min = [-1.0, -1.0], max = [1.0, {8}] }}\n"
      "[[defects]]\nkind = \"weak_zone\"\nfactor = 100.0\nbox = {{ min = [-1.0, {9}], max = [1.0, 1.0] }}\n"
      "[[walls]]\nname = \"bottom\"\nnodes = \"bottom\"\nux = \"fixed\"\nuy = \"fixed\"\n"
      "[[walls]]\nname = \"top\"\nnodes = \"top\"\nux = \"free\"\n"
      "uy = {{ velocity = 0.01, end_displacement = 1.0 }}\n",
      kWidth, (rows - 1) * row + 1e-9, kThickness, L, rows, rupture, crack_y, kSlit, crack_y - 0.4 * row,
      crack_y + 0.4 * row);
}

struct CrackRun {
  double peak_tip_speed = 0.0;   ///< m/s (crack_tracker.hpp)
  double rayleigh_speed = 0.0;   ///< m/s, of the material
  std::size_t broken = 0;        ///< breaks in the run (the slit's springs start broken)
  std::size_t on_crack_row = 0;  ///< of them, between the two rows most of them join
  double fracture_energy = 0.0;  ///< what the breaks took with them, J
};

/// Runs until the crack reaches the plate's far edge.
CrackRun run(double L, int rows, const std::string& rupture) {
  const io::CaseSpec spec = io::parse_case(plate(L, rows, rupture), "crack.toml");
  io::BuiltCase b = io::build_case(spec);
  const double row = L * std::sqrt(3.0) / 2.0;
  // The lattice stays whole in b when its setup moves into the Simulation.
  const std::vector<Vec2>& X = b.lattice.position;
  const std::vector<NodeId>&si = b.lattice.spring_i, &sj = b.lattice.spring_j;
  const std::vector<SpringId> slit = b.setup.initially_broken;
  Simulation sim(std::move(b.setup));
  std::int64_t arrived = -1;
  for (std::int64_t s = 0; s < b.steps && arrived < 0; ++s) {
    sim.step();
    if (arrived < 0 && !sim.breaks().empty()) {
      const SpringBreak& last = sim.breaks().back();
      if (0.5 * (X[si[last.spring]].x + X[sj[last.spring]].x) > kWidth - 1.5 * L) arrived = s;
    }
  }
  EXPECT_GE(arrived, 0) << "the crack did not reach the far edge";
  // By the height of their midpoints, in half row spacings: the springs of
  // row k at 2k, the inclined ones between rows k and k + 1 at 2k + 1.
  std::map<long, std::size_t> per_row_line;
  for (const SpringBreak& x : sim.breaks()) ++per_row_line[std::lround((X[si[x.spring]].y + X[sj[x.spring]].y) / row)];
  CrackRun r;
  r.broken = sim.breaks().size();
  for (const auto& [line, count] : per_row_line) r.on_crack_row = std::max(r.on_crack_row, count);
  r.fracture_energy = sim.fracture_energy();
  CrackTracker tracker(b.lattice, slit);
  tracker.add(std::span<const SpringBreak>(sim.breaks()));
  for (const Crack& k : tracker.cracks()) r.peak_tip_speed = std::max(r.peak_tip_speed, k.peak_speed);
  r.rayleigh_speed = elastic_wave_speeds(spec.material).rayleigh;
  return r;
}

}  // namespace

/// The crack's area, m^2: each broken spring of the row stands for L/2 of it.
double crack_area(const CrackRun& r, double L) {
  return static_cast<double>(r.broken) * 0.5 * L * kThickness;
}

TEST(FractureEnergyCrack, ACrackAlongARowTakesGfPerUnitArea) {
  const double L = 0.002;
  const CrackRun r = run(L, 29, fmt::format("fracture_energy = {}", kGf));
  ASSERT_EQ(r.on_crack_row, r.broken) << "the crack left its row";
  EXPECT_GE(r.broken, static_cast<std::size_t>(2 * (kWidth - kSlit) / L) - 4) << "the crack stopped";
  EXPECT_NEAR(r.fracture_energy / (kGf * crack_area(r, L)), 1.0, 0.02);
  // It runs, and slower than the Rayleigh speed.
  EXPECT_GT(r.peak_tip_speed, 0.1 * r.rayleigh_speed);
  EXPECT_LT(r.peak_tip_speed, r.rayleigh_speed);
}

TEST(FractureEnergyCrack, GfKeepsWhatTheCrackTakesAsTheLatticeIsRefinedAndStrengthDoesNot) {
  const CrackRun coarse = run(0.004, 15, fmt::format("fracture_energy = {}", kGf));
  const CrackRun fine = run(0.002, 29, fmt::format("fracture_energy = {}", kGf));
  const double coarse_gf = coarse.fracture_energy / crack_area(coarse, 0.004);
  const double fine_gf = fine.fracture_energy / crack_area(fine, 0.002);
  EXPECT_NEAR(coarse_gf / kGf, 1.0, 0.02);
  EXPECT_NEAR(fine_gf / coarse_gf, 1.0, 0.02);
  // Strength-based: sigma_0^2 A_eff^2 / (2 K) per spring, 2 / L springs per
  // unit length, A_eff ~ L: halving L halves what the crack takes.
  const CrackRun coarse_s = run(0.004, 15, "strength = 20e6");
  const CrackRun fine_s = run(0.002, 29, "strength = 20e6");
  const double ratio =
      (fine_s.fracture_energy / crack_area(fine_s, 0.002)) / (coarse_s.fracture_energy / crack_area(coarse_s, 0.004));
  EXPECT_NEAR(ratio, 0.5, 0.02);
}
