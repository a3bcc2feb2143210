#include "latdem_io/run/calibration.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/linear_statics.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem/fracture/softening_curve.hpp"
#include "latdem/material/wave_speeds.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {
namespace {

constexpr double kWidthSpacings = 20.0, kHeightSpacings = 40.0;
constexpr double kStrainRate = 0.5;  ///< 1/s: the pull's velocity over the bar's height
constexpr double kDamping = 3000.0;  ///< 1/s: quasi-static, as cases/direct-tension.toml

/// TOML text of a table of the resolved case, under its heading.
std::string table_text(const toml::table& resolved, const char* name) {
  const toml::table* t = resolved[name].as_table();
  if (t == nullptr) return "";
  std::ostringstream out;
  out << "[" << name << "]\n" << *t << "\n";
  return out.str();
}

struct Specimen {
  std::string head;  ///< [plate], [lattice], [material], [springs] and [fracture]
  double width = 0.0, height = 0.0, spacing = 0.0;
};

Specimen specimen_of(const CaseSpec& spec, const BuiltCase& built) {
  if (!uses_lattice_springs(spec.solver))
    throw CaseError(spec.source.string(), "solver", "calibrate takes the DEM's lattices");
  if (spec.lattice_kind == LatticeKind::mesh)
    throw CaseError(spec.source.string(), "lattice.kind",
                    "calibrate takes hex and random lattices (a mesh lattice's bar would need a domain of its own)");
  Specimen s;
  s.spacing = built.spacing;
  s.width = kWidthSpacings * s.spacing;
  s.height = kHeightSpacings * s.spacing;
  const toml::table resolved = toml::parse(resolved_case_toml(spec, built));
  std::string lattice = fmt::format("[lattice]\nkind = \"{}\"\nspacing = {}\n",
                                    case_name(kLatticeKindNames, spec.lattice_kind), s.spacing);
  if (spec.lattice_kind == LatticeKind::random) lattice += fmt::format("seed = {}\n", spec.lattice_seed);
  if (spec.lattice_kind == LatticeKind::hex)
    lattice += fmt::format("boundary = \"{}\"\n", case_name(kBoundaryNames, spec.boundary));
  s.head = fmt::format("[plate]\nlength = {}\nheight = {}\nthickness = {}\n", s.width, s.height, spec.thickness) +
           lattice + table_text(resolved, "material") + table_text(resolved, "springs") +
           table_text(resolved, "fracture");
  return s;
}

/// The bar between rollers, the top pulled at kStrainRate, with `defects` (TOML).
BuiltCase pulled_bar(const Specimen& s, const std::string& defects, double end_time) {
  const std::string text =
      s.head + fmt::format("[time]\ndt = \"auto\"\nend_time = {}\ndamping = {}\n", end_time, kDamping) + defects +
      "[[walls]]\nname = \"bottom\"\nnodes = \"bottom\"\nux = \"free\"\nuy = \"fixed\"\n"
      "[[walls]]\nname = \"top\"\nnodes = \"top\"\nux = \"free\"\n" +
      fmt::format("uy = {{ velocity = {}, end_displacement = 1.0 }}\n", kStrainRate * s.height);
  return build_case(parse_case(text, "calibration bar"));
}

/// E and nu of the bar stretched statically, in the material's plane model.
std::pair<double, double> elasticity(const Specimen& s, const Material& material) {
  BuiltCase b = build_case(parse_case(s.head + "[time]\ndt = \"auto\"\nsteps = 1\n", "calibration bar"));
  const LatticeModel& m = b.setup.model;
  const NodeSet &bottom = b.node_sets.at("bottom"), &top = b.node_sets.at("top");
  const NodeSet &left = b.node_sets.at("left"), &right = b.node_sets.at("right");
  const auto extent = [&](const NodeSet& set, int axis) {
    double sum = 0.0;
    for (NodeId n : set) sum += axis == 0 ? m.reference_position[n].x : m.reference_position[n].y;
    return sum / static_cast<double>(set.size());
  };
  const double H = extent(top, 1) - extent(bottom, 1), W = extent(right, 0) - extent(left, 0);
  const double stretch = 1e-4 * H;  // linear: any stretch gives the same constants
  std::vector<PrescribedComponent> fixed;
  for (NodeId n : bottom) fixed.push_back({n, 1, 0.0});
  for (NodeId n : top) fixed.push_back({n, 1, stretch});
  fixed.push_back({bottom.front(), 0, 0.0});
  LatticeModel small = m;
  small.kinematics = Kinematics::small;
  const std::vector<Vec2> external(small.node_count());
  const std::vector<Vec2> u = solve_linear_static(small, fixed, external);
  std::vector<Vec2> f(u.size());
  compute_lattice_forces(small, u, f);
  double pull = 0.0;
  for (NodeId n : top) pull -= f[n].y;
  const auto mean_u = [&](const NodeSet& set) {
    double sum = 0.0;
    for (NodeId n : set) sum += u[n].x;
    return sum / static_cast<double>(set.size());
  };
  const double strain_y = stretch / H, strain_x = (mean_u(right) - mean_u(left)) / W;
  double E = pull / (W * material.thickness) / strain_y, nu = -strain_x / strain_y;
  if (material.plane == PlaneModel::plane_strain) {
    // The bar measures E' = E / (1 - nu^2) and nu' = nu / (1 - nu).
    nu = nu / (1.0 + nu);
    E = E * (1.0 - nu * nu);
  }
  return {E, nu};
}

/// Pulls `b` until its pull falls below `drop` of its peak (or to its end);
/// returns the peak stress (Pa), the fracture account (J) and whether it fell.
/// What falls is the pull's mean over blocks of two P-wave crossings of
/// the bar (`wave_time`, s), once the wall has moved `opening` (m) past the
/// peak: a piece a crack has cut free rings about zero pull, so one step's
/// pull crosses zero long before the crack is through (that stopped the
/// bilinear curve's straight crack at 0.78 of its G_F), and the damping
/// drags the piece the wall carries (c m v, 0.3 % of the peak here), so the
/// mean never reaches zero.
struct Pulled {
  double peak = 0.0, fracture = 0.0;
  bool fell = false;
};
Pulled pull(BuiltCase& b, const Specimen& s, double thickness, double drop, double wave_time, double opening) {
  Simulation sim(std::move(b.setup));
  const std::size_t top = 1;
  const auto block = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(wave_time / sim.dt())));
  const double velocity = kStrainRate * s.height;
  double peak = 0.0, peak_time = 0.0, block_sum = 0.0;
  for (std::int64_t n = 1; n <= b.steps; ++n) {
    sim.step();
    const double stress = -sim.wall_reaction(top).y / (s.width * thickness);
    if (stress > peak) {
      peak = stress;
      peak_time = sim.time();
    }
    block_sum += stress;
    if (n % block != 0) continue;
    const double mean = block_sum / static_cast<double>(block);
    block_sum = 0.0;
    if (peak > 0.0 && mean < drop * peak && sim.broken_count() > 0 && (sim.time() - peak_time) * velocity >= opening)
      return {peak, sim.energy_accounts().fracture_energy, true};
  }
  return {peak, sim.energy_accounts().fracture_energy, false};
}

