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
// vectors (plus the speed windows, O(speed_window)).
//
// Tips have identities that move. A break of spring s between triangles T
// and T' (or T and the outside):
// - T had one broken edge (a tip) and T' none: the tip advances from T to T'
//   (same id; it moves from the midpoint of T's old broken edge to s's, and
//   its travelled distance grows by that step, L/2 along a row);
// - T had one and T' is the outside, or had broken edges already: the tip
//   in T dies (boundary; merged, where the break joins two cracks; other,
//   where it runs into its own crack: a loop closes);
// - T and T' had none (or T' is the outside): a new crack, a tip born in
//   each triangle;
// - T had two (it has three now, a fork) and T' none: a branch, a tip born
//   in T' with a new id. The tip that left the fork triangle first, through
//   the arm that broke first, keeps its id.
// Each triangle with one broken edge holds exactly one live tip.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/fracture/tensile_rupture.hpp"
#include "latdem/lattice/triangulation.hpp"

namespace latdem {

using CrackId = std::uint32_t;
using TriangleId = std::uint32_t;
using TipId = std::uint32_t;
inline constexpr CrackId kNoCrack = 0xffffffffu;
inline constexpr TipId kNoTip = 0xffffffffu;

struct CrackTrackerOptions {
  /// A tip's speed is the least-squares slope of its travelled distance
  /// against time over the last speed_window points of its history (its
  /// birth, then one per advance; the newest included). A tip advances one
  /// spring at a time (L/2 along a row) and breaks fall on time steps, so
  /// advance-to-advance speeds jump between the step-quantised values around
  /// the true one (two advances in one step give an infinite one); a fit
  /// over 16 points, 7.5 spacings of a row crack, brings that within 2 % at
  /// 2.5 steps per advance, where advance-to-advance speeds are 17 % low to
  /// 25 % high. A window of advances rather than of time needs no time scale
  /// of the run and spans the same advance at any speed (a tip present at
  /// the start is born at time 0: windows that reach back to a rest read the
  /// mean speed over it, low). The same fit over a crack's last
  /// speed_window breaks, to its grown length, gives its growth rate
  /// (Crack::peak_growth_rate). At least 2.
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
  std::uint32_t tips = 0;           ///< its live tips: triangles of it with one broken edge
  std::uint32_t boundary_ends = 0;  ///< its sides that open to the outside (broken free edges)
  double length = 0.0;              ///< m, the midpoint polyline's (header)
  double grown_length = 0.0;        ///< m: what its own breaks added (a merge adds to length, not here)
  Vec2 extent_min{}, extent_max{};  ///< bounding box of its broken springs' midpoints, m
  /// m/s, the largest windowed tip speed of its tips, and of those of the
  /// cracks it absorbed (TipTrack::peak_speed; 0 until a window is full):
  /// the one to compare with the Rayleigh speed.
  double peak_speed = 0.0;
  /// m/s, the largest windowed d(grown_length)/dt over its breaks (and those
  /// of the cracks it absorbed): the sum over its growing tips' speeds (twice
  /// the tip speed for a crack growing at both ends), not a tip's speed.
  double peak_growth_rate = 0.0;

  [[nodiscard]] bool active() const { return merged_into == kNoCrack; }
};

struct CrackTip {
  TriangleId triangle = 0;  ///< the triangle the crack ends in
  SpringId spring = 0;      ///< its one broken edge
  Vec2 position{};          ///< that edge's midpoint, m
};

/// Why a tip stopped being one: its triangle got a second broken edge and
/// the crack did not go on into the triangle beyond.
enum class TipDeath : std::uint8_t {
  alive,     ///< not dead
  boundary,  ///< the break was a free edge: the crack reached the outside
  merged,    ///< the break joined its crack to another (MergeEvent)
  other,     ///< it ran into its own crack (a loop closed, a fragment came loose)
};

/// A point of a tip's history: at its birth, then at each advance.
struct TipPoint {
  double time = 0.0;       ///< s
  Vec2 position{};         ///< the tip's position after the advance, m
  double travelled = 0.0;  ///< m, its distance travelled so far
};

/// One tip from its birth to its death.
struct TipTrack {
  TipId id = kNoTip;                 ///< in order of birth (those present at the start first)
  CrackId crack = kNoCrack;          ///< the crack it was born on (CrackTracker::crack_of_tip: the one now)
  TipId branched_from = kNoTip;      ///< born at a fork: the tip that passed the fork triangle last, if any
  bool initial = false;              ///< present at the start (an end of an initially broken crack)
  TipDeath death = TipDeath::alive;  ///< why it died
  double birth_time = 0.0;           ///< s (0 for one present at the start)
  double death_time = 0.0;           ///< s, once dead
  Vec2 birth_position{};             ///< m, the midpoint of the spring it was born on
  Vec2 position{};                   ///< m, the midpoint of its triangle's broken edge (its last one once dead)
  TriangleId triangle = 0;           ///< the triangle it is in (was in, once dead)
  SpringId spring = 0;               ///< that triangle's broken edge when it was last there
  std::uint32_t advances = 0;        ///< triangles it moved on by
  double travelled = 0.0;            ///< m, the polyline through the midpoints it passed (L/2 an advance along a row)
  double speed = 0.0;                ///< m/s, the windowed speed at its last advance (NaN until the window is full)
  double peak_speed = 0.0;           ///< m/s, the largest windowed speed (0 until the window is full)

