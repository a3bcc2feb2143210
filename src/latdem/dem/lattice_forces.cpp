#include "latdem/dem/lattice_forces.hpp"

#include "latdem/dem/area_forces.hpp"
#include "latdem/dem/spring_forces.hpp"

namespace latdem {

double compute_lattice_forces(const LatticeModel& m, std::span<const Vec2> u, std::span<Vec2> f, RuptureState* rupture,
                              bool want_energy) {
  double energy = want_energy ? compute_spring_forces_and_energy(m.springs, m.kinematics, u, f, rupture)
                              : (compute_spring_forces(m.springs, m.kinematics, u, f, rupture), 0.0);
  if (!m.area.empty()) {
    const std::span<const std::uint8_t> broken = rupture ? std::span<const std::uint8_t>(rupture->broken) : std::span<const std::uint8_t>();
    energy += add_area_forces(m.area, m.reference_position, m.kinematics, u, f, broken, want_energy);
  }
  return energy;
}

double lattice_elastic_energy(const LatticeModel& m, std::span<const Vec2> u, std::span<const std::uint8_t> broken) {
  double energy = elastic_energy(m.springs, m.kinematics, u, broken);
  if (!m.area.empty()) {
    std::vector<Vec2> scratch(u.size());
    energy += add_area_forces(m.area, m.reference_position, m.kinematics, u, scratch, broken, true);
  }
  return energy;
}

}  // namespace latdem
