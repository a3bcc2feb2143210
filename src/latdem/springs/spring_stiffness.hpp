#pragma once
// Spring constants of the lattice from E, nu and the thickness s, by energy
// equivalence with plane-stress elasticity (the paper's Section 3, SPEC.md
// section 3). All in N/m. Plane strain enters through plane_stress_constants().
#include "latdem/material/material.hpp"

namespace latdem {

/// Eq. 22: matches d_D11 = 3 sqrt(3) K / (4 s) to E/(1-nu^2).
/// K1 = 4 sqrt(3) E s / (9 (1 - nu^2)).
double spring_stiffness_k1(const Material& material);

/// Eq. 23: matches d_D12 = sqrt(3) K / (4 s) to nu E/(1-nu^2).
/// K2 = 4 nu E s / (sqrt(3) (1 - nu^2)); not positive for nu <= 0.
double spring_stiffness_k2(const Material& material);

/// Eq. 24 (Griffiths & Mustoe): normal and shear springs that reproduce E and
/// nu exactly for nu <= 1/3. K_n = E s / (sqrt(3)(1 - nu)),
/// K_s = E (1 - 3 nu) s / (sqrt(3)(1 - nu^2)); K_s < 0 (unstable) for nu > 1/3.
struct NormalShearStiffness {
  double normal = 0.0;
  double shear = 0.0;
};
NormalShearStiffness spring_stiffness_normal_shear(const Material& material);

/// The plane-stress modulus and Poisson's ratio of a central-force triangular
/// lattice with spring constant K: E_lattice = 2 K / (sqrt(3) s), nu = 1/3,
/// whatever the material (SPEC.md section 3).
struct LatticeElasticConstants {
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.0;
};
LatticeElasticConstants central_lattice_elastic_constants(double spring_stiffness, double thickness);

}  // namespace latdem
