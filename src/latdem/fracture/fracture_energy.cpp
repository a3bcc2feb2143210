#include "latdem/fracture/fracture_energy.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace latdem {
namespace {

void require_positive(double value, const char* what) {
  if (!(std::isfinite(value) && value > 0.0))
    throw std::invalid_argument(fmt::format("{} must be finite and > 0, got {}", what, value));
}

}  // namespace

std::vector<double> spring_break_energies(CrackCalibration calibration, double fracture_energy, double thickness,
                                          double spacing, std::span<const Vec2> position,
                                          std::span<const NodeId> spring_i, std::span<const NodeId> spring_j,
                                          std::span<const NodeId> triangle_nodes,
                                          std::span<const SpringId> triangle_springs) {
  require_positive(fracture_energy, "the fracture energy");
  require_positive(thickness, "the thickness");
  const std::size_t springs = spring_i.size();
  if (calibration == CrackCalibration::lattice_rows) {
    require_positive(spacing, "the lattice spacing");
    return std::vector<double>(springs, 0.5 * fracture_energy * thickness * spacing);
  }
  // (pi/4) G_F s d_e.
  constexpr double kQuarterPi = 0.785398163397448309616;
  std::vector<double> energy = dual_edge_lengths(position, spring_i, spring_j, triangle_nodes, triangle_springs);
  for (double& e : energy) e *= kQuarterPi * fracture_energy * thickness;
  return energy;
}

std::vector<double> dual_edge_lengths(std::span<const Vec2> position, std::span<const NodeId> spring_i,
                                      std::span<const NodeId> spring_j, std::span<const NodeId> triangle_nodes,
                                      std::span<const SpringId> triangle_springs) {
  const std::size_t springs = spring_i.size();
  // a_e: a third of each bordering triangle's area.
  std::vector<double> share(springs, 0.0);
  for (std::size_t t = 0; 3 * t + 2 < triangle_nodes.size(); ++t) {
    const Vec2 p0 = position[triangle_nodes[3 * t]], p1 = position[triangle_nodes[3 * t + 1]],
               p2 = position[triangle_nodes[3 * t + 2]];
    const double third = std::abs(0.5 * cross(p1 - p0, p2 - p0)) / 3.0;
    for (int k = 0; k < 3; ++k) share[triangle_springs[3 * t + k]] += third;
  }
  std::vector<double> dual(springs);
  for (std::size_t e = 0; e < springs; ++e) {
    if (share[e] == 0.0) throw std::invalid_argument(fmt::format("spring {} borders no triangle", e));
    dual[e] = 2.0 * share[e] / norm(position[spring_j[e]] - position[spring_i[e]]);
  }
  return dual;
}

double capacity_for_break_energy(double stiffness, double energy) {
  return std::sqrt(2.0 * stiffness * energy);
}

}  // namespace latdem
