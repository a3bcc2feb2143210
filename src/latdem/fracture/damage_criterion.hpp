#pragma once
// When a softening triangle spring (dem/triangle_damage.hpp) starts to
// soften (docs/fracture.md, "Softening triangle springs"), and the settings
// of that law (LatticeModel::triangle_damage).
//
// Its damage is driven by its equivalent elongation eta = sqrt(2 Y / K),
// Y = h (M g)_k / (2 s) the energy its damage releases per unit of damage
// (the edge's force with its couplings, times its elongation, over two):
// on a spring alone eta = h. Past its onset the damage follows eta along the
// spring's softening curve (softening_curve.hpp) from h_p = R / K, which
// makes it take exactly its share e of G_F, whatever path it takes. What
// lets it start:
// - energy: nothing more: eta reaching h_p is the onset;
// - rankine: the largest principal stress sigma_1 of the triangles it
//   borders (their mean, the spring intact and its neighbours as damaged as
//   they are) reaching its strength f_t; then the springs the opening crack
//   stretches (eta past h_p) soften, those along it do not. With a cap,
//   also Mohr-Coulomb's m sigma_1 - sigma_2 >= f_c, m = (1 + sin phi) /
//   (1 - sin phi): a crushed region splits along the load as concrete does.
// A stress criterion alone would let lateral compression lower the strength
// of a strain criterion (the Brazilian disc's f_t / (1 + 3 nu), and more on
// the edge-force one): the stress is what Rankine's criterion names.
#include <cmath>

#include "latdem/core/portable_trig.hpp"
#include "latdem/dem/triangle_stress.hpp"
#include "latdem/fracture/softening_curve.hpp"
#include "latdem/material/material.hpp"

namespace latdem {

enum class DamageCriterion { energy, rankine };

/// The damaged triangle law of a model: its curve, its criterion, and the
/// elasticity the Rankine stress is measured with.
struct TriangleDamageLaw {
  SofteningCurveKind curve = SofteningCurveKind::linear;
  DamageCriterion criterion = DamageCriterion::rankine;
  ElasticityMatrix2D elasticity;  ///< of the plane-stress-equivalent material, Pa
  /// E' (Pa): the uniaxial modulus that turns spring e's capacity R into
  /// its strength f_t,e = R E' / (K l) (the tensile_strength calibration).
  double modulus = 0.0;
  /// The cap: f_c (Pa, 0: none) of the material whose f_t is
  /// tensile_strength (Pa), scaled per spring as its f_t,e is, and m.
  double compressive_strength = 0.0;
  double tensile_strength = 0.0;
  double friction_slope = 1.0;
  double thickness = 0.0;  ///< s, m
};

/// The plane stress of a strain (eps_xx, eps_yy, gamma_xy) by the law's elasticity, Pa.
inline TriangleStress stress_of_strain(const TriangleDamageLaw& law, const double (&strain)[3]) {
  const ElasticityMatrix2D& d = law.elasticity;
  return {d.d11 * strain[0] + d.d12 * strain[1], d.d12 * strain[0] + d.d11 * strain[1], d.d33 * strain[2]};
}

/// A spring's strength f_t,e = R E' / (K l) (R its capacity, K its
/// stiffness, l its rest length), and the cap f_c in the same proportion to
/// the material's (0: none), Pa.
struct SpringStrengths {
  double tensile = 0.0, compressive = 0.0;
};
inline SpringStrengths spring_strengths(const TriangleDamageLaw& law, double capacity, double stiffness,
                                        double rest_length) {
  const double tensile = capacity * law.modulus / (stiffness * rest_length);
  return {tensile, law.compressive_strength > 0.0 ? law.compressive_strength * (tensile / law.tensile_strength) : 0.0};
}

/// The principal stresses of a plane stress state, sigma_1 >= sigma_2, Pa.
struct PrincipalStresses {
  double first = 0.0, second = 0.0;
};
inline PrincipalStresses principal_stresses(const TriangleStress& s) {
  const double mean = 0.5 * (s.xx + s.yy);
  const double half_difference = 0.5 * (s.xx - s.yy);
  const double radius = std::sqrt(half_difference * half_difference + s.xy * s.xy);
  return {mean + radius, mean - radius};
}

/// Rankine's criterion with an optional Mohr-Coulomb cap: sigma_1 >= f_t, or
/// m sigma_1 - sigma_2 >= f_c where f_c > 0 (m the friction slope).
inline bool rankine_mohr_coulomb_reached(const TriangleStress& s, double tensile_strength, double compressive_strength,
                                         double friction_slope) {
  const PrincipalStresses p = principal_stresses(s);
  if (p.first >= tensile_strength) return true;
  return compressive_strength > 0.0 && friction_slope * p.first - p.second >= compressive_strength;
}

/// m = (1 + sin phi) / (1 - sin phi) for a friction angle phi in degrees, [0, 90).
inline double friction_slope(double friction_angle_degrees) {
  const double s = cos_sin_of_degrees(friction_angle_degrees).s;
  return (1.0 + s) / (1.0 - s);
}

}  // namespace latdem
