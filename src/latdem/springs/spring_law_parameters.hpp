#pragma once
// The parameters a spring's laws read beside its geometry, one entry per
// spring or per slot of a force pass's layout.
#include <cstddef>
#include <span>
#include <vector>

#include "latdem/core/ids.hpp"

namespace latdem {

/// The springs' own parameters of their laws, one entry per spring (or per
/// slot of a force pass's layout), each empty where the model has none. The
/// layouts copy them per slot (spring_runs, indexed_springs) and a window
/// keeps its springs' (model_window) through for_each_law_field alone: a
/// law with a parameter of its own adds its field here and there.
struct SpringLawParameters {
  std::vector<double> stiffness_normal;  ///< K or K_n, N/m
  std::vector<double> stiffness_shear;   ///< K_s, N/m; empty for central-force models
  std::vector<double> capacity;          ///< R = sigma_0 A_eff, N (Eq. 25); empty: springs never break
  /// h_c, m, one per spring: the spring softens linearly from R at R/K to
  /// nothing at h_c (linear_softening.hpp); empty: it breaks at R at once.
  std::vector<double> critical_elongation;

  /// Whether these springs have shear stiffnesses (normal_shear).
  [[nodiscard]] bool has_shear() const { return !stiffness_shear.empty(); }
};

/// f(a's field, b's field) for each field of two parameter sets, in one order.
template <class A, class B, class F>
void for_each_law_field(A& a, B& b, F&& f) {
  f(a.stiffness_normal, b.stiffness_normal);
  f(a.stiffness_shear, b.stiffness_shear);
  f(a.capacity, b.capacity);
  f(a.critical_elongation, b.critical_elongation);
}

/// Each field `from` fills, entry k that of spring spring_of_slot[k]: per
/// slot from per spring, or a window's springs from the whole's.
inline void gather_law_parameters(const SpringLawParameters& from, std::span<const SpringId> spring_of_slot,
                                  SpringLawParameters& to) {
  for_each_law_field(from, to, [&](const std::vector<double>& per_spring, std::vector<double>& per_slot) {
    per_slot.clear();
    if (per_spring.empty()) return;
    per_slot.resize(spring_of_slot.size());
    for (std::size_t k = 0; k < spring_of_slot.size(); ++k) per_slot[k] = per_spring[spring_of_slot[k]];
  });
}

}  // namespace latdem
