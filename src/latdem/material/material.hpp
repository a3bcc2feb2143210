#pragma once
// Isotropic linear-elastic material of a plate of thickness s.
namespace latdem {

enum class PlaneModel { plane_stress, plane_strain };

struct Material {
  double youngs_modulus = 0.0;  ///< E, Pa
  double poisson_ratio = 0.0;   ///< nu, admissible range (-1, 0.5)
  double density = 0.0;         ///< rho, kg/m^3
  double thickness = 0.0;       ///< s, m
  PlaneModel plane = PlaneModel::plane_stress;
};

/// The constants that enter the paper's plane-stress formulas. Plane stress
/// passes E and nu through; plane strain maps E -> E/(1-nu^2) and
/// nu -> nu/(1-nu) (docs/model.md section 3), so every stiffness formula is written
/// once, for plane stress.
struct PlaneStressConstants {
  double youngs_modulus = 0.0;  ///< Pa
  double poisson_ratio = 0.0;
};
PlaneStressConstants plane_stress_constants(const Material& material);

/// In-plane elasticity matrix D_C (Eq. 7) entries of the plane-stress-equivalent material, Pa.
struct ElasticityMatrix2D {
  double d11 = 0.0;  ///< = d22
  double d12 = 0.0;
  double d33 = 0.0;  ///< shear modulus
};
ElasticityMatrix2D elasticity_matrix(const Material& material);

}  // namespace latdem