/// How far a crack of the case's law opens before it carries nothing, m:
/// its critical opening w_c = G_F / (f_t Phi) (Phi the curve's area
/// fraction, softening_curve.hpp) or the softening length; 0 for brittle
/// springs, or where the strength is not a tensile strength.
double critical_opening(const FractureSpec& f) {
  if (f.softening == Softening::none) return 0.0;
  if (f.softening_length) return *f.softening_length;
  if (!f.fracture_energy || !f.tensile || !(f.strength.mean > 0.0)) return 0.0;
  const SofteningCurveKind curve = f.softening == Softening::bilinear      ? SofteningCurveKind::bilinear
                                   : f.softening == Softening::exponential ? SofteningCurveKind::exponential
                                                                           : SofteningCurveKind::linear;
  return *f.fracture_energy / (f.strength.mean * softening_area_fraction(curve));
}

}  // namespace

CalibrationResult calibrate_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  const auto start = std::chrono::steady_clock::now();
  const CaseSpec spec = load_case(file, overrides);
  const BuiltCase built = build_case(spec);
  const Specimen s = specimen_of(spec, built);
  CalibrationResult r;
  r.lattice =
      fmt::format("{} lattice, L = {:.4g} m, springs.model = \"{}\"", case_name(kLatticeKindNames, spec.lattice_kind),
                  s.spacing, spring_model_name(spec.spring_model));
  r.width = s.width;
  r.height = s.height;
  r.spacing = s.spacing;
  r.given_youngs_modulus = spec.material.youngs_modulus;
  r.given_poisson_ratio = spec.material.poisson_ratio;
  std::tie(r.youngs_modulus, r.poisson_ratio) = elasticity(s, spec.material);
  r.fracture = spec.fracture.enabled;
  if (r.fracture) {
    const FractureSpec& f = spec.fracture;
    if (f.tensile) r.given_tensile_strength = f.strength.mean;
    r.given_fracture_energy = f.fracture_energy;
    // Long enough for any curve to open to its end several times over (a
    // strain of 2 %); the runs stop once the bar has come apart.
    const double end_time = 0.02 / kStrainRate;
    BuiltCase bar = pulled_bar(s, "", end_time);
    // Two P-wave crossings of the bar: the pull's averaging block.
    const double wave_time = 2.0 * s.height / elastic_wave_speeds(spec.material).p;
    r.tensile_strength = pull(bar, s, spec.thickness, 0.5, wave_time, 0.0).peak;
    // The crack's line: on the hex lattice between two rows (its inclined
    // springs weak, the rows' strong), on a random one the bar's middle.
    double centre = 0.5 * s.height, half = 0.75 * s.spacing;
    if (spec.lattice_kind == LatticeKind::hex) {
      const double row = 0.5 * std::sqrt(3.0) * s.spacing;
      centre = (std::floor(0.5 * s.height / row) + 0.5) * row;
      half = 0.4 * row;
    }
    const double lo = centre - half, hi = centre + half;
    const std::string band = fmt::format(
        "[[defects]]\nkind = \"weak_zone\"\nfactor = 100.0\nbox = {{ min = [-1.0, -1.0], max = [1.0, {}] }}\n"
        "[[defects]]\nkind = \"weak_zone\"\nfactor = 100.0\nbox = {{ min = [-1.0, {}], max = [1.0, 1.0] }}\n",
        lo, hi);
    BuiltCase cracked = pulled_bar(s, band, end_time);
    // Apart: the mean pull below 2 % of the peak, three critical openings past it.
    const Pulled apart = pull(cracked, s, spec.thickness, 0.02, wave_time, 3.0 * critical_opening(f));
    r.fracture_energy = apart.fracture / (s.width * spec.thickness);
    r.separated = apart.fell;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string calibration_text(const CalibrationResult& r) {
  const auto row = [](const char* name, std::optional<double> given, double achieved, const char* how) {
    const std::string g = given ? fmt::format("{:.4g}", *given) : "—";
    const std::string ratio = given && *given != 0.0 ? fmt::format("{:.4f}", achieved / *given) : "";
    return fmt::format("{:<14}{:>12}{:>14}{:>9}   {}\n", name, g, fmt::format("{:.4g}", achieved), ratio, how);
  };
  std::string out = fmt::format("calibration on a {:.4g} x {:.4g} m bar between rollers, {}\n{:<14}{:>12}{:>14}{:>9}\n",
                                r.width, r.height, r.lattice, "", "given", "achieved", "ratio");
  out += row("E (Pa)", r.given_youngs_modulus, r.youngs_modulus, "static stretch: stress over strain");
  out += row("nu", r.given_poisson_ratio, r.poisson_ratio, "static stretch: lateral over axial strain");
  if (r.fracture) {
    out += row("f_t (Pa)", r.given_tensile_strength, r.tensile_strength, "direct tension: peak stress");
    out += row("G_F (J/m^2)", r.given_fracture_energy, r.fracture_energy,
               r.separated ? "a straight crack: fracture account per area"
                           : "a straight crack: fracture account per area (did not come apart: a lower bound)");
  }
  out += fmt::format("{:<14}{:.1f} s\n", "time", r.seconds);
  return out;
}

}  // namespace latdem::io
