#pragma once
// The triangle_springs law triangle by triangle (issue 28's element pass:
// docs/performance.md, "A triangle-element pass, measured" and "The element
// pass in the step"). A triangle's energy in its edges' elongations h_k is
//   E_T = 1/2 (k_0 h_0^2 + k_1 h_1^2 + k_2 h_2^2) + M_01 h_0 h_1 + M_12 h_1 h_2 + M_20 h_2 h_0,
// k_k its share of edge k's spring (TriangleCouplingTerms::edge_stiffness;
// the spring's K is the sum of its triangles' shares), so each edge's axial
// force within it is N_k = dE_T/dh_k and the lattice's energy and forces are
// the springs-and-couplings pass's, summed in another order: equal to
// round-off, not to the bit.
//
// Small kinematics: h_k = d_k . (u_second - u_first) along the edge's rest
// direction d_k, signed so that edge 0 runs from corner A to B, edge 1 from
// B to C and edge 2 from C to A (d_k = +-n0 of its spring, which makes h_k
// the spring's own elongation to the bit). Corner forces:
//   f_A = N_0 d_0 - N_2 d_2,  f_B = N_1 d_1 - N_0 d_0,  f_C = N_2 d_2 - N_1 d_1.
// Finite kinematics: h_k = |r_k + u_second - u_first| - L_k, r_k = +-L n0
// the signed rest vector, and the forces along the edges' current unit
// directions in place of d_k (each edge's h and direction its spring's,
// signed, to the bit: the indexed pass's operations; a square root and a
// division an edge a triangle, so twice a spring's).
// One vector kernel computes eight triangles at a time from their corners'
// u (gathered), with no per-spring pass before it: each edge is measured
// in both its triangles. Each particle then adds its corners' forces in a
// fixed order (rows of kScatterWidth, as the indexed pass's scatter), so
// the result is the same on every ISA and independent of how the work is
// split. The step's pass for triangle_springs
// (ForceLayout::elements, per band and boundary), each particle getting its
// band's triangles' corners, then its boundary's.
//
// Brittle rupture (ElementRupture), the indexed pass's law per edge: an
// edge's spring breaks when its tension K h reaches its capacity R, K the
// whole spring's; a broken edge keeps its share's compression,
// k_k h_k - k_k max(h_k, 0), and a triangle with a broken edge loses its
// couplings. Both triangles of a spring measure the same h, so each decides
// the same break in the same step with nothing shared between them: each
// edge of each triangle keeps its own state (ElementBreakState), and one of
// the spring's edges (in the lowest pass, band b's at 2 b before boundary
// b's at 2 b + 1, then in kernel order) records the break. The kernel
// tests h >= h_f, h_f a float at or below h_R, the least elongation at
// which the double K h reaches R (break_onset), and only the few edges that
// pass take the law's own test K h >= R: the law's decision, with 4 bytes
// an edge streamed instead of K and R.
//
// Softening (ElementDamage, dem/triangle_damage.hpp's law): in a block
// with a damaged edge (scale s != 1), the triangles with one take their
// edges' tension factors a_k, N_k = a_k (k_k g_k + sum_l M_kl g_l), g = a h,
// their energy in g, and what the change of their factors since the last
// step takes out of velocity Verlet's balance (their share of
// damaged_triangle_forces.hpp's dissipation, from the corners' u - dt v);
// the intact triangles keep the elastic kernel's bits. The damage update needs only the springs whose damage can
// change: each edge tests its own part of the spring's twice-released
// energy, q = k h^2 + h (sum_{l != k} M_kl g_l) / s (h N in an intact
// triangle), against its share of the spring's threshold (shares that sum
// to at most the threshold, so that a spring whose two parts reach it has
// an edge that reaches its share), and names its spring where it does.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// Triangles a block: the kernel's vector width.
inline constexpr std::size_t kTriangleBlock = 8;
/// Blocks the kernel computes before the particles they complete add their
/// corners: 512 triangles.
inline constexpr std::size_t kElementChunk = 64;

