#include "latdem/dem/force_layout.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace latdem {

bool indexed_pass_pays(const LatticeModel& m, const SpringRuns& runs) {
  if (runs.empty() || !m.terms().indexed_pass()) return false;
  return static_cast<double>(runs.slots()) < kIndexedBelowSpringsPerRun * static_cast<double>(runs.runs.size());
}

namespace {

/// The model's coupling triangles by the band of their corners: inside band
/// b at 2 b, across boundary b (corners in b and b + 1) at 2 b + 1.
std::vector<TriangleElements> band_triangle_elements(const LatticeModel& m, bool breakable) {
  const std::vector<NodeId> node_begin =
      m.schedule.empty() ? std::vector<NodeId>{0, static_cast<NodeId>(m.node_count())} : m.schedule.node_begin;
  const std::size_t bands = node_begin.size() - 1;
  const auto band_of = [&](NodeId n) {
    return static_cast<std::size_t>(std::upper_bound(node_begin.begin(), node_begin.end(), n) - node_begin.begin()) - 1;
  };
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  std::vector<std::vector<std::uint32_t>> sets(2 * bands);
  for (std::size_t t = 0; t < c.size(); ++t) {
    NodeId lo = s.node_i[c.springs[3 * t]], hi = lo;
    for (std::size_t k = 0; k < 3; ++k)
      for (const NodeId n : {s.node_i[c.springs[3 * t + k]], s.node_j[c.springs[3 * t + k]]}) {
        lo = std::min(lo, n);
        hi = std::max(hi, n);
      }
    const std::size_t b = band_of(lo), top = band_of(hi);
    if (top > b + 1) throw std::logic_error("a triangle spans more than two bands");
    sets[2 * b + (top == b ? 0 : 1)].push_back(static_cast<std::uint32_t>(t));
  }
  std::vector<TriangleElements> elements;
  elements.reserve(sets.size());
  for (const auto& set : sets) elements.push_back(build_triangle_elements(m, set, breakable));
  // Pass 2 b (band b's) runs before 2 b + 1 (boundary b's), so a spring's
  // recording edge is in the lowest pass that holds it: over processes a
  // process holds every edge of the springs in the passes it owns, which
  // makes every process choose the same one there (sweep_bands).
  if (breakable) mark_break_recorders(elements, s.size());
  return elements;
}

}  // namespace

ForceLayout build_force_layout(const LatticeModel& m, bool softening, bool breakable, bool triangle_damage) {
  ForceLayout layout;
  if (m.springs.size() == 0 || softening) return layout;
  if (!triangle_elements_refusal(m)) {
    layout.elements = band_triangle_elements(m, breakable || triangle_damage);
    return layout;
  }
  layout.runs = build_spring_runs(m.springs, m.schedule);
  // Softening triangle springs whose elements are refused have the indexed pass on any lattice.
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
