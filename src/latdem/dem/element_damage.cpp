#include "latdem/dem/element_damage.hpp"

#include <limits>
#include <stdexcept>

namespace latdem {

void ElementDamageStates::set_lane(const TriangleElements& E, const LatticeModel& m, const TriangleDamage& damage,
                                   std::size_t lane, ElementDamageState& state) const {
  constexpr std::size_t kBlockLanes = 3 * kTriangleBlock;
  const SpringId e = E.spring[lane];
  const std::size_t b = lane / kBlockLanes, in_block = lane % kBlockLanes;
  const std::size_t slot =
      3 * std::size_t{E.triangle[kTriangleBlock * b + in_block % kTriangleBlock]} + in_block / kTriangleBlock;
  state.threshold[lane] = damage.element_threshold(m, slot);
  if (damage.scale()[e] != 1.0) state.damaged[b] |= std::uint32_t{1} << in_block;
}

void ElementDamageStates::sync(std::span<const TriangleElements> passes, const LatticeModel& m,
                               const TriangleDamage& damage) {
  const std::size_t springs = m.springs.size();
  const bool same_passes = states_.size() == passes.size() && !passes.empty() && first_pass_ == passes.data() &&
                           pass_of_edge_.size() == 2 * springs;
  if (same_passes && version_ == damage.version()) return;  // a second pass at the same damage
  if (same_passes && version_ != 0 && damage.changes_cover(version_)) {
    // The springs the last update changed, and those adopted from other
    // processes: where they went from intact to damaged or to broken, and
    // where their peak grew by 1 % since their thresholds were set (a
    // threshold a little low names its spring a little more often, never
    // less: the update of a softening spring, every step, need not set it).
    const auto refresh = [&](SpringId e) {
      const double scale = damage.scale()[e], peak = damage.peak()[e];
      const std::uint8_t now = scale == 0.0 ? 2 : scale != 1.0 ? 1 : 0;
      if (now == marked_[e] && peak <= kPeakGrowth * marked_peak_[e]) return;
      marked_[e] = now;
      marked_peak_[e] = peak;
      for (std::size_t side = 0; side < 2; ++side) {
        const std::uint32_t p = pass_of_edge_[2 * e + side];
        if (p != kNone) set_lane(passes[p], m, damage, lane_of_edge_[2 * e + side], states_[p]);
      }
    };
    for (const auto& change : damage.changes()) refresh(change.first);
    for (const SpringId e : damage.adopted()) refresh(e);
    version_ = damage.version();
    return;
  }
  states_.resize(passes.size());
  marked_.resize(springs);
  marked_peak_.resize(springs);
  for (std::size_t e = 0; e < springs; ++e) {
    const double scale = damage.scale()[e];
    marked_[e] = scale == 0.0 ? 2 : scale != 1.0 ? 1 : 0;
    marked_peak_[e] = damage.peak()[e];
  }
  pass_of_edge_.assign(2 * springs, kNone);
  lane_of_edge_.assign(2 * springs, kNone);
  for (std::size_t p = 0; p < passes.size(); ++p) {
    const TriangleElements& E = passes[p];
    if (!E.breakable() || E.triangle.size() != kTriangleBlock * E.blocks())
      throw std::invalid_argument("softening elements: built unbreakable");
    ElementDamageState& state = states_[p];
    state.threshold.assign(3 * kTriangleBlock * E.blocks(), std::numeric_limits<float>::infinity());
    state.damaged.assign(E.blocks(), 0);
    for (std::size_t lane = 0; lane < E.spring.size(); ++lane) {
      const SpringId e = E.spring[lane];
      if (e == kNoElementSpring) continue;
      set_lane(E, m, damage, lane, state);
      const std::size_t side = pass_of_edge_[2 * e] == kNone ? 0 : 1;
      if (pass_of_edge_[2 * e + side] != kNone) throw std::logic_error("softening elements: a spring of three edges");
      pass_of_edge_[2 * e + side] = static_cast<std::uint32_t>(p);
      lane_of_edge_[2 * e + side] = static_cast<std::uint32_t>(lane);
    }
  }
  first_pass_ = passes.data();
  version_ = damage.version();
}

}  // namespace latdem
