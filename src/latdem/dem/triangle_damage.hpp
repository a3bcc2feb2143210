#pragma once
// Softening triangle springs: the damage of every edge of a triangle_springs
// lattice, and how it degrades the edge's spring and its share of the
// triangle couplings together (docs/fracture.md, "Softening triangle
// springs").
//
// Edge k of damage D_k has the tension scale s_k = sqrt(1 - D_k) (0 once
// broken). A triangle's energy is that of its linear triangle law
// (springs/triangle_springs.hpp) in the edges' scaled elongations,
//
//   W = (1/2) g^T M g,   g_k = a_k h_k,   a_k = s_k for h_k > 0, 1 for h_k <= 0,
//
// the congruent scaling S M S of the intact M: positive semi-definite for
// any damage, central (each edge's force a_k (M g)_k acts along it),
// degraded in tension only (a closed crack carries compression with the
// intact triangle: contact), and on an edge alone (no coupling) the secant
// law (1 - D) K h of a softening spring.
//
// The damage is updated at the start of each step from the positions there
// (update), before the step's forces, which then use it: one step's lag, so
// that the update sees whole triangles (both of an edge's, whatever band or
// thread computes them) and the passes stay pure functions of u and the
// scales. A step whose scales changed dissipates what velocity Verlet's
// trapezoid leaves of the stored energy, (1/2) h_0^T (M_0 - M_1) h_1, with
// M_0 the matrix of the last step's forces, M_1 this step's (the force
// passes add it to the fracture account, damaged_triangle_forces.hpp): the
// energy balance closes to velocity Verlet's own error.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// Triangle t's B ((eps_xx, eps_yy, gamma_xy) = B h, triangle_springs.hpp)
/// into B_out (9, row-major), and its area, m^2.
double strain_of_elongations(const SpringArrays& s, const TriangleCouplingTerms& c, std::size_t t, double* B_out);

/// Each spring's onset h_p (m): the equivalent elongation eta of the intact
/// spring under the uniaxial stress of its strength f_t,e = R E' / (K l)
/// along it, eta = sqrt(h N / K) with h = R / K and N = f_t,e sum over its
/// triangles of A s (B^T n n)_k (the edge force of that stress), so that
/// its damage starts at f_t,e along it, whatever its couplings. For a model
/// with triangle couplings and its law; the springs' capacities.
std::vector<double> triangle_spring_onsets(const LatticeModel& model);

/// What a force pass measured of the edges for the damage update, per slot
/// of its layout: h, and the couplings' sum over the edge's triangles of
/// sum_{l != k} M_kl g_l (indexed_springs.hpp's IndexedDamage); and the
/// layout's own per slot: its spring and that spring's K.
struct EdgeMeasures {
  std::span<const double> h, coupling;
  std::span<const SpringId> spring_of_slot;
  std::span<const double> stiffness;
};

class TriangleDamage {
 public:
  TriangleDamage() = default;
  /// For a model with triangle couplings, its law (model.triangle_damage)
  /// and per spring a capacity, a softening energy and an onset. Throws
  /// std::invalid_argument otherwise.
  explicit TriangleDamage(const LatticeModel& model, std::span<const std::uint8_t> broken);

  [[nodiscard]] bool empty() const { return scale_.empty(); }
  /// Spring e's largest equivalent elongation since its onset, m (0 before).
  [[nodiscard]] std::span<const double> peak() const { return peak_; }
  /// Spring e's onset h_p = R / K once its criterion has been met, m (0 before).
  [[nodiscard]] std::span<const double> onset() const { return onset_; }
  /// The scales s = sqrt(1 - D) of this step's forces and of the last's.
  [[nodiscard]] std::span<const double> scale() const { return scale_; }
  [[nodiscard]] std::span<const double> scale_before() const { return scale_before_; }
  [[nodiscard]] double damage(SpringId e) const { return 1.0 - scale_[e] * scale_[e]; }
  /// Keeps the scales also in a force layout's slot order (spring_of_slot,
  /// a permutation of the springs), for its pass to read as they are.
  void set_slot_order(std::span<const SpringId> spring_of_slot);
  [[nodiscard]] std::span<const double> scale_in_slots() const { return scale_slot_; }
  [[nodiscard]] std::span<const double> scale_before_in_slots() const { return scale_before_slot_; }

