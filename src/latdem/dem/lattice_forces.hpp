#pragma once
// All internal forces of a lattice model: the spring pass (with rupture)
// followed by the triangle area terms, which see the springs' new state.
#include <span>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// Overwrites f with the springs' and area terms' forces; returns the
/// elastic energy (J) when want_energy.
double compute_lattice_forces(const LatticeModel& model, std::span<const Vec2> u, std::span<Vec2> f,
                              RuptureState* rupture = nullptr, bool want_energy = false);

/// Elastic energy of springs and area terms, J.
double lattice_elastic_energy(const LatticeModel& model, std::span<const Vec2> u,
                              std::span<const std::uint8_t> broken = {});

}  // namespace latdem
