#pragma once
// The parameters a spring's laws read beside its geometry, one entry per
// spring or per slot of a force pass's layout.
#include <cstddef>
#include <span>
#include <vector>

#include "latdem/core/ids.hpp"
#include "latdem/springs/central_laws.hpp"

namespace latdem {

/// The fields of the springs' own parameters of their laws, each a Field:
/// one entry per spring (or per slot of a force pass's layout), empty where
/// the model has none.
template <class Field>
struct LawFields {
  Field stiffness_normal;  ///< K or K_n, N/m
  Field stiffness_shear;   ///< K_s, N/m; empty for central-force models
  Field capacity;          ///< R = sigma_0 A_eff, N (Eq. 25); empty: springs never break
  /// h_c, m, one per spring: the spring softens linearly from R at R/K to
  /// nothing at h_c (linear_softening.hpp); empty: it breaks at R at once.
  Field critical_elongation;
  /// e, J, one per spring: what a softening triangle spring takes from
  /// intact to broken, its share of G_F (dem/triangle_damage.hpp); empty otherwise.
  Field softening_energy;
  /// h_p, m, one per spring: the equivalent elongation at which a softening
  /// triangle spring's damage starts (triangle_spring_onsets); empty otherwise.
  Field onset_elongation;
};

/// The springs' parameters and the central law that reads them. The
/// layouts copy them per slot (spring_runs, indexed_springs) and a window
/// keeps its springs' (model_window) through for_each_law_field alone: a
/// law with a parameter of its own adds its field to LawFields and
/// for_each_law_field.
struct SpringLawParameters : LawFields<std::vector<double>> {
  /// Which law of springs/central_laws.hpp reads them.
  CentralLaw central_law = CentralLaw::brittle_linear;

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
  f(a.softening_energy, b.softening_energy);
  f(a.onset_elongation, b.onset_elongation);
}

/// Each field `from` fills, entry k that of spring spring_of_slot[k]: per
/// slot from per spring, or a window's springs from the whole's.
inline void gather_law_parameters(const SpringLawParameters& from, std::span<const SpringId> spring_of_slot,
                                  SpringLawParameters& to) {
  to.central_law = from.central_law;
  for_each_law_field(from, to, [&](const std::vector<double>& per_spring, std::vector<double>& per_slot) {
    per_slot.clear();
    if (per_spring.empty()) return;
    per_slot.resize(spring_of_slot.size());
    for (std::size_t k = 0; k < spring_of_slot.size(); ++k) per_slot[k] = per_spring[spring_of_slot[k]];
  });
}

/// The fields' first entries, null where empty: what every pass reads its
/// laws from. A local copy that no store through a force array can be taken
/// to change (a vector pass storing by memcpy would otherwise reload each
/// field's address from the layout for every eight springs); the reference
/// pass points its capacities at its rupture state's.
using LawFieldPointers = LawFields<const double*>;

inline LawFieldPointers pointers_of(const LawFields<std::vector<double>>& p) {
  LawFieldPointers pointers{};
  for_each_law_field(p, pointers, [](const std::vector<double>& field, const double*& first) {
    first = field.empty() ? nullptr : field.data();
  });
  return pointers;
}

/// Entry k's law, a central law's type at one slot (Law<double>,
/// central_laws.hpp), with its rupture's parameters where kRupture: how
/// every pass reads one spring's law.
template <class Law, bool kRupture>
inline Law law_at(const LawFieldPointers& p, std::size_t k) {
  return Law::template load<kRupture>(p, [k](const double* field) { return field[k]; });
}

}  // namespace latdem
