#pragma once
// Softening triangle springs in the triangles' elements: each pass's
// ElementDamageState (triangle_elements.hpp) kept equal to the damage
// (triangle_damage.hpp). Gathered whole once (and after a restore), then
// after each update for the springs it changed alone: the damaged bits
// exact, each threshold at or below its present value.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/triangle_damage.hpp"
#include "latdem/dem/triangle_elements.hpp"

namespace latdem {

/// The states of a step's passes of breakable elements, and where each
/// spring's edges lie in them.
class ElementDamageStates {
 public:
  /// Brings `states` (one per pass) to the damage's present: whole where
  /// they were made for other passes or the damage changed more than its
  /// last update says, else its changes since.
  void sync(std::span<const TriangleElements> passes, const LatticeModel& model, const TriangleDamage& damage);
  [[nodiscard]] std::span<ElementDamageState> states() { return states_; }

 private:
  void set_lane(const TriangleElements& E, const LatticeModel& model, const TriangleDamage& damage, std::size_t lane,
                ElementDamageState& state) const;

  std::vector<ElementDamageState> states_;
  /// Per spring two (pass, lane) of its edges, lane = 3 x 8 block + 8 k + l; kNone where fewer.
  std::vector<std::uint32_t> pass_of_edge_, lane_of_edge_;
  /// Per spring what its lanes hold: 0 intact, 1 damaged, 2 broken, and
  /// the peak their thresholds are of (refreshed past kPeakGrowth times it).
  std::vector<std::uint8_t> marked_;
  std::vector<double> marked_peak_;
  static constexpr double kPeakGrowth = 1.01;
  const TriangleElements* first_pass_ = nullptr;  ///< the passes the map was made for
  std::uint64_t version_ = 0;                     ///< the damage's when last synced; 0 never
  static constexpr std::uint32_t kNone = 0xffffffffu;
};

}  // namespace latdem
