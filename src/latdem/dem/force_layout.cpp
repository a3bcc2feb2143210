#include "latdem/dem/force_layout.hpp"

#include <limits>

namespace latdem {

bool indexed_pass_pays(const LatticeModel& m, const SpringRuns& runs) {
  if (runs.empty() || !m.terms().indexed_pass()) return false;
  return static_cast<double>(runs.slots()) < kIndexedBelowSpringsPerRun * static_cast<double>(runs.runs.size());
}

ForceLayout build_force_layout(const LatticeModel& m, bool softening, bool breakable, bool triangle_damage) {
  ForceLayout layout;
  if (m.springs.size() == 0 || softening) return layout;
  layout.runs = build_spring_runs(m.springs, m.schedule);
  // Softening triangle springs have the indexed pass on any lattice.
  if (triangle_damage || indexed_pass_pays(m, layout.runs)) {
    // An irregular lattice: runs of about one spring; the indexed pass instead.
    layout.indexed = build_indexed_springs(m.springs, m.couplings, m.schedule, m.kinematics);
    layout.runs = {};
    if (layout.indexed.capacity.empty() && breakable)
      layout.indexed.capacity.assign(layout.indexed.slots(), std::numeric_limits<double>::infinity());
  } else if (layout.runs.capacity.empty() && breakable) {
    layout.runs.capacity.assign(layout.runs.slots(), std::numeric_limits<double>::infinity());
  }
  return layout;
}

}  // namespace latdem
