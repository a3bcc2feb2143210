#pragma once
// The force pass of an irregular lattice (a random one, any triangulation),
// where springs share no rest direction and the runs of spring_runs.hpp hold
// one spring each: every spring reads its two ends by index. Per band of the
// model's schedule (band_schedule.hpp) it measures each spring's elongation h
// and force direction once, eight springs at a time on the interleaved x, y
// (simd.hpp; u_i, u_j loaded by index, the rest geometry and K contiguous in
// slot order), into a scratch array; the edge couplings of triangle_springs
// (TriangleCouplingTerms) then add M_kl h_l to edge k's axial force from the
// stored h, without measuring the edges again; last, each spring's total
// axial force times its direction goes to its two ends, in slot order.
//
// The arithmetic, for any ISA and any thread count (tests:
// IndexedSprings.*): spring s has h and direction e as in spring_forces.cpp
// and the axial force N_s = K h (a broken spring: K h in compression, 0 in
// tension); then every band's inside triangles, then every boundary's
// crossing triangles, in triangle order within each, add to their edges
// (a triangle with a broken edge: nothing) N_0 += M_01 h_1 + M_20 h_2,
// N_1 += M_01 h_0 + M_12 h_2, N_2 += M_12 h_1 + M_20 h_0; then
// f_i += N e, f_j -= N e in the scatter order below. Every operation is one
// IEEE operation on one spring's values, so the vector versions of the
// loops (vector_versions.hpp) give the bits of the scalar ones.
//
// Slot order, band b: D_lo(b) | A(b) | D_hi(b) | C(b). C(b) are the springs
// from band b into b + 1; a triangle crosses boundary b when one of its
// edges is in C(b) (the others inside: its lowest node is in band b);
// D_hi(b) (D_lo(b)) are the springs inside band b that are edges of a
// triangle crossing boundary b (b - 1); A(b) the other springs inside band
// b; each group in spring id order (so sorted by node i). inside(b)
// measures D_lo(b), A(b) and D_hi(b), adds the couplings of band b's inside
// triangles, and scatters A(b). crossing(b) measures C(b), adds the
// couplings of boundary b's crossing triangles and scatters boundary b's
// region, the slots D_hi(b) C(b) D_lo(b + 1), contiguous. A node is touched
// by at most one boundary's region (band_schedule_by_connectivity), so every
// node gets its forces in an order fixed by the lattice: its band's A
// springs, then its region's, in slot order.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/dem/band_schedule.hpp"
#include "latdem/fracture/tensile_rupture.hpp"
#include "latdem/springs/spring_law_parameters.hpp"

namespace latdem {

struct SpringArrays;
struct TriangleCouplingTerms;
enum class Kinematics;

/// Per slot: the laws' parameters (SpringLawParameters: K; the capacity with
/// rupture, infinite where only a slit breaks springs: force_layout.cpp) and
/// the springs' geometry.
struct IndexedSprings : SpringLawParameters {
  Kinematics kinematics{};
  std::vector<NodeId> node_i, node_j;
  std::vector<double> rest;         ///< 2 per slot, x then y: n0 (small kinematics) or L n0 (finite), m
  std::vector<double> rest_length;  ///< L, m (finite kinematics only)
  std::vector<SpringId> spring_of_slot;
  // Per band b (band_begin has bands + 1 entries): the slot groups above.
  std::vector<std::size_t> band_begin;      ///< D_lo(b)
  std::vector<std::size_t> inside_begin;    ///< A(b)
  std::vector<std::size_t> deferred_begin;  ///< D_hi(b): boundary b's region starts here
  std::vector<std::size_t> crossing_begin;  ///< C(b)
  /// Where boundary b's region, slots [deferred_begin[b], inside_begin[b + 1]),
  /// lies in the crossing scratch (one after the other).
  std::vector<std::size_t> region_offset;
  std::size_t region_slots = 0;
  /// The most slots inside(b) measures: [band_begin[b], crossing_begin[b]).
  std::size_t max_inside_slots = 0;
  // The coupling triangles (empty without couplings), in pass order: band
  // b's inside ones [triangle_begin[b], triangle_crossing[b]), then boundary
  // b's crossing ones up to triangle_begin[b + 1]. Their edges as indices
  // into the scratch of their pass: slot - band_begin[b] (inside),
  // slot - deferred_begin[b] (crossing).
  std::vector<std::uint32_t> triangle_edges;  ///< 3 per triangle: edges 0, 1, 2
  std::vector<double> coupling;               ///< 3 per triangle: M_01, M_12, M_20, N/m
  std::vector<std::size_t> triangle_begin, triangle_crossing;
  // The scatter as rows over the nodes a pass touches (nodes in increasing
  // order): row r adds to node scatter_node[r], in order, the kScatterWidth
  // v2 of the pass's force scratch at 2 * scatter_entry[kScatterWidth r + w]
  // doubles: a spring's F (i end) or -F (j end), each node's in slot order
  // (the order of the spring-by-spring scatter, so the same sums), padded
  // with the scratch's -0.0 pair (x + -0.0 is x for every x). A node with
  // more entries takes several rows. Pass p's rows: [row_begin[p],
  // row_begin[p + 1]), p = 2 b for inside(b), 2 b + 1 for crossing(b).
  // Every row loads and adds the same number of v2: no branch depends on
  // how many springs a node has.
  std::vector<NodeId> scatter_node;
  std::vector<std::uint32_t> scatter_entry;
  std::vector<std::size_t> row_begin;

