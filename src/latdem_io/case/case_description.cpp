#include "latdem_io/case/case_description.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "latdem/fracture/fracture_energy.hpp"
#include "latdem/material/wave_speeds.hpp"
#include "latdem_io/case/case_names.hpp"

namespace latdem::io {
namespace {

/// Least, median and largest of `values` (sorted in place).
struct Spread {
  double least = 0.0, median = 0.0, most = 0.0;
};
Spread spread(std::vector<double>& values) {
  std::sort(values.begin(), values.end());
  return {values.front(), values[values.size() / 2], values.back()};
}

std::string spread_text(const Spread& s, const char* unit, double scale = 1.0) {
  if (s.least == s.most) return fmt::format("{:.4g} {}", s.median * scale, unit);
  return fmt::format("{:.4g} {} (median; {:.4g} to {:.4g})", s.median * scale, unit, s.least * scale, s.most * scale);
}

}  // namespace

std::string material_text(const CaseSpec& spec) {
  const Material& m = spec.material;
  const ElasticWaveSpeeds c = elastic_wave_speeds(m);
  return fmt::format(
      "material    E = {:.4g} Pa, nu = {:.4g}, rho = {:.4g} kg/m^3, plane {}; wave speeds c_P = {:.5g}, c_S = {:.5g}, "
      "c_R = {:.5g} m/s\n",
      m.youngs_modulus, m.poisson_ratio, m.density, m.plane == PlaneModel::plane_stress ? "stress" : "strain", c.p, c.s,
      c.rayleigh);
}

std::string fracture_text(const CaseSpec& spec, const BuiltCase& built) {
  const SpringArrays& s = built.setup.model.springs;
  if (!spec.fracture.enabled || s.capacity.empty() || built.window) return {};
  const Triangulation& lat = built.lattice;
  const double modulus = plane_stress_constants(spec.material).youngs_modulus;  // E'
  const CrackCalibration calibration =
      spec.lattice_kind == LatticeKind::hex ? CrackCalibration::lattice_rows : CrackCalibration::isotropic;
  const std::vector<double> energy_per_unit =
      spring_break_energies(calibration, 1.0, spec.thickness, built.spacing, lat.position, lat.spring_i, lat.spring_j,
                            lat.triangle_nodes, lat.triangle_springs);
  std::vector<double> capacity, tensile, energy;
  for (std::size_t e = 0; e < s.size(); ++e) {
    const double R = s.capacity[e], K = s.stiffness_normal[e];
    if (!(R > 0.0) || !(K > 0.0)) continue;  // a weak zone of factor 0
    capacity.push_back(R);
    tensile.push_back(R * modulus / (K * s.rest_length[e]));
    energy.push_back(R * R / (2.0 * K * energy_per_unit[e]));
  }
  if (capacity.empty()) return "fracture    every spring has zero capacity\n";
  const std::string law_name = fmt::format("{} softening", case_name(kSofteningNames, spec.fracture.softening));
  const char* law = spec.fracture.softening != Softening::none ? law_name.c_str() : "brittle";
  std::string out = fmt::format("fracture    {} springs, capacities R = {}\n", law, spread_text(spread(capacity), "N"));
  out += fmt::format(
      "            they stand for a tensile strength f_t = {} (R E'/(K l): a spring along a "
      "uniaxial stress reaches R)\n",
      spread_text(spread(tensile), "MPa", 1e-6));
  if (spec.fracture.softening == Softening::none) {
    out += fmt::format(
        "            and a fracture energy G_F = {} (R^2/(2K) per crack area, {})\n",
        spread_text(spread(energy), "J/m^2"),
        calibration == CrackCalibration::lattice_rows ? "a crack along a row" : "straight cracks in the mean");
  } else {
    out +=
        "            (their fracture energy is what they dissipate softening: fracture.fracture_energy, or "
        "R/K + softening_length)\n";
  }
  return out;
}

}  // namespace latdem::io
