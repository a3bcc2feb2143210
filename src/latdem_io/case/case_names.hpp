#pragma once
// The case file's words for the engine's enums, each spelt once: the loader
// reads them, the resolved case, summary.json and the CLI write them, from
// these tables (spring models have theirs in springs/spring_model.hpp).
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/spring_strength.hpp"
#include "latdem/material/material.hpp"
#include "latdem_io/case/case_spec.hpp"

namespace latdem::io {

template <class Enum>
struct CaseName {
  Enum value;
  const char* name;
};

inline constexpr CaseName<Solver> kSolverNames[] = {
    {Solver::dem, "dem"}, {Solver::fem, "fem"}, {Solver::statics, "static"}};
inline constexpr CaseName<Kinematics> kKinematicsNames[] = {{Kinematics::small, "small"},
                                                            {Kinematics::finite, "finite"}};
inline constexpr CaseName<PlaneModel> kPlaneNames[] = {{PlaneModel::plane_stress, "stress"},
                                                       {PlaneModel::plane_strain, "strain"}};
inline constexpr CaseName<BoundaryTreatment> kBoundaryNames[] = {{BoundaryTreatment::paper, "paper"},
                                                                 {BoundaryTreatment::consistent, "consistent"}};
inline constexpr CaseName<StrengthDistribution> kDistributionNames[] = {
    {StrengthDistribution::homogeneous, "homogeneous"},
    {StrengthDistribution::gaussian, "gaussian"},
    {StrengthDistribution::weibull, "weibull"}};
inline constexpr CaseName<Softening> kSofteningNames[] = {{Softening::none, "none"},
                                                          {Softening::linear, "linear"},
                                                          {Softening::bilinear, "bilinear"},
                                                          {Softening::exponential, "exponential"}};
inline constexpr CaseName<RuptureCriterion> kCriterionNames[] = {
    {RuptureCriterion::spring, "spring"}, {RuptureCriterion::energy, "energy"}, {RuptureCriterion::rankine, "rankine"}};
inline constexpr CaseName<LatticeKind> kLatticeKindNames[] = {
    {LatticeKind::hex, "hex"}, {LatticeKind::random, "random"}, {LatticeKind::mesh, "mesh"}};

/// The case file's word for a value ("?" for one missing from its table).
template <class Enum, std::size_t N>
const char* case_name(const CaseName<Enum> (&table)[N], Enum value) {
  for (const auto& entry : table)
    if (entry.value == value) return entry.name;
  return "?";
}

/// Every word of a table, in order: the allowed values of a key.
template <class Enum, std::size_t N>
std::vector<std::string> case_names(const CaseName<Enum> (&table)[N]) {
  std::vector<std::string> names;
  for (const auto& entry : table) names.emplace_back(entry.name);
  return names;
}

/// The value of a word that the table holds (the loader has checked it).
template <class Enum, std::size_t N>
Enum case_value(const CaseName<Enum> (&table)[N], std::string_view name) {
  for (const auto& entry : table)
    if (name == entry.name) return entry.value;
  return table[0].value;
}

}  // namespace latdem::io