  /// The damage from the displacements u at a step's start: raises each
  /// intact spring's peak in tension, starts it softening where its
  /// criterion is met, breaks it (broken[e] = 1, a break appended, in spring
  /// order, with its tension and no energy: its dissipation is the passes')
  /// at the end of its envelope. The last scales become scale_before().
  /// On `threads` OpenMP threads; the result does not depend on their
  /// number. `measured`: what the last force pass measured at these u
  /// (null: measured here, the same bits).
  void update(const LatticeModel& model, std::span<const Vec2> u, std::span<std::uint8_t> broken,
              std::vector<SpringBreak>& breaks, int threads, const EdgeMeasures* measured = nullptr);
  /// Over several processes: update() then updates springs [first, last)
  /// alone (this process's own), measuring them and their triangles from u
  /// (current there: the own particles and the halo), never from a pass;
  /// the other processes' springs take their scales by adopt_scale.
  void set_own_springs(const LatticeModel& model, std::size_t first, std::size_t last);
  /// The springs whose scale the last update changed, each with its new
  /// scale, ascending.
  [[nodiscard]] std::span<const std::pair<SpringId, double>> changes() const { return changes_; }
  /// Spring e's scale as another process's update set it.
  void adopt_scale(SpringId e, double s) {
    set_scale(e, s);
    adopted_.push_back(e);
    ++version_;
  }
  /// update() where the last force pass at these u named every spring
  /// whose damage can change (the triangles' elements'
  /// ElementDamage::candidates, lists of them in any order, repeated): the
  /// same result, the others neither measured nor looked at. After
  /// set_own_springs, the named springs of [first, last) alone: the passes
  /// of a process's bands and the crossings beside them hold every
  /// triangle of its own springs, so they name each of them that can change.
  void update_named(const LatticeModel& model, std::span<const Vec2> u, std::span<std::uint8_t> broken,
                    std::vector<SpringBreak>& breaks, std::span<const std::vector<SpringId>> named);

  /// Counts the changes of the scales and peaks (each update, adopted
  /// scale and restore adds one), for a copy of them kept elsewhere.
  [[nodiscard]] std::uint64_t version() const { return version_; }
  /// Whether every spring whose state changed since version v is in
  /// changes() or adopted(): v at or after the last update's start.
  [[nodiscard]] bool changes_cover(std::uint64_t v) const { return v >= update_start_version_; }
  [[nodiscard]] std::span<const SpringId> adopted() const { return adopted_; }
  /// The share of its spring's release threshold (J, the twice-released
  /// energy below which its damage does not change) that the edge of
  /// triangle slot 3 t + k tests in the triangles' elements, a float at or
  /// below it (+inf where the spring is broken): the spring's shares sum
  /// to at most its threshold. Each triangle's share is its part of the
  /// spring's edge force under uniaxial stress along the spring (the
  /// common case's split: two triangles of a uniform strain reach their
  /// shares together).
  [[nodiscard]] float element_threshold(const LatticeModel& model, std::size_t slot) const;

  /// A saved state's peaks and onsets (empty: none softening); the scales follow from them.
  void restore(const LatticeModel& model, std::span<const double> peak, std::span<const double> onset,
               std::span<const std::uint8_t> broken);

