#pragma once
// Cracks as the broken springs form them (docs/fracture.md, "Crack tracking").
//
// In the dual view of the lattice (its triangles as nodes) a broken spring is
// the dual edge between the two triangles it borders, or between a triangle
// and the outside on a free edge; a crack is a connected set of them: two
// broken springs belong to one crack when they are edges of one triangle.
// What a triangle holds follows from how many of its edges are broken:
// - one: a crack tip, the crack ends inside it;
// - two: the crack runs through it;
// - three: the crack branches there (or a fragment has come loose).
//
// The crack is drawn as the polyline through the midpoints of its broken
// springs: inside a triangle with two broken edges, the segment between their
// midpoints (half the third edge); inside one with three, the three segments
// from its centroid to their midpoints. Its length is the sum over its
// triangles. Midpoints, not the triangles' centroids, because a straight
// crack along a row of the hex lattice cuts the row's inclined springs, whose
// midpoints lie on the crack's line L/2 apart: it measures its true length,
// where the centroids (the dual honeycomb) zigzag 2/sqrt(3) longer. A tip's
// position is for the same reason the midpoint of its triangle's broken edge:
// the spring the crack last cut, on the crack's line, where the length ends.
//
// The tracker is a pure function of the lattice, the springs broken at the
// start and the breaks in time order, fed one at a time (a run, as its
// breaks come) or all at once (track_cracks, a post-processor). Each break
// costs O(1) amortised work and no allocation beyond the growth of its
// vectors (plus the crack speed's window, O(speed_window)).
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/fracture/tensile_rupture.hpp"
#include "latdem/lattice/hex_lattice.hpp"

namespace latdem {

using CrackId = std::uint32_t;
using TriangleId = std::uint32_t;
inline constexpr CrackId kNoCrack = 0xffffffffu;

/// The lattice arrays the tracker reads, of a HexLattice, a Triangulation or
/// anything with the same arrays (crack_lattice_of). They are read once, in
/// the constructor.
struct CrackLattice {
  std::span<const Vec2> position;                  ///< reference node positions, m
  std::span<const NodeId> spring_i;                ///< each spring's one end
  std::span<const NodeId> spring_j;                ///< and its other
  std::span<const std::uint8_t> spring_triangles;  ///< triangles bordering each spring: 1 on a free edge, 2 inside
  std::span<const NodeId> triangle_nodes;          ///< 3 per triangle
  std::span<const SpringId> triangle_springs;      ///< its 3 edges
};

template <class Lattice>
CrackLattice crack_lattice_of(const Lattice& lattice) {
  return {lattice.position,         lattice.spring_i,       lattice.spring_j,
          lattice.spring_triangles, lattice.triangle_nodes, lattice.triangle_springs};
}

struct CrackTrackerOptions {
  /// The crack speed at a break is the least-squares slope of the crack's
  /// grown length against time over its last speed_window breaks (this one
  /// included). A crack advances one spring at a time (L/2 along a row) and
  /// breaks fall on time steps, so break-to-break speeds jump between the
  /// step-quantised values around the true one (several springs breaking in
  /// one step give an infinite one); a fit over 16 breaks, 8 spacings of a
  /// row crack, brings that within 2 % at 2.5 steps per break, where
  /// break-to-break speeds are 17 % low to 25 % high. A window of breaks
  /// rather than of time needs no time scale of the run and spans the same
  /// crack advance at any speed. The grown length, not the length, so that
  /// the length a merge brings in is no speed; and the crack's, so that one
  /// growing at both ends runs at the sum of its two tips' speeds (an edge
  /// crack, one tip, at its tip's). At least 2.
  std::size_t speed_window = 16;
};

struct Crack {
  CrackId id = kNoCrack;            ///< in order of first break (cracks present at the start first)
  CrackId merged_into = kNoCrack;   ///< the crack it joined (kept frozen from then on), or kNoCrack
  bool initial = false;             ///< present at the start (started broken, a slit)
  double first_break_time = 0.0;    ///< s (0 for a crack present at the start)
  double last_break_time = 0.0;     ///< s
  std::uint32_t springs = 0;        ///< its broken springs
  std::uint32_t breaks = 0;         ///< of them, broken during the run
  std::uint32_t tips = 0;           ///< triangles of it with one broken edge
  std::uint32_t boundary_ends = 0;  ///< its sides that open to the outside (broken free edges)
  double length = 0.0;              ///< m, the midpoint polyline's (header)
  double grown_length = 0.0;        ///< m: what its own breaks added (a merge adds to length, not here)
  Vec2 extent_min{}, extent_max{};  ///< bounding box of its broken springs' midpoints, m
  /// m/s, the largest windowed speed at its breaks, or at those of the
  /// cracks it absorbed (0 until a window is full).
  double peak_speed = 0.0;

