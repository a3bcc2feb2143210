#pragma once
// All internal forces of a lattice model: the spring pass (with rupture)
// followed by the triangle area terms, which see the springs' new state.
#include <span>
#include <utility>

#include "latdem/core/exact_sum.hpp"
#include "latdem/dem/element_damage.hpp"
#include "latdem/dem/force_layout.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// Per-band scratch the threaded pass reuses from step to step (no
/// allocation in the step loop once it has grown).
struct ForceWorkspace {
  /// One cache line per slot: threads writing neighbouring slots would
  /// otherwise pass the line between their cores at every write.
  struct alignas(64) Slot {
    double energy = 0.0;
    double softening_dissipation = 0.0;
    std::vector<SpringBreak> breaks;
  };
  std::vector<Slot> slots;  ///< per band (inside), then per boundary (crossing)
  /// The broken state in run order (layout.runs), kept equal to rupture->broken
  /// by the pass itself; whoever changes rupture->broken otherwise (a restore)
  /// sets broken_slot_current = false.
  std::vector<double> broken_slot;  ///< 1.0 broken, 0.0 intact: loads straight into vectors
  bool broken_slot_current = false;
  std::vector<std::uint8_t> run_has_broken;  ///< per run of model.runs, with broken_slot
  /// The indexed pass (layout.indexed): the broken state per slot (kept like
  /// broken_slot, with broken_slot_current), one scratch per OpenMP thread
  /// for a band's springs, and one for the boundaries' regions.
  std::vector<std::uint8_t> broken_indexed;
  std::vector<IndexedScratch> indexed_local;
  IndexedScratch indexed_regions;
  /// The triangles' elements (layout.elements): one corner scratch per
  /// OpenMP thread, and with rupture each pass's break state (kept like
  /// broken_slot, with broken_slot_current).
  std::vector<std::vector<double>> element_corner;
  std::vector<ElementBreakState> element_breaks;
  std::vector<float> element_onset;  ///< per spring (spring_break_onsets): the capacities do not change
  /// Softening triangle springs in the indexed pass: their scales per slot
  /// (gathered by each pass), and what the pass measured for the next
  /// damage update (IndexedDamage), current while damage_measured.
  std::vector<double> damage_scale, damage_scale_before, damage_h, damage_coupling, damage_factor, damage_g, damage_h0;
  std::vector<std::uint8_t> damage_changed;
  bool damage_measured = false;
  /// Softening triangle springs in the triangles' elements: each pass's
  /// copy of the damage, and the springs each pass named for the next
  /// damage update (ElementDamage::candidates), current while damage_named.
  ElementDamageStates element_damage;
  std::vector<std::vector<SpringId>> element_candidates;
  bool damage_named = false;
};

/// One evaluation of the lattice forces, band by band (band_schedule.hpp):
/// the building block of compute_lattice_forces and of the fused step
/// (Simulation::sweep_step). Call inside(b) for every band and crossing(b)
/// for every boundary b < bands() - 1, crossing(b) after inside(b) and
/// inside(b + 1), each with f already zero at the nodes it adds to; calls
/// on different bands (or boundaries) may run on different threads, and
/// each particle gets its forces in the same order whatever the threads.
/// Then finish().
class LatticeForcePass {
 public:
  /// `layout` (null: none) says which pass runs: its runs, its indexed
  /// slots, or without either the reference pass.
  LatticeForcePass(const LatticeModel& model, const ForceLayout* layout, std::span<const Vec2> u, std::span<Vec2> f,
                   RuptureState* rupture, bool want_energy, ForceWorkspace& workspace);
  [[nodiscard]] std::size_t bands() const { return schedule_->bands(); }
  [[nodiscard]] const BandSchedule& schedule() const { return *schedule_; }
  /// Springs and triangles with every node in band b.
  void inside(std::size_t b);
  /// Springs and triangles from band b's last row into band b + 1.
  void crossing(std::size_t b);
  /// Whether crossing(b) can be done as two halves, crossing_i_ends(b) and
  /// crossing_j_ends(b), each adding the forces on one band's particles
  /// only (elastic central springs without area terms): same forces, same
  /// order at every particle, and no thread writes the other band.
  [[nodiscard]] bool can_split_crossing() const { return split_; }
  /// Whether the indexed pass runs (an irregular lattice), and its region
  /// scratch's h, which a crossing reads from the inside passes beside it.
  [[nodiscard]] bool indexed() const { return use_indexed_; }
  [[nodiscard]] std::span<double> region_h() { return ws_.indexed_regions.h; }
  /// Whether the triangles' elements run: with rupture each edge of theirs
  /// keeps its own state, so a process needs no flags from its neighbours.
  [[nodiscard]] bool elements() const { return use_elements_; }
  /// Softening triangle springs over processes, once the neighbours' region
  /// halo is in: the scaled elongations g = a h of boundary b's region slots
  /// that a neighbour's inside pass measured (from below: band b's, else
  /// band b + 1's), as that pass found them, for the crossing to read.
  void complete_received_region(std::size_t b, bool from_below);
  void crossing_i_ends(std::size_t b);
  void crossing_j_ends(std::size_t b);
  /// Appends the breaks to rupture->breaks in spring order; returns the
  /// elastic energy (J) when want_energy.
  double finish();