  [[nodiscard]] bool alive() const { return death == TipDeath::alive; }
};

/// A crack's front at one of its breaks: where it advanced to, how long it is.
struct TipSample {
  CrackId crack = kNoCrack;
  double time = 0.0;          ///< s
  Vec2 position{};            ///< the broken spring's midpoint (the tip's position, where it advanced or made one), m
  double length = 0.0;        ///< the crack's length after the break, m
  double grown_length = 0.0;  ///< Crack::grown_length after the break, m
  /// The tip the break advanced, or created (the first of two on a new crack
  /// away from the boundary); kNoTip for a break that only killed tips or
  /// completed a triangle.
  TipId tip = kNoTip;
  /// The tip's windowed speed after the break, m/s (TipTrack::speed); NaN
  /// until its window is full, while all its window falls at one time, or
  /// with no tip.
  double speed = 0.0;
};

/// A break that completed a triangle (its third edge) inside one crack and
/// opened a new tip beyond it: the crack forks at that triangle.
struct BranchEvent {
  double time = 0.0;  ///< s
  CrackId crack = kNoCrack;
  TriangleId triangle = 0;  ///< the fork, the triangle with three broken edges
  Vec2 position{};          ///< its centroid, m
  TipId tip = kNoTip;       ///< the tip born beyond it
  TipId from = kNoTip;      ///< the tip that passed the fork last (and goes on along the first arm), or kNoTip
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
  CrackTracker(const Triangulation& lattice, std::span<const SpringId> initially_broken,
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

  /// Every tip by id, dead ones included.
  [[nodiscard]] std::span<const TipTrack> tip_tracks() const { return tip_tracks_; }
  [[nodiscard]] const TipTrack& tip_track(TipId id) const { return tip_tracks_.at(id); }
  /// A tip's history, its birth first, then one point per advance.
  [[nodiscard]] std::vector<TipPoint> tip_track_history(TipId id) const;
  /// The crack a tip is on now (its crack or the one that absorbed it).
  [[nodiscard]] CrackId crack_of_tip(TipId id) const { return root(tip_tracks_.at(id).crack); }
  /// The live tip in a triangle (one with one broken edge), or kNoTip.
  [[nodiscard]] TipId tip_in(TriangleId triangle) const { return tip_in_.at(triangle); }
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
  /// A new crack of one spring (its first), present at the start or born at `time`.
  CrackId new_crack(SpringId first, bool initial, double time);
  double growth_rate(std::size_t sample) const;
  double tip_speed(TipId tip) const;
  void start_broken(std::span<const SpringId> initially_broken);
  TipId birth(TriangleId triangle, SpringId spring, CrackId crack, double time, bool initial);
  void advance(TipId tip, TriangleId to, SpringId spring, double time);
  void kill(TriangleId triangle, TipDeath why, double time);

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
  std::vector<TipId> tip_in_;              // per triangle, its live tip, or kNoTip
  std::vector<TipId> passed_by_;           // per triangle, the tip that last advanced out of it, or kNoTip
  std::vector<TipTrack> tip_tracks_;
  std::vector<TipPoint> tip_points_;         // all tips' histories, interleaved in break order
  std::vector<std::size_t> previous_point_;  // per point, the same tip's one before, or kNoSample
  std::vector<std::size_t> last_point_;      // per tip, its latest point
  std::size_t active_cracks_ = 0;
  double last_time_ = 0.0;
};

/// The cracks of a whole run: the tracker fed the breaks in order.
CrackTracker track_cracks(const Triangulation& lattice, std::span<const SpringBreak> breaks,
                          std::span<const SpringId> initially_broken, CrackTrackerOptions options = {});

}  // namespace latdem
