#pragma once
// Softening triangle springs (triangle_damage.hpp) in a sequentially linear
// analysis (docs/statics.md, "Softening by saw-tooth"): each spring follows
// Rots' saw-tooth of its envelope (fracture/saw_tooth.hpp) instead of the
// envelope itself, so that every state between two events is linear: the
// secant stiffness of the present teeth (assemble_secant_stiffness), in
// tension and compression alike.
//
// An event is the least load factor lambda at which a spring's tooth ends,
// at the displacements lambda u (u: those of load factor 1):
// - the intact tooth where the dynamic law starts to soften: its
//   equivalent elongation eta = sqrt(2 Y / K) (damage_criterion.hpp) at
//   its onset h_p (eta is of degree one in u: lambda = h_p / eta), and
//   under the Rankine criterion also its triangles' stress at its strength
//   (sigma_1 at f_t, or the Mohr-Coulomb cap);
// - every later tooth where its jump to the next at fixed displacements
//   would release the energy its saw-tooth gives that jump, K end_i^2
//   (D_(i+1) - D_i) / 2 (of degree two in u). Alone, a spring's jump
//   releases exactly that at eta = end_i; with couplings the release is
//   W(s_i) - W(s_(i+1)) = K h^2 (s_i^2 - s_(i+1)^2) / 2 + h c (s_i - s_(i+1)),
//   c its couplings' sum of M_kl g_l, which eta at s_i alone does not tell.
//   What the spring has released so far is kept, and its later jumps share
//   what is left of its energy e in the saw-tooth's proportions: each
//   spring takes e from intact to broken, whatever its couplings.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/saw_tooth.hpp"

namespace latdem {

class SawToothDamage {
 public:
  /// For a model with the softening triangle law (model.triangle_damage),
  /// `teeth` >= 2 per softening spring; springs flagged `broken` are.
  SawToothDamage(const LatticeModel& model, std::span<const std::uint8_t> broken, int teeth);

  struct Event {
    SpringId spring = 0;
    double load_factor = 0.0;  ///< lambda: where its tooth ends
    double elongation = 0.0;   ///< its h at load factor 1, m
    double released = 0.0;     ///< what its jump releases at lambda u (its spring and coupling pairs), J
  };
  /// The spring whose tooth ends first as u (the equilibrium at load factor
  /// 1 with `scale`, StaticEquilibrium::tension_scale) grows in proportion,
  /// ties to the lowest; none where no spring's tooth can end (all in
  /// compression, or broken).
  [[nodiscard]] std::optional<Event> next_event(const LatticeModel& model, std::span<const Vec2> u,
                                                std::span<const double> scale) const;
  /// Spring e takes its next tooth (or breaks, after its last), releasing
  /// `released` J: its new tension scale, 0 when broken.
  double advance(const LatticeModel& model, SpringId e, double released);
  /// Spring e's present secant damage D_i (1 broken).
  [[nodiscard]] double damage(SpringId e) const;
  /// The dynamic law's state of spring e with the same scale
  /// (TriangleDamage::restore): the envelope's point of its tooth and its
  /// onset, m; 0 and 0 for the intact tooth.
  [[nodiscard]] double peak(SpringId e) const { return tooth_[e] == 0 ? 0.0 : table_[e][tooth_[e]].peak; }
  [[nodiscard]] double onset(const LatticeModel& model, SpringId e) const {
    return tooth_[e] == 0 ? 0.0 : model.springs.onset_elongation[e];
  }

 private:
  [[nodiscard]] const std::vector<SawTooth>& teeth_of(const LatticeModel& model, SpringId e) const;
  /// What spring e's present jump is to release: its saw-tooth's share of what is left of its energy, J.
  [[nodiscard]] double jump_energy(const LatticeModel& model, SpringId e) const;
  /// At the last next_event's u: spring e's couplings' sum over its
  /// triangles of sum_l M_kl g_l (N), and what its jump from scale `now`
  /// to its next tooth's releases (J).
  [[nodiscard]] double coupling_of(SpringId e) const;
  [[nodiscard]] double jump_release(const LatticeModel& model, SpringId e, double now) const;
  /// The least load factor at which intact spring e's triangles meet the Rankine (or Mohr-Coulomb) criterion.
  [[nodiscard]] double stress_load_factor(const LatticeModel& model, SpringId e, std::span<const double> h,
                                          std::span<const double> scale) const;

  int teeth_;
  std::vector<std::uint32_t> tooth_;
  std::vector<std::uint8_t> broken_;
  std::vector<double> released_;                      ///< per spring: what its jumps released so far, J
  mutable std::vector<std::vector<SawTooth>> table_;  ///< per spring, made when first asked for
  std::vector<std::uint32_t> slots_of_spring_;        ///< 2 per spring: its triangles' edge slots 3 t + k (kNoTriangle)
  std::vector<double> strain_of_elongations_, area_;  ///< per triangle: B (9) and its area, m^2
  mutable std::vector<double> h_, coupling_sum_;      ///< per spring h (m); per slot sum_{l != k} M_kl g_l (N)
};

}  // namespace latdem
