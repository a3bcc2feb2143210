#pragma once
// The spring models a case file can name, registered in one table
// (spring_model.cpp) under their case-file names.
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "latdem/material/material.hpp"
#include "latdem/springs/central_laws.hpp"

namespace latdem {

enum class SpringModel { k1, k2, normal_shear, central_area, triangle_springs };

/// What a model's connection elements are made of: the force passes, the
/// step and the checks read this, not which of the model's arrays are filled.
/// Every model has a normal spring per element (SpringArrays).
struct SpringModelTerms {
  bool shear = false;      ///< a shear spring beside each normal one (SpringArrays::stiffness_shear)
  bool area = false;       ///< a three-body area term per triangle (TriangleAreaTerms)
  bool couplings = false;  ///< couplings between each triangle's edges (TriangleCouplingTerms)
  /// The law of its normal springs (central_laws.hpp), which every force pass calls.
  CentralLaw central_law = CentralLaw::brittle_linear;

  /// Terms on triangles, which a broken edge takes with it.
  [[nodiscard]] constexpr bool triangle_terms() const { return area || couplings; }
  /// Central springs and nothing else (k1, k2).
  [[nodiscard]] constexpr bool central_springs_alone() const { return !shear && !triangle_terms(); }
  /// Finite kinematics (force along the current line): a shear spring,
  /// measured against fixed directions, has no such form.
  [[nodiscard]] constexpr bool finite_kinematics() const { return !shear; }
  /// Linear softening (linear_softening.hpp): central springs alone.
  [[nodiscard]] constexpr bool softening() const { return central_springs_alone(); }
  /// The vector passes (dem/spring_runs.hpp, dem/indexed_springs.hpp) take
  /// central springs, and the indexed pass their couplings; area terms go
  /// triangle by triangle after either (dem/area_forces.hpp).
  [[nodiscard]] constexpr bool indexed_pass() const { return !shear && !area; }
  /// A crossing's springs can give their forces one end at a time (two
  /// threads, each writing its own band): elastic central springs alone.
  [[nodiscard]] constexpr bool one_end_at_a_time() const { return central_springs_alone(); }
};

struct SpringModelInfo {
  std::string_view name;  ///< case-file name
  SpringModel model;
  std::string_view description;
  SpringModelTerms terms;
};

/// Every model, in the order the docs list them.
std::span<const SpringModelInfo> spring_models();
/// The terms of a model (its entry's).
SpringModelTerms spring_model_terms(SpringModel model);
std::optional<SpringModel> find_spring_model(std::string_view name);
std::string_view spring_model_name(SpringModel model);

/// Why this material cannot use this model (an empty optional when it can):
/// K2 needs nu > 0, normal+shear needs nu <= 1/3 (its shear spring turns
/// negative beyond). nu here is the plane-stress-equivalent ratio.
std::optional<std::string> spring_model_refusal(SpringModel model, const Material& material);

/// A lattice whose Poisson's ratio is not the material's: the single-spring
/// models (k1, k2) behave as an isotropic solid with nu = 1/3 (plane stress;
/// 1/4 in plane strain) and E = 2 K / (sqrt(3) s) whatever the material
/// (docs/model.md section 3). Both constants in the material's own plane model.
struct LatticeMismatch {
  double lattice_youngs_modulus = 0.0;  ///< Pa
  double lattice_poisson_ratio = 0.0;
};
/// Poisson's ratios closer than this to the lattice's count as matched (the
/// paper's 0.33 for 1/3).
inline constexpr double kPoissonRatioMatchTolerance = 0.005;
/// The lattice's real constants when a single-spring model is given a
/// Poisson's ratio it cannot have (empty for every other model and material).
std::optional<LatticeMismatch> spring_model_mismatch(SpringModel model, const Material& material);

/// Whether the model's stiffness is set triangle by triangle (triangle_springs)
/// rather than by one set of constants for every spring.
bool is_per_triangle(SpringModel model);

/// Spring constants of a model: normal (axial), shear (zero for central models), area term, N/m.
/// Zero for a per-triangle model (triangle_springs.hpp gives its constants).
struct SpringConstants {
  double normal = 0.0;
  double shear = 0.0;
  double area = 0.0;  ///< C of the triangle area term, N/m (central_area only)
};
SpringConstants spring_constants(SpringModel model, const Material& material);

}  // namespace latdem
