#include "latdem/springs/spring_model.hpp"

#include <fmt/format.h>
#include <array>
#include <cmath>

#include "latdem/springs/spring_stiffness.hpp"

namespace latdem {
namespace {

constexpr SpringModelTerms kCentral{};
constexpr std::array kModels = {
    SpringModelInfo{"k1", SpringModel::k1, "single axial spring, K1 of Eq. 22 (matches d11; the paper's choice)",
                    kCentral},
    SpringModelInfo{"k2", SpringModel::k2, "single axial spring, K2 of Eq. 23 (matches d12)", kCentral},
    SpringModelInfo{"normal_shear",
                    SpringModel::normal_shear,
                    "normal + shear springs of Eq. 24 (Griffiths & Mustoe), nu <= 1/3",
                    {.shear = true}},
    SpringModelInfo{"central_area",
                    SpringModel::central_area,
                    "central springs + a triangle area term: E and nu of the material for any nu (docs/theory.md)",
                    {.area = true}},
    SpringModelInfo{"triangle_springs",
                    SpringModel::triangle_springs,
                    "the linear triangle in its edges' elongations: springs and edge couplings per triangle, E and nu "
                    "of the material for any nu on any triangulation (docs/theory.md)",
                    {.couplings = true}},
};

}  // namespace

std::span<const SpringModelInfo> spring_models() {
  return kModels;
}

std::optional<SpringModel> find_spring_model(std::string_view name) {
  for (const auto& m : kModels)
    if (m.name == name) return m.model;
  return std::nullopt;
}

SpringModelTerms spring_model_terms(SpringModel model) {
  for (const auto& m : kModels)
    if (m.model == model) return m.terms;
  return {};
}

std::string_view spring_model_name(SpringModel model) {
  for (const auto& m : kModels)
    if (m.model == model) return m.name;
  return "?";
}

std::optional<std::string> spring_model_refusal(SpringModel model, const Material& material) {
  const double nu = plane_stress_constants(material).poisson_ratio;
  const bool strain = material.plane == PlaneModel::plane_strain;
  switch (model) {
    case SpringModel::k1:
    case SpringModel::central_area:
    case SpringModel::triangle_springs:
      return std::nullopt;
    case SpringModel::k2:
      if (nu <= 0.0)
        return fmt::format(
            "springs.model = \"k2\" needs poisson_ratio > 0 (K2 = 4 nu E s / (sqrt(3)(1 - nu^2)) is not positive "
            "otherwise)");
      return std::nullopt;
    case SpringModel::normal_shear:
      if (nu > 1.0 / 3.0 + 1e-12) {
        return strain ? fmt::format(
                            "springs.model = \"normal_shear\" needs poisson_ratio <= 1/4 in plane strain "
                            "(nu/(1-nu) = {:.4g} > 1/3 makes the shear spring K_s negative and the lattice unstable)",
                            nu)
                      : fmt::format(
                            "springs.model = \"normal_shear\" needs poisson_ratio <= 1/3 "
                            "(nu = {:.4g} makes the shear spring K_s = E(1-3nu)s/(sqrt(3)(1-nu^2)) negative and the "
                            "lattice unstable)",
                            nu);
      }
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<LatticeMismatch> spring_model_mismatch(SpringModel model, const Material& material) {
  if (model != SpringModel::k1 && model != SpringModel::k2) return std::nullopt;
  if (spring_model_refusal(model, material)) return std::nullopt;
  const LatticeElasticConstants stress =
      central_lattice_elastic_constants(spring_constants(model, material).normal, material.thickness);
  LatticeMismatch lattice{stress.youngs_modulus, stress.poisson_ratio};
  if (material.plane == PlaneModel::plane_strain) {
    // Back from the plane-stress-equivalent constants: nu = nu'/(1 + nu'), E = E'(1 - nu^2).
    lattice.lattice_poisson_ratio = stress.poisson_ratio / (1.0 + stress.poisson_ratio);
    lattice.lattice_youngs_modulus =
        stress.youngs_modulus * (1.0 - lattice.lattice_poisson_ratio * lattice.lattice_poisson_ratio);
  }
  if (std::abs(lattice.lattice_poisson_ratio - material.poisson_ratio) <= kPoissonRatioMatchTolerance)
    return std::nullopt;
  return lattice;
}

SpringConstants spring_constants(SpringModel model, const Material& material) {
  switch (model) {
    case SpringModel::k1:
      return {spring_stiffness_k1(material), 0.0};
    case SpringModel::k2:
      return {spring_stiffness_k2(material), 0.0};
    case SpringModel::normal_shear: {
      const auto ns = spring_stiffness_normal_shear(material);
      return {ns.normal, ns.shear, 0.0};
    }
    case SpringModel::central_area: {
      const auto sa = spring_area_constants(material);
      return {sa.spring, 0.0, sa.area};
    }
    case SpringModel::triangle_springs:
      return {};
  }
  return {};
}

bool is_per_triangle(SpringModel model) {
  return model == SpringModel::triangle_springs;
}

}  // namespace latdem