struct TriangleElements {
  std::size_t triangles = 0;
  // Per block of kTriangleBlock triangles, lane by lane (the last block
  // padded with triangles of zero stiffness at particle 0, which no
  // scatter row reads):
  std::vector<NodeId> corner;     ///< 3 x 8 a block: A, B, C
  std::vector<double> direction;  ///< 6 x 8: d_0 x, d_0 y, d_1 x, d_1 y, d_2 x, d_2 y (finite: r = L d)
  std::vector<double> stiffness;  ///< 6 x 8: k_0, k_1, k_2, M_01, M_12, M_20, N/m
  Kinematics kinematics = Kinematics::small;
  std::vector<double> rest_length;  ///< finite kinematics: 3 x 8, L_0, L_1, L_2, m (the padding's 1)
  // The triangles in the kernel's order: by lowest corner, ties in the
  // model's order, so that each particle's corners come from a few rows of
  // the lattice's triangles. The corner scratch is a ring of ring_blocks
  // blocks (block b at b mod ring_blocks), a few rows' worth, in cache:
  // after each chunk of kElementChunk blocks, the particles whose last
  // corner it computed add theirs (rows [row_chunk[k], row_chunk[k + 1])
  // after chunk k), before the ring overwrites their first. Each
  // particle's corners: rows of kScatterWidth entries (v2 indices into the
  // ring, padded with its -0.0 pair), in that order.
  std::size_t ring_blocks = 0;
  std::vector<NodeId> row_node;
  std::vector<std::uint32_t> row_entry;
  std::vector<std::size_t> row_chunk;
  // Where springs can break (build_triangle_elements with `breakable`),
  // per block, read only as the state is gathered and a spring breaks:
  std::vector<SpringId> spring;         ///< 3 x 8: edge k's spring (the padding's kNoElementSpring)
  std::vector<std::uint32_t> recorder;  ///< bit 8 k + l where lane l's edge k records its spring's break
  std::vector<std::uint32_t> triangle;  ///< 8 a block: the model's id of each lane's triangle (the padding's ~0)

  [[nodiscard]] bool breakable() const { return spring.size() == 3 * kTriangleBlock * blocks(); }
  [[nodiscard]] std::size_t blocks() const { return (triangles + kTriangleBlock - 1) / kTriangleBlock; }
  [[nodiscard]] std::size_t chunks() const { return (blocks() + kElementChunk - 1) / kElementChunk; }
  /// Doubles of the corner scratch: 3 corners x 2 a triangle slot of the ring, and the pad pair.
  [[nodiscard]] std::size_t scratch_size() const { return 6 * kTriangleBlock * ring_blocks + 2; }
};

/// The padding's spring in TriangleElements::spring.
inline constexpr SpringId kNoElementSpring = ~SpringId{0};

/// What rupture changes of a set of elements, per block: a float at or just
/// below each edge's break onset h_R (break_onset, float_below; +inf once
/// broken, so that it breaks once), 3 x 8, and the broken edges, bit 8 k + l
/// for lane l's edge k. The padding's onsets are +inf. Kept by whoever steps
/// the elements.
struct ElementBreakState {
  std::vector<float> onset;
  std::vector<std::uint32_t> broken;
};

/// The least double h with K h (rounded) >= R, for K > 0 (-inf where every
/// h reaches R, +inf where none does): h >= break_onset(K, R) exactly when
/// K h >= R, for every double h but NaN.
double break_onset(double stiffness, double capacity);

/// The largest float <= h.
float float_below(double h);
/// Each spring's break_onset from its K and its capacity, as float_below,
/// one per spring (the force pass's capacities, RuptureState::capacity;
/// none: infinite, only a slit breaks springs).
std::vector<float> spring_break_onsets(const SpringArrays& springs, std::span<const double> capacity);
/// The state of `elements` from the springs' flags (1 broken) and onsets
/// (spring_break_onsets).
void gather_element_breaks(const TriangleElements& elements, std::span<const float> onset,
                           std::span<const std::uint8_t> broken, ElementBreakState& state);

