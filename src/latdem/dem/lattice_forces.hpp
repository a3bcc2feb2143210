#pragma once
// All internal forces of a lattice model: the spring pass (with rupture)
// followed by the triangle area terms, which see the springs' new state.
#include <span>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// Per-band scratch the threaded pass reuses from step to step (no
/// allocation in the step loop once it has grown).
struct ForceWorkspace {
  std::vector<double> energy;                     ///< per band (phase A), then per boundary (phase B)
  std::vector<std::vector<SpringBreak>> breaks;   ///< likewise
  /// The broken state in run order (model.runs), kept equal to rupture->broken
  /// by the pass itself; whoever changes rupture->broken otherwise (a restore)
  /// sets broken_slot_current = false.
  std::vector<std::uint8_t> broken_slot;
  bool broken_slot_current = false;
  std::vector<double> capacity_slot;  ///< rupture->capacity in run order, when the model has none
};

/// Overwrites f with the springs' and area terms' forces; returns the
/// elastic energy (J) when want_energy. Runs the model's band schedule on
/// the OpenMP threads; the result does not depend on their number. Breaks
/// are appended to rupture->breaks in spring order.
double compute_lattice_forces(const LatticeModel& model, std::span<const Vec2> u, std::span<Vec2> f,
                              RuptureState* rupture = nullptr, bool want_energy = false,
                              ForceWorkspace* workspace = nullptr);

/// Elastic energy of springs and area terms, J.
double lattice_elastic_energy(const LatticeModel& model, std::span<const Vec2> u,
                              std::span<const std::uint8_t> broken = {});

}  // namespace latdem
