#pragma once
// The springs' rupture in a run: which springs are broken, every break so
// far (its time, spring and the energy it took), the softening springs'
// largest elongation, and which triangles' edge couplings (triangle_springs)
// the breaks took with them. Without capacities and with no spring started
// broken it is empty: springs cannot break.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "latdem/dem/energy_accounts.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/step_domain.hpp"
#include "latdem/dem/triangle_damage.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

class RuptureRecord {
 public:
  RuptureRecord() = default;
  /// Throws std::invalid_argument for softening springs without a capacity
  /// and a critical elongation each, softening on a model with terms
  /// besides central springs, or a spring id out of range.
  RuptureRecord(const LatticeModel& model, std::span<const SpringId> initially_broken);

  /// Whether springs can break (capacities given) or some started broken.
  [[nodiscard]] bool enabled() const { return !broken_.empty(); }
  /// 1 for each broken spring (empty without rupture).
  [[nodiscard]] std::span<const std::uint8_t> broken() const { return broken_; }
  /// The same, for the halo exchange that fills the neighbours' flags in.
  [[nodiscard]] std::span<std::uint8_t> broken_flags() { return broken_; }
  [[nodiscard]] std::size_t broken_count() const { return broken_count_; }
  [[nodiscard]] const std::vector<SpringBreak>& breaks() const { return breaks_; }
  /// Softening springs' largest elongation so far, m (empty: brittle
  /// springs); softening triangle springs' largest equivalent elongation.
  [[nodiscard]] std::span<const double> peak_elongation() const {
    return triangle_damage_.empty() ? std::span<const double>(peak_elongation_) : triangle_damage_.peak();
  }
  /// Softening triangle springs' equivalent elongation at their onset, m (empty otherwise).
  [[nodiscard]] std::span<const double> softening_onset() const { return triangle_damage_.onset(); }
  [[nodiscard]] bool softening() const { return !peak_elongation_.empty() || !triangle_damage_.empty(); }
  /// Whether the springs are softening triangle springs (triangle_damage.hpp).
  [[nodiscard]] bool triangle_damage() const { return !triangle_damage_.empty(); }
  /// Softening triangle springs: their scales kept in a force layout's slot order too.
  void set_damage_slot_order(std::span<const SpringId> spring_of_slot) {
    triangle_damage_.set_slot_order(spring_of_slot);
  }
  /// Their tension scales sqrt(1 - D) (empty otherwise).
  [[nodiscard]] std::span<const double> tension_scale() const { return triangle_damage_.scale(); }
  /// Softening triangle springs: their damage from u at a step's start (TriangleDamage::update).
  void update_damage(const LatticeModel& model, std::span<const Vec2> u, int threads,
                     const EdgeMeasures* measured = nullptr) {
    triangle_damage_.update(model, u, broken_, breaks_, threads, measured);
  }
  /// The same where the last force pass named every spring whose damage can change (TriangleDamage::update_named).
  void update_damage_named(const LatticeModel& model, std::span<const Vec2> u,
                           std::span<const std::vector<SpringId>> named) {
    triangle_damage_.update_named(model, u, broken_, breaks_, named);
  }
  /// Over several processes: update_damage then updates springs [first, last) alone (TriangleDamage::set_own_springs).
  void set_damage_own_springs(const LatticeModel& model, std::size_t first, std::size_t last) {
    triangle_damage_.set_own_springs(model, first, last);
  }
  /// Over several processes, after update_damage: gives every process the
  /// scales, flags and breaks each found for its own springs, the breaks
  /// since `breaks_before` in spring order (the processes' in rank order)
  /// and named by the whole lattice's ids, as one process logs them.
  void share_damage(StepDomain& domain, std::size_t breaks_before);
  /// Spring e's damage D: 1 broken, 0 intact, in between past a softening spring's peak.
  [[nodiscard]] double damage(const SpringArrays& springs, SpringId e) const;

  /// What a force pass reads and records: the capacities (infinite where
  /// only a slit breaks springs), the flags, the break log, the drift
  /// velocity that led to u (empty before any step) and dt.
  [[nodiscard]] RuptureState state(const LatticeModel& model, std::span<const Vec2> drift_velocity, double dt);