/// Brittle rupture in a pass of the elements: its state, and where a
/// recording edge's break goes (SpringBreak: K h and the energy the spring
/// held, as the indexed pass records it; the spring's flag set to 1), with
/// the drift velocity that led to u (empty: none) and dt for that energy.
struct ElementRupture {
  ElementBreakState* state = nullptr;
  const SpringArrays* springs = nullptr;
  std::span<const double> capacity;  ///< per spring (none: infinite)
  std::span<std::uint8_t> broken_spring;
  std::vector<SpringBreak>* breaks = nullptr;
  std::span<const Vec2> drift_velocity;
  double dt = 0.0;
};

/// What softening changes of a set of elements, per block: each edge's
/// share of its spring's release threshold (J, a float at or below it; +inf
/// where the spring is broken, and for the padding), 3 x 8, and the
/// damaged edges (scale != 1, which damage never undoes), bit 8 k + l. Kept
/// by whoever steps the elements, from the damage (dem/element_damage.hpp).
struct ElementDamageState {
  std::vector<float> threshold;
  std::vector<std::uint32_t> damaged;
};

/// Softening in a pass of the elements: its state, the springs' scales of
/// this pass's forces and of the last step's (per spring), the drift
/// velocity that led to u (empty: none, no dissipation) and dt; where the
/// edges that reach their thresholds name their springs (in kernel order,
/// a spring up to twice), and the dissipation, J, which the pass adds to.
struct ElementDamage {
  ElementDamageState* state = nullptr;
  std::span<const double> scale, scale_before;
  std::span<const Vec2> drift_velocity;
  double dt = 0.0;
  std::vector<SpringId>* candidates = nullptr;
  double dissipation = 0.0;
};

/// Why a model's forces cannot be its triangles' elements, or none: no
/// couplings or another law, or a spring whose K is not
/// its triangles' shares summed in triangle order (a spring stiffened apart
/// from its triangles).
std::optional<std::string> triangle_elements_refusal(const LatticeModel& model);
/// The elements of a triangle_springs model, in its kinematics. Throws
/// std::invalid_argument for a model triangle_elements_refusal refuses.
TriangleElements build_triangle_elements(const LatticeModel& model);
/// Those of the model's coupling triangles `triangles` (ids, in the model's
/// order) alone, for a model triangle_elements_refusal takes: the scatter
/// rows reach the particles they touch. With `breakable`, each edge's
/// spring, and no edge records a break until mark_break_recorders has
/// chosen which do.
TriangleElements build_triangle_elements(const LatticeModel& model, std::span<const std::uint32_t> triangles,
                                         bool breakable = false);
/// Of breakable elements taken in this order (the passes of a step in
/// their order), each spring's first edge records its breaks.
void mark_break_recorders(std::span<TriangleElements> passes, std::size_t springs);

/// f = the elements' forces at u (every particle's entry overwritten);
/// returns their energy (J) when want_energy. `corner` is scratch of
/// elements.scratch_size() doubles (sized here once; nothing else allocated).
double compute_triangle_element_forces(const TriangleElements& elements, std::span<const Vec2> u, std::span<Vec2> f,
                                       std::vector<double>& corner, bool want_energy);
/// The same added to f: each touched particle's f plus its corners' forces,
/// in their fixed order (f of the others unchanged).
/// With `rupture` (elements built breakable), brittle rupture as above.
double add_triangle_element_forces(const TriangleElements& elements, std::span<const Vec2> u, std::span<Vec2> f,
                                   std::vector<double>& corner, bool want_energy, ElementRupture* rupture = nullptr);
/// The same with softening (elements built breakable).
double add_triangle_element_forces(const TriangleElements& elements, std::span<const Vec2> u, std::span<Vec2> f,
                                   std::vector<double>& corner, bool want_energy, ElementDamage& damage);

}  // namespace latdem
