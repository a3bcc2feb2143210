#pragma once
// The bar the softening tests pull apart, one specimen for the dynamic runs
// (test_triangle_softening.cpp) and the sequentially linear analysis
// (test_saw_tooth_analysis.cpp), which compares itself with them: 40 x 20 mm
// on a random lattice of triangle springs (concrete: E = 30 GPa, nu = 0.2),
// its crack along y = height / 2 (springs within 0.75 L of it keep the
// case's strength, the others are 100 times stronger), the bottom held in
// y, the top pulled at 0.05 m/s up to 1 m.
#include <fmt/format.h>

#include <string>

namespace latdem::test {

constexpr double kBarWidth = 0.04, kBarHeight = 0.02, kBarThickness = 0.01;  ///< m
constexpr double kBarTensileStrength = 3e6, kBarFractureEnergy = 100.0;      ///< Pa, J/m^2

struct SofteningBar {
  double spacing = 0.002;  ///< L, m
  int seed = 1;
  std::string curve = "linear";    ///< fracture.softening
  std::string solver = "dem";      ///< "static": the sequentially linear analysis
  std::string time;                ///< the [time] table's keys, one a line
  std::string bottom_ux = "free";  ///< the bottom wall's ux: "free" (rollers) or "fixed"
  std::string extra;               ///< more tables (a [stop]), TOML
};

inline std::string softening_bar_case(const SofteningBar& b) {
  const double lo = 0.5 * kBarHeight - 0.75 * b.spacing, hi = 0.5 * kBarHeight + 0.75 * b.spacing;
  return fmt::format(
      "solver = \"{11}\"\n"
      "[plate]\nlength = {0}\nheight = {1}\nthickness = {2}\n"
      "[lattice]\nkind = \"random\"\nspacing = {3}\nseed = {4}\n"
      "[material]\nyoungs_modulus = 30e9\npoisson_ratio = 0.2\ndensity = 2400.0\n"
      "[springs]\nmodel = \"triangle_springs\"\n"
      "[time]\n{12}"
      "[fracture]\ntensile_strength = {5}\nfracture_energy = {6}\nsoftening = \"{7}\"\n"
      "{13}"
      "[[defects]]\nkind = \"weak_zone\"\nfactor = 100.0\nbox = {{ min = [-1.0, -1.0], max = [1.0, {8}] }}\n"
      "[[defects]]\nkind = \"weak_zone\"\nfactor = 100.0\nbox = {{ min = [-1.0, {9}], max = [1.0, 1.0] }}\n"
      "[[walls]]\nname = \"bottom\"\nnodes = \"bottom\"\nux = \"{10}\"\nuy = \"fixed\"\n"
      "[[walls]]\nname = \"top\"\nnodes = \"top\"\nux = \"free\"\n"
      "uy = {{ velocity = 0.05, end_displacement = 1.0 }}\n",
      kBarWidth, kBarHeight, kBarThickness, b.spacing, b.seed, kBarTensileStrength, kBarFractureEnergy, b.curve, lo, hi,
      b.bottom_ux, b.solver, b.time, b.extra);
}

}  // namespace latdem::test