  [[nodiscard]] bool active() const { return merged_into == kNoCrack; }
};

struct CrackTip {
  TriangleId triangle = 0;  ///< the triangle the crack ends in
  SpringId spring = 0;      ///< its one broken edge
  Vec2 position{};          ///< that edge's midpoint, m
};

/// A crack's front at one of its breaks: where it advanced to, how long it is.
struct TipSample {
  CrackId crack = kNoCrack;
  double time = 0.0;          ///< s
  Vec2 position{};            ///< the broken spring's midpoint (the new tip's position, where it made one), m
  double length = 0.0;        ///< the crack's length after the break, m
  double grown_length = 0.0;  ///< Crack::grown_length after the break, m
  /// d(grown length)/dt over the window ending here, m/s; NaN until the
  /// window is full, or while all its breaks fall at one time.
  double speed = 0.0;
};

/// A break that completed a triangle (its third edge) inside one crack and
/// opened a new tip beyond it: the crack forks at that triangle.
struct BranchEvent {
  double time = 0.0;  ///< s
  CrackId crack = kNoCrack;
  TriangleId triangle = 0;  ///< the fork, the triangle with three broken edges
  Vec2 position{};          ///< its centroid, m
};

/// A break that joined two cracks; the merged crack keeps the lower id.
struct MergeEvent {
  double time = 0.0;  ///< s
  CrackId kept = kNoCrack;
  CrackId absorbed = kNoCrack;
  SpringId spring = 0;  ///< the spring whose break joined them
  Vec2 position{};      ///< its midpoint, m
};

class CrackTracker {
 public:
  /// Throws std::invalid_argument for arrays of inconsistent sizes, an id out
  /// of range, a spring whose spring_triangles disagrees with the triangles
  /// that list it, a speed_window below 2, or a spring listed twice.
  CrackTracker(const CrackLattice& lattice, std::span<const SpringId> initially_broken,
               CrackTrackerOptions options = {});

  /// One break, later than (or at the time of) the previous one. Throws
  /// std::invalid_argument for a spring out of range or already broken, or a
  /// time earlier than the last break's.
  void add(const SpringBreak& spring_break);
  void add(std::span<const SpringBreak> breaks);

  /// Every crack by id, merged ones included (frozen at their merge).
  [[nodiscard]] std::span<const Crack> cracks() const { return cracks_; }
  [[nodiscard]] const Crack& crack(CrackId id) const { return cracks_.at(id); }
  /// Cracks not merged into another.
  [[nodiscard]] std::size_t active_crack_count() const { return active_cracks_; }
  /// The crack a broken spring belongs to now (kNoCrack for an intact one).
  [[nodiscard]] CrackId crack_of(SpringId spring) const;
  /// The tips of an active crack, in no particular order (O(all tips)).
  [[nodiscard]] std::vector<CrackTip> tips(CrackId id) const;

  /// One sample per break, in break order, of all cracks.
  [[nodiscard]] std::span<const TipSample> samples() const { return samples_; }
  /// The samples of one crack (under its own id: not those of the cracks it absorbed).
  [[nodiscard]] std::vector<TipSample> tip_history(CrackId id) const;
  [[nodiscard]] std::span<const BranchEvent> branches() const { return branches_; }
  [[nodiscard]] std::span<const MergeEvent> merges() const { return merges_; }

  [[nodiscard]] bool broken(SpringId spring) const { return broken_.at(spring) != 0; }
  /// Broken edges of a triangle, 0 to 3.
  [[nodiscard]] int broken_edges(TriangleId triangle) const { return broken_edges_.at(triangle); }
  [[nodiscard]] Vec2 midpoint(SpringId spring) const { return midpoint_.at(spring); }
  [[nodiscard]] Vec2 centroid(TriangleId triangle) const { return centroid_.at(triangle); }

 private:
  static constexpr TriangleId kOutside = 0xffffffffu;

  [[nodiscard]] CrackId root(CrackId id) const;
  CrackId root_compressing(CrackId id);
  /// The crack's length inside a triangle, from which of its edges are broken.
  [[nodiscard]] double length_inside(TriangleId triangle) const;
  /// The crack of another broken edge of the triangle than `spring`, or kNoCrack.
  CrackId crack_beside(TriangleId triangle, SpringId spring);
  CrackId merge(CrackId a, CrackId b, const SpringBreak& spring_break);
  double windowed_speed(std::size_t sample) const;
  void start_broken(std::span<const SpringId> initially_broken);

  CrackTrackerOptions options_;
  std::vector<Vec2> midpoint_;              // per spring
  std::vector<TriangleId> side_;            // per spring: its 2 triangles, kOutside on a free side
  std::vector<Vec2> centroid_;              // per triangle
  std::vector<SpringId> triangle_springs_;  // 3 per triangle
  std::vector<std::uint8_t> broken_;        // per spring
  std::vector<std::uint8_t> broken_edges_;  // per triangle
  std::vector<CrackId> crack_of_spring_;    // the crack a spring joined when it broke (then follow parent_)
  std::vector<CrackId> parent_;             // union-find over crack ids, a root's parent itself: the lowest id
  std::vector<Crack> cracks_;
  std::vector<std::size_t> last_sample_;  // per crack, its latest sample, or kNoSample
  std::vector<TipSample> samples_;
  std::vector<std::size_t> previous_sample_;  // per sample, the same crack's one before, or kNoSample
  std::vector<BranchEvent> branches_;
  std::vector<MergeEvent> merges_;
  std::vector<TriangleId> tip_triangles_;  // every triangle with one broken edge
  std::vector<std::uint32_t> tip_slot_;    // per triangle, its place in tip_triangles_
  std::size_t active_cracks_ = 0;
  double last_time_ = 0.0;
};

/// The cracks of a whole run: the tracker fed the breaks in order.
CrackTracker track_cracks(const CrackLattice& lattice, std::span<const SpringBreak> breaks,
                          std::span<const SpringId> initially_broken, CrackTrackerOptions options = {});

}  // namespace latdem