  /// Whether breaks since `breaks_before` took edge couplings with them, to release (release_couplings).
  [[nodiscard]] bool couplings_to_release(std::size_t breaks_before) const {
    return !couplings_released_.empty() && breaks_.size() > breaks_before;
  }
  /// The couplings of intact triangles with an edge among the breaks since
  /// `breaks_before` go with the first such break, their energy from
  /// released_energy(t), measured by the process that owns the triangle's
  /// lowest particle ([own_begin, own_end)) and summed over the processes.
  template <class ReleasedEnergy>
  void release_couplings(std::size_t breaks_before, const LatticeModel& model, StepDomain& domain, NodeId own_begin,
                         NodeId own_end, ReleasedEnergy&& released_energy);
  /// The flags of the springs of the breaks since `breaks_before` (the
  /// whole lattice's ids) that this process holds: 1.
  void mark_broken(std::size_t breaks_before, const StepDomain& domain);
  /// The breaks since `breaks_before` happened at `time`: stamps them, adds
  /// their energy to the fracture energy, and counts them.
  void account(std::size_t breaks_before, double time, EnergyAccounts& energy);
  /// broken_count() from the flags: over processes each counts its own springs [e0, e1).
  void count(StepDomain& domain, std::size_t e0, std::size_t e1);
  /// A saved state's flags, breaks and peaks; which triangles' couplings are gone follows the flags.
  void restore(const LatticeModel& model, const std::vector<std::uint8_t>& broken,
               const std::vector<SpringBreak>& breaks, const std::vector<double>& peak_elongation,
               const std::vector<double>& softening_onset = {});

 private:
  /// Which of its two slots a break of spring e gives the energy of its
  /// side `side`'s triangle, whose lowest particle is `lowest`: the side,
  /// but where a window holds one triangle of e alone (a spring along a
  /// row), 0 for the one below the row and 1 for the one above.
  [[nodiscard]] std::size_t release_slot(const LatticeModel& model, SpringId e, NodeId lowest, int side) const;
  /// The lowest particle of triangle t's edges.
  [[nodiscard]] static NodeId lowest_particle(const LatticeModel& model, std::uint32_t t);

  std::vector<std::uint8_t> broken_;
  std::vector<double> peak_elongation_;           ///< softening springs' largest elongation, m; empty: brittle
  TriangleDamage triangle_damage_;                ///< softening triangle springs; empty otherwise
  std::vector<double> damage_mine_, damage_all_;  ///< share_damage's messages
  std::vector<double> unbreakable_;               ///< infinite capacities when only a slit breaks springs
  // The edge couplings a break takes with it (triangle_springs): per spring
  // its coupling triangles (2 slots, kNoTriangle where fewer), and per
  // triangle whether its couplings are gone (an edge broken).
  std::vector<std::uint32_t> coupling_triangles_of_spring_;
  std::vector<std::uint8_t> couplings_released_;
  std::vector<double> released_energy_;  ///< per fresh break and side: the energy, and 1 where measured
  std::vector<SpringBreak> breaks_;
  std::size_t broken_count_ = 0;
};

template <class ReleasedEnergy>
void RuptureRecord::release_couplings(std::size_t breaks_before, const LatticeModel& model, StepDomain& domain,
                                      NodeId own_begin, NodeId own_end, ReleasedEnergy&& released_energy) {
  // Every process has the same new breaks (in the whole lattice's ids) and
  // marks the triangles of them it holds; the owner of a triangle's lowest
  // particle measures it. Each break releases at most two triangles, in the
  // order of their whole-lattice ids (release_slot); every process adds the
  // energies in that order (one process: each break's triangles in its
  // order, the same sums).
  const std::size_t fresh = breaks_.size() - breaks_before;
  released_energy_.assign(4 * fresh, 0.0);
  for (std::size_t k = 0; k < fresh; ++k) {
    const std::optional<std::size_t> e = domain.local_spring(breaks_[breaks_before + k].spring);
    if (!e) continue;  // nor any triangle of it: a window's triangles have their edges
    const std::uint32_t* triangles = &coupling_triangles_of_spring_[2 * *e];
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t t = triangles[side];
      if (t == kNoTriangle || couplings_released_[t] != 0) continue;
      couplings_released_[t] = 1;
      const NodeId lowest = lowest_particle(model, t);
      if (lowest < own_begin || lowest >= own_end) continue;
      const std::size_t slot = release_slot(model, static_cast<SpringId>(*e), lowest, side);
      released_energy_[4 * k + 2 * slot] = released_energy(t);
      released_energy_[4 * k + 2 * slot + 1] = 1.0;
    }
  }
  domain.sum_owned_terms(released_energy_);
  for (std::size_t k = 0; k < fresh; ++k)
    for (std::size_t slot = 0; slot < 2; ++slot)
      if (released_energy_[4 * k + 2 * slot + 1] != 0.0)
        breaks_[breaks_before + k].energy += released_energy_[4 * k + 2 * slot];
}

}  // namespace latdem
