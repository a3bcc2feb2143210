#include "latdem/material/material.hpp"

namespace latdem {

PlaneStressConstants plane_stress_constants(const Material& m) {
  const double E = m.youngs_modulus;
  const double nu = m.poisson_ratio;
  if (m.plane == PlaneModel::plane_stress) return {E, nu};
  return {E / (1.0 - nu * nu), nu / (1.0 - nu)};
}

ElasticityMatrix2D elasticity_matrix(const Material& m) {
  const auto [E, nu] = plane_stress_constants(m);
  return {E / (1.0 - nu * nu), nu * E / (1.0 - nu * nu), E / (2.0 * (1.0 + nu))};
}

}  // namespace latdem