 private:
  void run(std::size_t slot, bool crossing, std::size_t b, RunEnds ends = RunEnds::both);
  /// The softening springs' scales and the workspace's damage scratch, as the indexed pass reads them.
  [[nodiscard]] IndexedDamage workspace_damage();

  const LatticeModel& m_;
  const ForceLayout& layout_;
  SpringModelTerms terms_;  ///< the model's, looked up once per pass
  std::span<const Vec2> u_;
  std::span<Vec2> f_;
  RuptureState* rupture_;
  bool want_energy_;
  ForceWorkspace& ws_;
  BandSchedule single_;
  const BandSchedule* schedule_;
  bool use_runs_ = false;
  bool use_indexed_ = false;
  bool use_elements_ = false;                                   ///< the triangles' elements (layout.elements)
  bool use_damage_ = false;                                     ///< softening triangle springs in the indexed pass
  bool element_damage_ = false;                                 ///< softening triangle springs in the elements
  std::span<const double> damage_scale_, damage_scale_before_;  ///< theirs, in slot order
  bool split_ = false;
};

/// Overwrites f with the springs' and area terms' forces; returns the
/// elastic energy (J) when want_energy. Runs the model's band schedule on
/// the OpenMP threads; the result does not depend on their number. Breaks
/// are appended to rupture->breaks in spring order.
double compute_lattice_forces(const LatticeModel& model, std::span<const Vec2> u, std::span<Vec2> f,
                              RuptureState* rupture = nullptr, bool want_energy = false,
                              ForceWorkspace* workspace = nullptr, const ForceLayout* layout = nullptr);

/// The state an elastic energy reads: broken springs given by `broken`;
/// softening central springs' damage by their peaks; softening triangle
/// springs' by their tension scales (triangle_damage.hpp), the others then
/// ignored. Any may be empty.
struct EnergyState {
  std::span<const std::uint8_t> broken;
  std::span<const double> peak_elongation, tension_scale;
};

/// Adds to `sum` the elastic energy (J) of bands [first_band, end_band) of
/// the model's schedule (one band without one): per band its springs' and
/// its triangles' (area terms or couplings) running sums. The bands are the
/// lattice's, and a process of a run over MPI owns whole ones, so the exact
/// sum over the processes' is one process's.
void add_lattice_energy_terms(const LatticeModel& model, std::span<const Vec2> u, const EnergyState& state,
                              std::size_t first_band, std::size_t end_band, ExactSum& sum);

/// Elastic energy of springs and area terms, J (the state as EnergyState's):
/// every band's, added exactly (add_lattice_energy_terms).
double lattice_elastic_energy(const LatticeModel& model, std::span<const Vec2> u,
                              std::span<const std::uint8_t> broken = {}, std::span<const double> peak_elongation = {},
                              std::span<const double> tension_scale = {});

}  // namespace latdem
