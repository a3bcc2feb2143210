#include "latdem/springs/spring_stiffness.hpp"

#include <cmath>

namespace latdem {
namespace {
const double kSqrt3 = std::sqrt(3.0);
}

double spring_stiffness_k1(const Material& m) {
  const auto [E, nu] = plane_stress_constants(m);
  return 4.0 * kSqrt3 * E * m.thickness / (9.0 * (1.0 - nu * nu));
}

double spring_stiffness_k2(const Material& m) {
  const auto [E, nu] = plane_stress_constants(m);
  return 4.0 * nu * E * m.thickness / (kSqrt3 * (1.0 - nu * nu));
}

NormalShearStiffness spring_stiffness_normal_shear(const Material& m) {
  const auto [E, nu] = plane_stress_constants(m);
  return {E * m.thickness / (kSqrt3 * (1.0 - nu)), E * (1.0 - 3.0 * nu) * m.thickness / (kSqrt3 * (1.0 - nu * nu))};
}

SpringAreaConstants spring_area_constants(const Material& m) {
  const auto [E, nu] = plane_stress_constants(m);
  return {2.0 * E * m.thickness / (kSqrt3 * (1.0 + nu)), E * m.thickness * (3.0 * nu - 1.0) / (2.0 * (1.0 - nu * nu))};
}

LatticeElasticConstants central_lattice_elastic_constants(double K, double thickness) {
  return {2.0 * K / (kSqrt3 * thickness), 1.0 / 3.0};
}

}  // namespace latdem
