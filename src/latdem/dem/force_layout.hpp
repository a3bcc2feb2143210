#pragma once
// How the force passes lay out a model's springs: what the step reads, not
// the physics, which stays in LatticeModel. The runs of the regular lattice
// (spring_runs.hpp), or the indexed slots of an irregular one
// (indexed_springs.hpp); neither, and the reference pass reads SpringArrays
// one spring at a time. Built once from a model whose capacities are set,
// and owned by whoever steps it (the Simulation).
#include <vector>

#include "latdem/dem/indexed_springs.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/spring_runs.hpp"
#include "latdem/dem/triangle_elements.hpp"

namespace latdem {

struct ForceLayout {
  SpringRuns runs;
  IndexedSprings indexed;
  /// triangle_springs, elastic, brittle or softening, triangle
  /// by triangle (triangle_elements.hpp): band b's triangles (all three
  /// corners in it) at 2 b, those across boundary b at 2 b + 1.
  std::vector<TriangleElements> elements;

  [[nodiscard]] bool empty() const { return runs.empty() && indexed.empty() && elements.empty(); }
};

/// The layout the step of `model` reads: the triangles' elements of
/// triangle_springs (each spring's K its triangles' shares; breakable
/// where `breakable` or `triangle_damage`, softening); else its runs, or
/// its indexed slots where runs would be short (indexed_pass_pays) or the
/// elements refuse softening triangle springs; none for softening central
/// springs, which the reference pass alone takes. With `breakable` and no capacities in the
/// model (springs broken at the start only), every slot gets an infinite
/// one, so that the pass with rupture runs.
ForceLayout build_force_layout(const LatticeModel& model, bool softening, bool breakable, bool triangle_damage = false);

/// Whether the indexed pass (indexed_springs.hpp) is faster than the run
/// pass for a model whose runs are `runs`: central springs without area terms
/// whose runs hold fewer than kIndexedBelowSpringsPerRun springs on average.
bool indexed_pass_pays(const LatticeModel& model, const SpringRuns& runs);

}  // namespace latdem
