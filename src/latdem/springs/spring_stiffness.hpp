#pragma once
// Spring constants of the lattice from E, nu and the thickness s, by energy
// equivalence with plane-stress elasticity (the paper's Section 3, docs/model.md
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

/// Central springs plus a term on each lattice triangle's area change, the
/// lattice that is right for any Poisson's ratio (docs/theory.md). With K/2
/// of each spring per bordering triangle and energy (1/2) C (A - A0)^2 / A0
/// per triangle, the lattice's energy per unit volume under a uniform strain
/// is mu eps:eps + (lambda/2) (tr eps)^2 with mu = sqrt(3) K / (4 s) and
/// lambda = mu + C / s. Matching the material's mu = E / (2 (1 + nu)) and
/// plane-stress lambda = E nu / (1 - nu^2):
///   K = 2 E s / (sqrt(3) (1 + nu)),   C = E s (3 nu - 1) / (2 (1 - nu^2)).
/// C < 0 for nu < 1/3; the lattice stays stable for every nu in (-1, 1/2)
/// because each triangle's energy is then exactly the linear triangle's,
/// which is positive definite (its 2D bulk modulus lambda + mu = E / (2 (1 - nu)) > 0).
struct SpringAreaConstants {
  double spring = 0.0;  ///< K, N/m
  double area = 0.0;    ///< C, N/m (energy (1/2) C (dA)^2 / A0)
};
SpringAreaConstants spring_area_constants(const Material& material);

/// The plane-stress modulus and Poisson's ratio of a central-force triangular
/// lattice with spring constant K: E_lattice = 2 K / (sqrt(3) s), nu = 1/3,
/// whatever the material (docs/model.md section 3).
struct LatticeElasticConstants {
  double youngs_modulus = 0.0;
  double poisson_ratio = 0.0;
};
LatticeElasticConstants central_lattice_elastic_constants(double spring_stiffness, double thickness);

}  // namespace latdem