 private:
  static constexpr std::uint32_t kNone = 0xffffffffu;
  [[nodiscard]] double scale_of(const LatticeModel& model, SpringId e, bool broken) const;
  /// Whether the stress of spring e's triangles meets the law's criterion
  /// (damage_criterion.hpp), e intact at elongation h, its scale s (after h_).
  [[nodiscard]] bool stress_criterion_met(const LatticeModel& model, SpringId e, double h, double s) const;
  /// Spring e's damage from its elongation h > 0, K, the scale of the
  /// step's forces and its couplings' sum over its triangles (update's
  /// measures): its onset, peak and scale, a break (into `found`) or a
  /// change (into `changes`); its release threshold in slot order too
  /// where slot_threshold is given.
  void decide(const LatticeModel& model, SpringId e, double h, double K, double scale, double couplings,
              double threshold, std::span<std::uint8_t> broken, std::vector<SpringBreak>& found,
              std::vector<std::pair<SpringId, double>>& changes, double* slot_threshold);
  /// update_named for spring e, its measures by `measure` (h_, stamped).
  template <class Measure>
  void update_named_spring(const LatticeModel& model, SpringId e, std::span<std::uint8_t> broken,
                           std::vector<SpringBreak>& found, Measure& measure);
  /// The last scales become the step before's: only those that changed since differ.
  void start_update();
  /// Triangle t's sum_{l != k} M_kl g_l of each edge k, g = a h at h_ and the
  /// scales of the step's forces, into coupling_sum_.
  void measure_couplings(const TriangleCouplingTerms& c, std::size_t t) {
    double g[3];
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId e = c.springs[3 * t + k];
      g[k] = h_[e] > 0.0 ? scale_before_[e] * h_[e] : h_[e];
    }
    const double m01 = c.coupling[3 * t], m12 = c.coupling[3 * t + 1], m20 = c.coupling[3 * t + 2];
    coupling_sum_[3 * t] = m01 * g[1] + m20 * g[2];
    coupling_sum_[3 * t + 1] = m01 * g[0] + m12 * g[2];
    coupling_sum_[3 * t + 2] = m12 * g[1] + m20 * g[0];
  }
  /// Spring e's couplings' sum over its triangles, from coupling_sum_.
  [[nodiscard]] double couplings_of_spring(std::size_t e) const {
    double sum = 0.0;
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t slot = slots_of_spring_[2 * e + static_cast<std::size_t>(side)];
      if (slot != kNone) sum += coupling_sum_[slot];
    }
    return sum;
  }

  /// Sets spring e's scale, in slot order too.
  void set_scale(SpringId e, double s) {
    scale_[e] = s;
    if (!slot_of_spring_.empty()) scale_slot_[slot_of_spring_[e]] = s;
  }

  std::vector<double> peak_, onset_, scale_, scale_before_;
  std::vector<std::uint32_t> slot_of_spring_;  ///< empty: no slot order
  std::vector<double> scale_slot_, scale_before_slot_;
  /// In the last measured update's slot order: release_threshold of each
  /// spring's onset and peak (current: kept so since that update).
  std::vector<double> release_threshold_slot_;
  bool slot_thresholds_current_ = false;
  /// Per spring its (up to) two triangles' edge slots 3 t + k, kNone where fewer.
  std::vector<std::uint32_t> slots_of_spring_;
  /// Per triangle: B (9, row-major) with (eps_xx, eps_yy, gamma_xy) = B g,
  /// and its area, m^2 (the Rankine criterion's).
  std::vector<double> strain_of_elongations_, area_;
  /// Per triangle slot, the step's sum_{l != k} M_kl g_l, N; per spring
  /// its elongation h (m) and the sum over its triangles, N.
  std::vector<double> coupling_sum_, h_, coupling_of_spring_;
  std::vector<std::vector<SpringBreak>> thread_breaks_;
  /// Per thread, the springs whose scale it changed and their scales; all of them in spring order.
  std::vector<std::vector<std::pair<SpringId, double>>> thread_changes_;
  /// Since the last update: its own changes, and the springs whose scale it adopted from others.
  std::vector<std::pair<SpringId, double>> changes_;
  std::vector<SpringId> adopted_;
  /// Per triangle slot 3 t + k: its part of the edge force of spring
  /// c.springs[3 t + k] under uniaxial stress along it, over the spring's
  /// (element_threshold's share).
  std::vector<double> release_share_;
  std::uint64_t version_ = 1, update_start_version_ = 1;
  /// update_named's stamps: per spring, this update's where it measured
  /// h_ and where it decided; per triangle, where it measured coupling_sum_.
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> spring_stamp_, triangle_stamp_;
  std::vector<std::uint64_t> named_bits_;  ///< update_named's names, a bit a spring (all clear between updates)
  const double* measured_h_ = nullptr;     ///< during an update from a pass's measures: their h, in slot order
  /// The springs update() updates, the edges and the triangles it measures for them.
  bool own_range_ = false;
  std::size_t own_first_ = 0, own_last_ = 0, edge_first_ = 0, edge_last_ = 0, triangle_first_ = 0, triangle_last_ = 0;
};

}  // namespace latdem