  [[nodiscard]] bool empty() const { return spring_of_slot.empty(); }
  [[nodiscard]] std::size_t slots() const { return spring_of_slot.size(); }
  [[nodiscard]] std::size_t bands() const { return band_begin.empty() ? 0 : band_begin.size() - 1; }
};

/// Mean springs per run below which the Simulation takes the indexed pass
/// instead of the run pass. Measured (force pass alone, one thread, 1e5
/// particles, both in one process): the run pass costs about 0.8 ns a
/// spring on the regular lattice (runs of 100 springs and more) and about
/// 15 ns a spring on the random one (runs of 1.0 spring, couplings
/// included), so about 0.8 ns + 14 ns / (springs per run); the indexed pass
/// about 9-11 ns a spring with the couplings, whatever the runs. They cross
/// near 1.5-2 springs a run.
inline constexpr double kIndexedBelowSpringsPerRun = 2.0;

/// Entries of one scatter row (IndexedSprings::scatter_node).
inline constexpr std::size_t kScatterWidth = 4;

/// The springs (and couplings, which may be empty) in slot order over the
/// bands of `schedule` (empty: one band). Throws std::logic_error where the
/// schedule's bands do not fit the springs or the triangles (a spring
/// beyond the next band, a crossing triangle with an edge outside its
/// boundary's region).
IndexedSprings build_indexed_springs(const SpringArrays& springs, const TriangleCouplingTerms& couplings,
                                     const BandSchedule& schedule, Kinematics kinematics);

/// Scratch of one measured slot range: h and axial force per slot, 2 per
/// slot (x, y) for the direction (finite kinematics), 4 for the force and
/// its negative (f_j += -F is f_j - F, bit for bit), and after the last
/// slot's force the pair -0.0, -0.0 that pads the scatter rows. Sized once;
/// the pass allocates nothing.
struct IndexedScratch {
  std::vector<double> h, axial, dir, force;
  void reserve(std::size_t slots);
};

/// Softening triangle springs as the indexed pass sees them
/// (dem/triangle_damage.hpp), per slot: the tension scales of this pass and
/// of the last step, and, written by the pass for the next damage update,
/// each edge's elongation h and its couplings' sum over its triangles of
/// sum_{l != k} M_kl g_l. The pass applies the scaled law and adds what a
/// change of the law dissipates (damaged_triangle_forces.hpp: the same
/// operations per spring and triangle, so the same bits).
struct IndexedDamage {
  std::span<const double> scale, scale_before;  ///< scale <= scale_before: damage never heals
  std::span<double> h, coupling;
  /// Scratch per slot: a, the tension scale where stretched (1 where not), and g = a h.
  std::span<double> factor, g;
  /// Scratch per slot: a damaged slot's (scale < 1) elongation one step
  /// back (elongation_before), found once a pass by its measure (or, over
  /// ranks, for a received region by indexed_elongations_before) for its
  /// triangles' dissipation.
  std::span<double> h0;
  /// Scratch per slot, beside h0: 1 where the slot's law changed since the
  /// last step (its tension factor then and now differ), else 0.
  std::span<std::uint8_t> changed;
  double dissipation = 0.0;  ///< J, added to by the pass
};

/// Rupture as the indexed pass sees it: capacities and state per slot; the
/// state per spring id (what the rest of latdem reads) is kept equal to it.
/// With `damage`, the springs soften instead and break in the damage update.
struct IndexedRupture {
  std::span<std::uint8_t> broken_slot;    ///< per slot, 0 or 1
  std::span<std::uint8_t> broken_spring;  ///< per spring id
  std::vector<SpringBreak>* breaks = nullptr;
  std::span<const Vec2> drift_velocity;  ///< see RuptureState
  double dt = 0.0;
  IndexedDamage* damage = nullptr;
};

/// The damaged slots' (scale < 1) of [k0, k1) elongations one step back
/// into damage.h0, from u and the rupture's drift (h: their elongations
/// now, at h[k - k0]; where no step was taken, h itself).
void indexed_elongations_before(const IndexedSprings& springs, std::span<const Vec2> u, IndexedRupture& rupture,
                                std::size_t k0, std::size_t k1, const double* h);

/// inside(b) above: `local` needs max_inside_slots, `regions` region_slots
/// (IndexedScratch::reserve).
/// Returns the energy of its springs and triangles when want_energy.
double add_indexed_inside(const IndexedSprings& springs, std::span<const Vec2> u, std::span<Vec2> f,
                          IndexedRupture* rupture, std::size_t band, IndexedScratch& local, IndexedScratch& regions,
                          bool want_energy);
/// crossing(b) above, after inside(b) and inside(b + 1).
double add_indexed_crossing(const IndexedSprings& springs, std::span<const Vec2> u, std::span<Vec2> f,
                            IndexedRupture* rupture, std::size_t boundary, IndexedScratch& regions, bool want_energy);

/// Where boundary b's region scratch (IndexedScratch of the crossing pass)
/// holds what the inside passes beside it measured: D_hi(b), from
/// inside(b), and D_lo(b + 1), from inside(b + 1); offset and slot count.
/// A run over processes sends these h to the neighbour that computes the
/// same crossing (step_domain.hpp).
struct RegionPart {
  std::size_t offset = 0, slots = 0;
};
inline RegionPart region_below(const IndexedSprings& s, std::size_t b) {
  return {s.region_offset[b], s.crossing_begin[b] - s.deferred_begin[b]};
}
inline RegionPart region_above(const IndexedSprings& s, std::size_t b) {
  return {s.region_offset[b] + (s.band_begin[b + 1] - s.deferred_begin[b]),
          s.inside_begin[b + 1] - s.band_begin[b + 1]};
}

/// The per-slot copy of the per-spring broken state.
void gather_indexed_slots(const IndexedSprings& springs, std::span<const std::uint8_t> per_spring,
                          std::vector<std::uint8_t>& per_slot);

}  // namespace latdem
