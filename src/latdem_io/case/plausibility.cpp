#include "latdem_io/case/plausibility.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "latdem_io/case/case_schema.hpp"

namespace latdem::io {
namespace {

/// Bounds of real solids, SI. Wide on purpose: a notice is for a value
/// orders of magnitude out (a slipped unit), not for an unusual material.
constexpr double kLeastModulus = 1e5;         // Pa: soft rubber and gels ~1e5-1e6
constexpr double kMostModulus = 2e12;         // Pa: diamond 1.2e12
constexpr double kLeastDensity = 50.0;        // kg/m^3: rigid foams ~30-100
constexpr double kMostDensity = 25000.0;      // kg/m^3: osmium 22 590
constexpr double kLeastStrength = 1e4;        // Pa: a weak soil's cohesion
constexpr double kLeastFractureEnergy = 0.5;  // J/m^2: cleavage of glass and silicon ~2-10
constexpr double kMostFractureEnergy = 1e6;   // J/m^2: tough steels ~1e5
constexpr double kMostLength = 100.0;         // m: a dam's cross-section
constexpr double kLeastLength = 1e-6;         // m: below a micrometre a lattice of springs is no continuum

std::string pa_words(double pa) {
  return fmt::format("{:.4g} Pa", pa);
}

}  // namespace

std::vector<std::string> plausibility_notices(const CaseSpec& spec) {
  std::vector<std::string> out;
  const Material& m = spec.material;
  const double E = m.youngs_modulus;
  if (E < kLeastModulus) {
    out.push_back(
        fmt::format("{} = {}, below any solid's ({:.0e} Pa for soft rubber; concrete 3e10 Pa, glass 7e10 "
                    "Pa): SI units are Pa, so 30 GPa is 30e9",
                    dotted_name(keys::youngs_modulus), pa_words(E), kLeastModulus));
  } else if (E > kMostModulus) {
    out.push_back(fmt::format("{} = {}, above any solid's (diamond 1.2e12 Pa): SI units are Pa",
                              dotted_name(keys::youngs_modulus), pa_words(E)));
  }
  if (m.density < kLeastDensity || m.density > kMostDensity) {
    out.push_back(
        fmt::format("{} = {:.4g} kg/m^3, outside the range of solids ({:.0f} for foams to {:.0f} for "
                    "osmium; concrete 2400): SI units are kg/m^3, so 2.4 g/cm^3 is 2400",
                    dotted_name(keys::density), m.density, kLeastDensity, kMostDensity));
  }
  const FractureSpec& f = spec.fracture;
  if (f.enabled) {
    // With fracture_energy alone, `strength` is the factor's distribution about 1, no stress.
    const bool strength_is_stress = !f.fracture_energy || f.softening != Softening::none;
    if (strength_is_stress) {
      const CaseKey& key = f.tensile ? keys::tensile_strength : keys::strength;
      const double s = f.strength.mean;
      if (s < kLeastStrength) {
        out.push_back(
            fmt::format("{} = {}, below any solid's ({:.0e} Pa; concrete's f_t is about 3e6 Pa): SI units "
                        "are Pa, so 3 MPa is 3e6",
                        dotted_name(key), pa_words(s), kLeastStrength));
      } else if (s > 0.1 * E) {
        out.push_back(
            fmt::format("{} = {}, above a tenth of E = {}: no solid is that strong (the ideal strength "
                        "is about E/10); is one of them in other units?",
                        dotted_name(key), pa_words(s), pa_words(E)));
      }
    }
    if (f.fracture_energy && (*f.fracture_energy < kLeastFractureEnergy || *f.fracture_energy > kMostFractureEnergy)) {
      out.push_back(fmt::format(
          "{} = {:.4g} J/m^2, outside the range of solids ({} for glass's cleavage to {:.0e} "
          "for tough steels; concrete about 100): SI units are J/m^2 = N/m, so 0.1 N/mm is 100",
          dotted_name(keys::fracture_energy), *f.fracture_energy, kLeastFractureEnergy, kMostFractureEnergy));
    }
  }
  const double extent = std::max(spec.length, spec.height);
  if (extent > kMostLength) {
    out.push_back(
        fmt::format("the specimen is {:.4g} m x {:.4g} m: lengths are in m, so a 400 mm plate is 0.4; "
                    "was the geometry typed in mm?",
                    spec.length, spec.height));
  } else if (extent > 0.0 && extent < kLeastLength) {
    out.push_back(fmt::format("the specimen is {:.4g} m x {:.4g} m, below a micrometre: lengths are in m", spec.length,
                              spec.height));
  }
  if (extent > 0.0 && spec.thickness > 20.0 * extent && spec.thickness > 1.0) {
    out.push_back(
        fmt::format("{} = {:.4g} m, {:.0f} times the specimen's extent {:.4g} m: lengths are in m; was it "
                    "typed in mm?",
                    dotted_name(keys::thickness), spec.thickness, spec.thickness / extent, extent));
  }
  return out;
}

RunTimeEstimate estimated_run_time(const CaseSpec& spec, const BuiltCase& built, int threads) {
  // Particle-steps a second on one core of the 2-core AMD EPYC VM the
  // benchmarks ran on (docs/performance.md), a little below what was
  // measured: the hex plate's fused step (the Section 4 plate: 3.2e8), the
  // irregular path of per-triangle springs (plate-elastic-random: 5.2e7,
  // brazilian-disc: 6.3e7; as triangle elements: plate-with-hole 1.1e8,
  // the 1e6 random plate 5.4-5.9e7, 5.0-5.3e7 where it can break, softening
  // about 1.2-1.5 times the brittle run where the damage localises, 3-7
  // times where all of a specimen softens), the FEM's element loop (the
  // plate: 7.3e7).
  double rate = 2.5e8;
  if (spec.solver == Solver::fem) {
    rate = 6.0e7;
  } else if (is_triangulated(spec)) {
    rate = spec.spring_model == SpringModel::triangle_springs ? 8.0e7 : 5.0e7;
  }
  const int used = built.counts.nodes >= 30000 ? std::max(1, threads) : 1;  // threads from 30 000 particles
  rate *= 1.0 + 0.8 * (used - 1);
  const double particle_steps = static_cast<double>(built.counts.nodes) * static_cast<double>(built.steps);
  return {particle_steps / rate, rate};
}

std::vector<std::string> run_time_notices(const RunTimeEstimate& estimate) {
  if (estimate.seconds <= 3600.0) return {};
  return {
      fmt::format("this run will take about {} ({:.3g} particle-steps a second); a coarser lattice, a shorter "
                  "time.end_time or [stop] (end once the specimen has failed) would shorten it",
                  duration_words(estimate.seconds), estimate.particle_steps_per_second)};
}

std::string duration_words(double seconds) {
  if (seconds < 120.0) return fmt::format("{:.2g} s", seconds);
  if (seconds < 2 * 3600.0) return fmt::format("{:.0f} min", seconds / 60.0);
  if (seconds < 3 * 86400.0) return fmt::format("{:.2g} h", seconds / 3600.0);
  return fmt::format("{:.2g} days", seconds / 86400.0);
}

}  // namespace latdem::io
