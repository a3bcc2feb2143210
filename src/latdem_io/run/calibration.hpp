#pragma once
// `latdem calibrate CASE`: the virtual tests that define a case's material
// inputs, run on the case's own lattice kind, spacing, springs and
// fracture law (docs/fracture.md, "Calibration"), and what they achieve
// beside what the case gives:
// - elasticity: a bar of 20 L x 40 L between rollers stretched statically
//   (dem/linear_statics.hpp): E and nu from its stress and strains;
// - direct tension (with [fracture]): the same bar pulled apart between
//   rollers: f_t, its peak stress;
// - a straight mode-I crack (with [fracture]): the bar with every spring
//   outside a band about its middle (+-0.75 L; on the hex lattice the
//   springs between two rows) 100 times stronger, pulled apart: what the
//   fracture account took per unit area of the crack, G_F.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace latdem::io {

struct CalibrationResult {
  std::string lattice;  ///< the specimen's lattice and springs, in words
  double width = 0.0, height = 0.0, spacing = 0.0;  ///< the bar's, m
  double given_youngs_modulus = 0.0, given_poisson_ratio = 0.0;
  double youngs_modulus = 0.0, poisson_ratio = 0.0;  ///< achieved, of the material's plane model
  bool fracture = false;
  std::optional<double> given_tensile_strength, given_fracture_energy;  ///< Pa, J/m^2
  double tensile_strength = 0.0;  ///< the direct tension's peak stress, Pa
  double fracture_energy = 0.0;   ///< the straight crack's fracture account per area, J/m^2
  bool separated = false;         ///< whether the crack's bar came apart (its mean pull below 2 % of its peak)
  double seconds = 0.0;           ///< wall time of the tests
};

/// Runs the tests for the case in `file` with `overrides` (as --set).
/// Throws CaseError for a case it cannot calibrate (a mesh lattice, the FEM).
CalibrationResult calibrate_case(const std::filesystem::path& file, const std::vector<std::string>& overrides);

/// The result as the command prints it: given, achieved and their ratio.
std::string calibration_text(const CalibrationResult& result);

}  // namespace latdem::io
