#include "latdem_io/setup/case_setup.hpp"

#include <fmt/format.h>
#include <sys/resource.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "latdem/dem/model_window.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/dem/static_equilibrium.hpp"
#include "latdem/dem/top_frequency.hpp"
#include "latdem/dem/triangle_damage.hpp"
#include "latdem/fracture/fracture_energy.hpp"
#include "latdem/fracture/linear_softening.hpp"
#include "latdem/lattice/lattice_defects.hpp"
#include "latdem_fem/fem_model.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/plausibility.hpp"
#include "latdem_io/parts/initial_velocity_part.hpp"
#include "latdem_io/parts/lattice_part.hpp"
#include "latdem_io/parts/load_part.hpp"
#include "latdem_io/parts/wall_part.hpp"
#include "latdem_io/setup/fem_partition.hpp"
#include "latdem_io/setup/memory_estimate.hpp"

namespace latdem::io {

/// The memory this process may use: the machine's, or less where a limit
/// says so (ulimit -v, a cgroup's memory.max: a batch job's or a container's).
std::uint64_t usable_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  std::uint64_t have = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  const auto at_most = [&](std::uint64_t limit) {
    if (limit > 0 && (have == 0 || limit < have)) have = limit;
  };
  rlimit address_space{};
  if (getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY)
    at_most(static_cast<std::uint64_t>(address_space.rlim_cur));
  if (std::ifstream cgroup("/sys/fs/cgroup/memory.max"); cgroup) {
    std::string limit;
    if (cgroup >> limit && limit != "max") {
      try {
        at_most(std::stoull(limit));
      } catch (const std::exception&) {
      }
    }
  }
  return have;
}

namespace {

std::string_view plane_name(PlaneModel plane) {
  return plane == PlaneModel::plane_stress ? "plane stress" : "plane strain";
}

/// Boundary parts are found within half a spacing unless the case says otherwise.
double tolerance_or_half_spacing(double spacing, const NodeSetSpec& s) {
  return s.tolerance > 0.0 ? s.tolerance : 0.5 * spacing;
}

/// An edge of the case's lattice: by its rows on the regular lattice, by its
/// extreme lines on any other.
NodeSet case_edge_nodes(const BuiltCase& built, LatticeEdge edge) {
  return built.hex_rows ? edge_nodes(*built.hex_rows, edge) : edge_nodes(built.lattice, edge, built.spacing);
}

NodeSet resolve_node_set(const BuiltCase& built, const NodeSetSpec& s) {
  const Triangulation& lat = built.lattice;
  switch (s.kind) {
    case NodeSetSpec::Kind::edge:
      return case_edge_nodes(built, s.edge);
    case NodeSetSpec::Kind::all:
      return all_nodes(lat);
    case NodeSetSpec::Kind::box:
      return nodes_in_box(lat, s.box_min, s.box_max, built.spacing);
    case NodeSetSpec::Kind::circle:
      return nodes_in_circle(lat, s.centre, s.radius, built.spacing);
    case NodeSetSpec::Kind::boundary:
      return boundary_nodes(lat);
    case NodeSetSpec::Kind::segment:
      return boundary_nodes_on_segment(lat, s.from, s.to, tolerance_or_half_spacing(built.spacing, s));
    case NodeSetSpec::Kind::arc:
      return boundary_nodes_on_arc(lat, s.centre, s.radius, s.from_degrees, s.to_degrees,
                                   tolerance_or_half_spacing(built.spacing, s));
  }
  return {};
}

}  // namespace

std::optional<std::string> spring_model_notice(SpringModel model, const Material& material) {
  const auto mismatch = spring_model_mismatch(model, material);
  if (!mismatch) return std::nullopt;
  std::string honouring = "springs.model = \"central_area\"";
  if (!spring_model_refusal(SpringModel::normal_shear, material)) honouring += " or \"normal_shear\"";
  return fmt::format(
      "springs.model = \"{}\" is a single-spring lattice, whose Poisson's ratio is {:.4g} ({}) whatever the "
      "material: this one behaves as E = {:.4g} Pa, nu = {:.4g}, not as the case's E = {:.4g} Pa, nu = {:.4g}, and "
      "its transverse displacements follow the lattice. {} honours nu = {:.4g} (docs/theory.md)",
      spring_model_name(model), mismatch->lattice_poisson_ratio, plane_name(material.plane),
      mismatch->lattice_youngs_modulus, mismatch->lattice_poisson_ratio, material.youngs_modulus,
      material.poisson_ratio, honouring, material.poisson_ratio);
}

namespace {

/// The regular lattice's geometry of the case, refused when it leaves one row.
LatticeGeometry case_hex_geometry(const CaseSpec& spec) {
  LatticeGeometry geometry;
  // Refuse sizes whose counts would not even fit an int before computing them.
  const double spacing = spec.subdivisions ? spec.length / *spec.subdivisions : *spec.spacing;
  const double pitch = spacing * std::sqrt(3.0) / 2;
  if (spec.length / spacing > 1e8 || spec.height / pitch > 1e8) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key,
                    fmt::format("a lattice of {:.3g} x {:.3g} spacings is far too large (at most 1e8 each way)",
                                spec.length / spacing, spec.height / pitch));
  }
  geometry = spec.subdivisions ? lattice_geometry_from_subdivisions(spec.length, spec.height, *spec.subdivisions)
                               : lattice_geometry_from_spacing(spec.length, spec.height, *spec.spacing);
  if (spec.rows) {
    // An explicit row count may overshoot B by less than one row spacing
    // (the paper's fine grid of Section 5 does: 71 rows span 101 mm).
    if ((*spec.rows - 1) * pitch > spec.height + pitch * (1 - 1e-9)) {
      throw CaseError(
          spec.lattice_origin.where, dotted_name(keys::rows),
          fmt::format("{} rows span {:.6g} m, more than plate.height = {} m plus one row spacing ({:.6g} m): at "
                      "most {} rows fit",
                      *spec.rows, (*spec.rows - 1) * pitch, spec.height, pitch,
                      static_cast<long long>(std::floor((spec.height + pitch * (1 - 1e-9)) / pitch)) + 1));
    }
    geometry.rows = *spec.rows;
  }
  if (geometry.rows < 2) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key,
                    fmt::format("spacing L = {} m leaves a single row: plate.height = {} m must be at least "
                                "L sqrt(3)/2 = {} m",
                                geometry.spacing, spec.height, geometry.spacing * std::sqrt(3.0) / 2));
  }
  return geometry;
}

/// Refuses `counts` (what this process will hold) when they would not fit in memory.
void require_memory_for(const LatticeCounts& counts, const CaseSpec& spec) {
  const std::uint64_t need = estimated_memory_bytes(counts.nodes, spec);
  const std::uint64_t have = usable_memory_bytes();
  if (counts.nodes > 0xfffffff0ull || (have > 0 && need > have)) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key,
                    fmt::format("a lattice of {} particles and {} springs needs about {:.1f} GiB, more than the "
                                "{:.1f} GiB this process may use (a coarser lattice needs less)",
                                counts.nodes, counts.springs, static_cast<double>(need) / (1ull << 30),
                                static_cast<double>(have) / (1ull << 30)));
  }
}

/// "the hole removes no particle", and why: it lies outside the plate, or
/// falls between the lattice's particles.
std::string hole_removes_nothing(const DefectSpec& d, const CaseSpec& spec, double spacing) {
  const double nearest_x = std::clamp(d.centre.x, 0.0, spec.length),
               nearest_y = std::clamp(d.centre.y, 0.0, spec.height);
  const double gap = std::hypot(d.centre.x - nearest_x, d.centre.y - nearest_y);
  if (gap >= d.radius) {
    return fmt::format(
        "the hole of radius {:.6g} m at ({:.6g}, {:.6g}) m removes no particle: it lies outside the "
        "plate [0, {:.6g}] x [0, {:.6g}] m ({:.6g} m from it); move its centre onto the plate",
        d.radius, d.centre.x, d.centre.y, spec.length, spec.height, gap - d.radius);
  }
  return fmt::format(
      "the hole of radius {:.6g} m removes no particle: it falls between the lattice's particles "
      "(spacing {:.6g} m); enlarge its radius or move it",
      d.radius, spacing);
}

/// The regular lattice of the case, holes cut out.
/// The plate of `geometry` less the case's holes, known row by row; refuses
/// a hole that removes no particle or the last ones, as the whole build does.
HexPlate case_hex_plate(const CaseSpec& spec, const LatticeGeometry& geometry) {
  std::vector<CircularHole> holes;
  std::vector<const DefectSpec*> of;
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::hole) continue;
    holes.push_back({d.centre, d.radius});
    of.push_back(&d);
  }
  HexPlate plate(geometry, std::move(holes));
  std::uint64_t left = lattice_counts(geometry).nodes;
  for (std::size_t h = 0; h < of.size(); ++h) {
    const std::uint64_t removed = plate.removed_by_hole()[h];
    if (removed == 0)
      throw CaseError(of[h]->origin.where, of[h]->origin.key, hole_removes_nothing(*of[h], spec, geometry.spacing));
    if (removed == left) throw CaseError(of[h]->origin.where, of[h]->origin.key, "the hole removes every particle");
    left -= removed;
  }
  return plate;
}

HexLattice build_case_hex_lattice(const CaseSpec& spec) {
  const LatticeGeometry geometry = case_hex_geometry(spec);
  require_memory_for(lattice_counts(geometry), spec);
  HexLattice lattice = build_hex_lattice(geometry);
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::hole) continue;
    const NodeSet removed = nodes_in_circle(lattice, d.centre, d.radius, geometry.spacing);
    if (removed.empty()) throw CaseError(d.origin.where, d.origin.key, hole_removes_nothing(d, spec, geometry.spacing));
    if (removed.size() == lattice.node_count())
      throw CaseError(d.origin.where, d.origin.key, "the hole removes every particle");
    lattice = without_nodes(lattice, removed);
  }
  return lattice;
}

}  // namespace

/// The boundary of the case's shape at the lattice's resolution: its
/// [domain], or [plate]'s rectangle.
DomainBoundary case_domain_boundary(const CaseSpec& spec) {
  if (!spec.domain) {
    const Vec2 corner[4] = {{0.0, 0.0}, {spec.length, 0.0}, {spec.length, spec.height}, {0.0, spec.height}};
    return DomainBoundary{{{corner[0], corner[1], corner[2], corner[3]}}};
  }
  try {
    return domain_boundary(*spec.domain, *spec.spacing);
  } catch (const std::invalid_argument& e) {
    // The part the message names, from where it was given (its line, or the --set that changed it).
    std::string where = spec.domain_origin.where;
    const std::string what = e.what();
    if (const auto at = what.find("domain.parts["); at != std::string::npos) {
      const std::size_t k = std::strtoull(what.c_str() + at + 13, nullptr, 10);
      if (k < spec.domain_part_where.size()) where = spec.domain_part_where[k];
    }
    throw CaseError(where, dotted_name(keys::domain),
                    fmt::format("{} (the domain's parts that add span [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}] m)", what,
                                spec.lower_left.x, spec.lower_left.x + spec.length, spec.lower_left.y,
                                spec.lower_left.y + spec.height));
  }
}

namespace {

/// Set while this thread builds the whole triangulation an irregular
/// lattice's window is cut from (build_triangulated_window): the lattice
/// parts' refusal then asks for that build's memory, not a whole run's.
thread_local bool building_whole_for_a_window = false;

}  // namespace

/// Refuses a lattice of about `nodes` particles that would not fit in memory.
void require_memory_for(std::uint64_t nodes, const CaseSpec& spec) {
  const std::uint64_t need =
      building_whole_for_a_window ? estimated_whole_build_bytes(nodes, spec) : estimated_memory_bytes(nodes, spec);
  const std::uint64_t have = usable_memory_bytes();
  if (nodes > 0x3ffffff0ull || (have > 0 && need > have)) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key,
                    fmt::format("a {} lattice of about {} particles needs about {:.1f} GiB, more than the "
                                "{:.1f} GiB this process may use (a coarser lattice needs less)",
                                lattice_kind_name(spec.lattice_kind), nodes, static_cast<double>(need) / (1ull << 30),
                                static_cast<double>(have) / (1ull << 30)));
  }
}

namespace {

/// The lattice of a case that is_triangulated: random, clipped hex or mesh,
/// refused before it is built when it would not fit in memory.
Triangulation build_case_triangulation(const CaseSpec& spec) {
  try {
    return lattice_part(spec).build(spec);
  } catch (const std::invalid_argument& e) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key, e.what());
  } catch (const MeshError& e) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key, e.what());
  }
}

/// The regular lattice (or a range of its rows) as the case holds it: its
/// triangulation, and its rows beside it.
void hold_hex_lattice(BuiltCase& built, HexLattice&& hex) {
  built.spacing = hex.geometry.spacing;
  built.lattice = std::move(static_cast<Triangulation&>(hex));
  built.hex_rows = std::move(static_cast<HexRows&>(hex));
}

/// The FEM's linear triangles `fem` on built.lattice as the case's internal
/// forces: the particles are its nodes, with the lumped masses `mass` (the
/// whole mesh's, on a window), and the elements replace the springs.
void hold_fem(BuiltCase& built, const CaseSpec& spec, std::shared_ptr<const fem::LinearTriangleModel> fem,
              std::vector<double> mass) {
  LatticeModel& model = built.setup.model;
  model.reference_position = built.lattice.position;
  model.mass = std::move(mass);
  model.inverse_mass.resize(model.mass.size());
  for (std::size_t n = 0; n < model.mass.size(); ++n) model.inverse_mass[n] = 1.0 / model.mass[n];
  model.kinematics = spec.kinematics;
  built.setup.internal_forces = std::move(fem);
}

/// The plate's edges and all of it, by name.
void add_edge_node_sets(BuiltCase& built) {
  built.node_sets["left"] = case_edge_nodes(built, LatticeEdge::left);
  built.node_sets["right"] = case_edge_nodes(built, LatticeEdge::right);
  built.node_sets["bottom"] = case_edge_nodes(built, LatticeEdge::bottom);
  built.node_sets["top"] = case_edge_nodes(built, LatticeEdge::top);
  built.node_sets["all"] = all_nodes(built.lattice);
}

/// The case parts (parts/) in the site's setup, in the order the builds
/// have always refused their input: walls, initial velocities, loads.
void set_up_parts(const PartSite& site) {
  set_up_walls(site);
  set_up_initial_velocities(site);
  set_up_loads(site);
}

/// omega_max^2 for dt: the node and element bounds (stability.hpp), and on
/// a lattice that is_triangulated with edge couplings (triangle_springs) the
/// Lanczos estimate of its spectrum's top (top_frequency.hpp), about twice
/// the bounds' dt there. On a rank's window (`over`, `of`) the bounds are
/// the largest of the ranks' own particles' terms and the estimate the
/// ranks' together, both the whole lattice's bits. `from` says which gave it.
double dem_frequency_squared_bound(const CaseSpec& spec, const LatticeModel& model, std::string& from,
                                   const RankReductions* over = nullptr, const WindowOfWhole* of = nullptr) {
  // On a window, the largest of the ranks' own particles' terms: the whole's, exactly.
  const NodeId begin = of != nullptr ? of->own_begin : 0;
  const NodeId end = of != nullptr ? of->own_end : static_cast<NodeId>(model.node_count());
  double node = node_frequency_squared_bound(model, begin, end);
  double element = triangle_element_frequency_squared_bound(model, begin, end);
  if (over != nullptr) {
    node = over->max(node);
    element = over->max(element);
  }
  const double bound = std::min(node, element);  // max_frequency_squared_bound, each term once
  from = element < node ? "the triangles' element bound" : "the node-by-node bound";
  if (!is_triangulated(spec) || !is_springs_and_couplings_alone(model)) return bound;
  const TopFrequencyEstimate top =
      of != nullptr ? estimate_top_frequency_squared(model, *of) : estimate_top_frequency_squared(model);
  if (top.bound >= bound) return bound;
  from = fmt::format("{} Lanczos steps: the top frequency within 5 %, but for a 1e-12 chance", top.steps);
  return top.bound;
}

/// dt (from the bound or the case), damping, steps and output intervals.
void set_time_stepping(BuiltCase& built, const CaseSpec& spec) {
  SimulationSetup& setup = built.setup;
  if (spec.dt) {
    if (*spec.dt > built.dt_bound) {
      throw CaseError(spec.dt_origin.where, spec.dt_origin.key,
                      fmt::format("dt = {:.6g} s is above the stability bound {:.6g} s of this lattice "
                                  "(use dt <= {:.6g} s, or dt = \"auto\")",
                                  *spec.dt, built.dt_bound, built.dt_bound));
    }
    setup.dt = *spec.dt;
  } else {
    setup.dt = spec.dt_safety * built.dt_bound;
  }
  setup.damping = spec.damping;

  if (spec.steps) {
    built.steps = *spec.steps;
  } else {
    const double steps = std::ceil(*spec.end_time / setup.dt - 1e-9);
    if (!(steps <= 1e12)) {
      throw CaseError(spec.dt_origin.where, dotted_name(keys::end_time),
                      fmt::format("end_time = {:.6g} s at dt = {:.6g} s needs {:.3g} steps, more than 1e12",
                                  *spec.end_time, setup.dt, steps));
    }
    built.steps = std::max<std::int64_t>(1, static_cast<std::int64_t>(steps));
  }
  const auto every = [&](double interval, std::int64_t fallback) {
    if (interval <= 0.0) return fallback;
    return std::max<std::int64_t>(1, std::llround(interval / setup.dt));
  };
  built.history_every = every(spec.history_interval, std::max<std::int64_t>(1, built.steps / 1000));
  built.snapshot_every = every(spec.snapshot_interval, 0);
}

}  // namespace

namespace {

/// Scales the capacity of each weak zone's springs by its factor; returns,
/// per weak zone in the case's order, how many of its springs lie in
/// `counted` (a window's own; every spring on one process).
std::vector<std::uint64_t> scale_weak_zones(const CaseSpec& spec, const Triangulation& lat,
                                            std::vector<double>& capacity,
                                            std::pair<std::uint64_t, std::uint64_t> counted) {
  std::vector<std::uint64_t> springs;
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::weak_zone) continue;
    const auto inside = d.box ? springs_in_box(lat, d.box_min, d.box_max) : springs_in_circle(lat, d.centre, d.radius);
    std::uint64_t in = 0;
    for (SpringId e : inside) {
      capacity[e] *= d.factor;
      in += e >= counted.first && e < counted.second;
    }
    springs.push_back(in);
  }
  return springs;
}

/// Refuses the first weak zone that holds no spring (`springs`: scale_weak_zones', over the whole lattice).
void refuse_empty_weak_zones(const CaseSpec& spec, const std::vector<std::uint64_t>& springs) {
  std::size_t zone = 0;
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::weak_zone) continue;
    if (springs[zone++] == 0) throw CaseError(d.origin.where, d.origin.key, "the weak zone holds no spring");
  }
}

/// Each spring's capacity R (and, softening, its critical elongation h_c)
/// from fracture.*: spring e's strength is drawn for the whole lattice's
/// spring whole_spring(e), so a window's springs get the whole's; the
/// calibrations read `lat` (and `spacing`, BuiltCase::spacing), which must hold every triangle of the springs
/// [checked.first, checked.second). `weak_zones` scales the capacities
/// before the softening takes them. Returns the strength a softening spring
/// given G_F must stay below, the least over those springs (Pa; infinity
/// where there is no such limit): refuse_strength_at_or_above checks it once
/// the ranks agree on it.
double set_fracture_capacities(LatticeModel& model, const Triangulation& lat, double spacing, const CaseSpec& spec,
                               const std::function<std::uint64_t(std::size_t)>& whole_spring,
                               std::pair<std::size_t, std::size_t> checked,
                               const std::function<void(std::vector<double>&)>& weak_zones) {
  std::vector<double>& capacity = model.springs.capacity;
  capacity.resize(model.springs.size());
  for (std::size_t e = 0; e < capacity.size(); ++e)
    capacity[e] = spring_strength(spec.fracture.strength, whole_spring(e));
  const bool softening = spec.fracture.softening != Softening::none;
  // Softening triangle springs degrade their couplings with them (dem/triangle_damage.hpp).
  const bool triangle_softening = softening && spec.spring_model == SpringModel::triangle_springs;
  const char* curve = case_name(kSofteningNames, spec.fracture.softening);
  if (softening && !triangle_softening && !model.terms().softening()) {
    throw CaseError(spec.fracture.softening_origin.where, dotted_name(keys::softening),
                    fmt::format("softening springs are central springs or triangle springs: springs.model = \"{}\" "
                                "has {} terms; use \"k1\", \"k2\" or \"triangle_springs\", or "
                                "fracture.softening = \"none\"",
                                spring_model_name(spec.spring_model), model.terms().shear ? "shear" : "three-body"));
  }
  if (softening && !triangle_softening && spec.fracture.softening != Softening::linear) {
    throw CaseError(spec.fracture.softening_origin.where, dotted_name(keys::softening),
                    fmt::format("the \"{}\" curve is for springs.model = \"triangle_springs\"; central springs "
                                "(\"{}\") soften \"linear\"",
                                curve, spring_model_name(spec.spring_model)));
  }
  const RuptureCriterion criterion = rupture_criterion(spec.fracture, triangle_softening);
  if (criterion != RuptureCriterion::spring && !triangle_softening) {
    throw CaseError(spec.fracture.criterion_origin.where, dotted_name(keys::criterion),
                    fmt::format("\"{}\" is for softening triangle springs (springs.model = \"triangle_springs\" "
                                "with fracture.softening); these springs break by their own tension: \"spring\"",
                                case_name(kCriterionNames, criterion)));
  }
  if (triangle_softening) {
    if (criterion == RuptureCriterion::spring) {
      throw CaseError(spec.fracture.criterion_origin.where, dotted_name(keys::criterion),
                      "softening triangle springs start to soften by \"rankine\" (their triangles' stress) or "
                      "\"energy\", not by their own tension alone");
    }
    if (!spec.fracture.tensile) {
      throw CaseError(spec.fracture.origin.where, dotted_name(keys::strength),
                      fmt::format("softening triangle springs take the material's fracture.tensile_strength f_t "
                                  "(Pa), not a spring strength sigma_0"));
    }
    if (!spec.fracture.fracture_energy) {
      throw CaseError(spec.fracture.softening_origin.where, dotted_name(keys::softening_length),
                      "softening triangle springs need fracture.fracture_energy (J/m^2), not a softening length");
    }
  }
  if (spec.fracture.compressive_strength) {
    if (criterion != RuptureCriterion::rankine) {
      throw CaseError(spec.fracture.compressive_origin.where, dotted_name(keys::compressive_strength),
                      "caps the \"rankine\" criterion of softening triangle springs only");
    }
    if (!(*spec.fracture.compressive_strength > spec.fracture.strength.mean)) {
      throw CaseError(spec.fracture.compressive_origin.where, dotted_name(keys::compressive_strength),
                      fmt::format("must be above fracture.tensile_strength = {:.4g} Pa, got {:.4g} Pa",
                                  spec.fracture.strength.mean, *spec.fracture.compressive_strength));
    }
  }
  const auto break_energies = [&] {
    // Cracks along the hex lattice's rows, or straight cracks in the mean elsewhere, take G_F.
    const CrackCalibration calibration =
        spec.lattice_kind == LatticeKind::hex ? CrackCalibration::lattice_rows : CrackCalibration::isotropic;
    return spring_break_energies(calibration, *spec.fracture.fracture_energy, spec.thickness, spacing, lat.position,
                                 lat.spring_i, lat.spring_j, lat.triangle_nodes, lat.triangle_springs);
  };
  // Each spring's cross-section A_e for R = sigma_0 A_e: its own s d_e, d_e
  // its dual edge (on a regular lattice's interior the paper's A_eff), or
  // A_eff (Eqs. 25-27).
  std::vector<double> section;
  if (spec.fracture.fracture_energy && !softening) {
    // R = sqrt(2 K e) times the spring's strength factor.
    const std::vector<double> energy = break_energies();
    const std::vector<double>& K = model.springs.stiffness_normal;
    for (std::size_t e = 0; e < capacity.size(); ++e) capacity[e] *= capacity_for_break_energy(K[e], energy[e]);
  } else if (spec.fracture.tensile) {
    // R = K l f_t / E': the spring's strain h / l reaches f_t / E', the
    // uniaxial strain at f_t along it, when its tension K h reaches R.
    const double modulus = plane_stress_constants(spec.material).youngs_modulus;
    const SpringArrays& springs = model.springs;
    section.resize(capacity.size());
    for (std::size_t e = 0; e < capacity.size(); ++e)
      section[e] = springs.stiffness_normal[e] * springs.rest_length[e] / modulus;
  } else if (is_triangulated(spec)) {
    section = dual_edge_lengths(lat.position, lat.spring_i, lat.spring_j, lat.triangle_nodes, lat.triangle_springs);
    for (double& a : section) a *= spec.thickness;
  } else {
    section.assign(capacity.size(), effective_area(spacing, spec.thickness));
  }
  if (!section.empty())
    for (std::size_t e = 0; e < capacity.size(); ++e) capacity[e] *= section[e];
  if (weak_zones) weak_zones(capacity);
  double limit = std::numeric_limits<double>::infinity();  // Pa
  if (triangle_softening) {
    // Each spring takes its share e of G_F along its curve (triangle_damage.hpp);
    // one that holds e at its onset (R >= sqrt(2 K e)) cannot.
    model.springs.softening_energy = break_energies();
    const SofteningCurveKind kinds[] = {SofteningCurveKind::linear, SofteningCurveKind::linear,
                                        SofteningCurveKind::bilinear, SofteningCurveKind::exponential};
    model.triangle_damage =
        TriangleDamageLaw{kinds[static_cast<int>(spec.fracture.softening)],
                          criterion == RuptureCriterion::energy ? DamageCriterion::energy : DamageCriterion::rankine,
                          elasticity_matrix(spec.material),
                          plane_stress_constants(spec.material).youngs_modulus,
                          spec.fracture.compressive_strength.value_or(0.0),
                          spec.fracture.strength.mean,
                          friction_slope(spec.fracture.friction_angle),
                          spec.thickness};
    model.springs.onset_elongation = triangle_spring_onsets(model);
    // Spring e holds K h_p^2 / 2 at its onset, h_p proportional to its strength.
    const SpringArrays& springs = model.springs;
    for (std::size_t e = checked.first; e < checked.second; ++e) {
      const double h_p = springs.onset_elongation[e], K = springs.stiffness_normal[e];
      if (capacity[e] > 0.0 && h_p > 0.0)
        limit = std::min(limit, std::sqrt(2.0 * springs.softening_energy[e] / K) / h_p * capacity[e] / section[e]);
    }
  } else if (softening) {
    // From the peak R / K on, linearly to nothing at h_c (linear_softening.hpp).
    const std::vector<double>& K = model.springs.stiffness_normal;
    std::vector<double>& critical = model.springs.critical_elongation;
    critical.resize(capacity.size());
    if (spec.fracture.softening_length) {
      for (std::size_t e = 0; e < capacity.size(); ++e)
        critical[e] = capacity[e] / K[e] + *spec.fracture.softening_length;
    } else {
      // h_c = 2 e / R makes the spring dissipate e. A spring whose R is at or
      // above sqrt(2 K e) cannot: it holds e before it softens at all. The
      // given strength must stay below that; a drawn one above it breaks at
      // once (h_c = R / K), taking R^2 / (2 K) > e.
      const std::vector<double> energy = break_energies();
      for (std::size_t e = 0; e < capacity.size(); ++e) {
        if (e >= checked.first && e < checked.second)
          limit = std::min(limit, capacity_for_break_energy(K[e], energy[e]) / section[e]);
        critical[e] = capacity[e] > 0.0
                          ? std::max(critical_elongation_for_energy(capacity[e], energy[e]), capacity[e] / K[e])
                          : 0.0;  // a weak zone of factor 0: broken at the first tension
      }
    }
  }
  return limit;
}

void refuse_strength_at_or_above(const CaseSpec& spec, double limit) {
  if (spec.fracture.strength.mean < limit) return;
  throw CaseError(spec.fracture.origin.where,
                  dotted_name(spec.fracture.tensile ? keys::tensile_strength : keys::strength),
                  fmt::format("must be below {:.4g} Pa with fracture.softening = \"{}\" and this "
                              "fracture_energy, got {:.4g} Pa: a spring that strong holds its share of G_F "
                              "before it starts to soften (lower the strength or raise the fracture energy)",
                              limit, case_name(kSofteningNames, spec.fracture.softening), spec.fracture.strength.mean));
}

}  // namespace

BuiltCase build_case(const CaseSpec& spec) {
  BuiltCase built;
  if (is_triangulated(spec)) {
    built.lattice = build_case_triangulation(spec);
    built.spacing = *spec.spacing;
  } else {
    hold_hex_lattice(built, build_case_hex_lattice(spec));
  }
  const Triangulation& lat = built.lattice;
  add_edge_node_sets(built);
  built.node_sets["boundary"] = boundary_nodes(lat);
  if (spec.mesh) {
    // The mesh file's physical groups, by name (checked against the built-in
    // and the case's own sets when the case was loaded).
    for (const auto& [group, nodes] : spec.mesh->node_groups) built.node_sets[group] = nodes;
  }
  for (const auto& s : spec.node_sets) built.node_sets[s.name] = resolve_node_set(built, s);

  SimulationSetup& setup = built.setup;
  if (spec.solver == Solver::fem) {
    // Linear triangles on the lattice's own triangulation, lumped masses:
    // the particles are the FEM's nodes and the elements replace the springs.
    auto fem = std::make_shared<const fem::LinearTriangleModel>(
        fem::LinearTriangleModel::setup(lat, spec.material, spec.kinematics));
    std::vector<double> mass = fem->lumped_mass();
    hold_fem(built, spec, std::move(fem), std::move(mass));
    // Its global sums band by band, by the bands its MPI ranks own (fem_partition).
    setup.sum_band_node_begin = fem_partition(spec, built).node_begin;
  } else {
    try {
      const LatticeModelOptions options{spec.spring_model, spec.kinematics, spec.boundary,
                                        static_cast<std::size_t>(spec.bands.value_or(0))};
      setup.model = built.hex_rows ? build_lattice_model(lat, *built.hex_rows, spec.material, options)
                                   : build_lattice_model(lat, spec.material, options);
    } catch (const std::invalid_argument& e) {
      throw CaseError(spec.spring_origin.where, dotted_name(keys::model), e.what());
    }
    if (auto notice = spring_model_notice(spec.spring_model, spec.material))
      built.notices.push_back(std::move(*notice));
  }

  if (spec.fracture.enabled) {
    const auto weak_zones = [&](std::vector<double>& capacity) {
      refuse_empty_weak_zones(spec, scale_weak_zones(spec, lat, capacity, {0, capacity.size()}));
    };
    refuse_strength_at_or_above(
        spec, set_fracture_capacities(
                  setup.model, lat, built.spacing, spec, [](std::size_t e) { return std::uint64_t{e}; },
                  {0, setup.model.springs.size()}, weak_zones));
  }
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::slit) continue;
    const auto cut = springs_crossing(lat, d.from, d.to);
    if (cut.empty()) throw CaseError(d.origin.where, d.origin.key, "the slit crosses no spring");
    setup.initially_broken.insert(setup.initially_broken.end(), cut.begin(), cut.end());
  }

  const PartSite site(spec, built);
  set_up_parts(site);
  for (const ProbeSpec& p : spec.probes) {
    const NodeSet& candidates = site.used(p.on, p.on_origin);
    const NodeId node = *nearest_node(lat, candidates, p.at);
    built.probes.push_back({p.name, node, lat.position[node]});
  }

  if (setup.internal_forces == nullptr && setup.model.springs.size() == 0) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key,
                    "the lattice has no spring left (a hole removed them all?): nothing holds the particles together");
  }
  if (setup.internal_forces) {
    built.dt_bound = 2.0 / std::sqrt(setup.internal_forces->max_frequency_squared_bound(setup.model.mass));
    built.dt_bound_from = "the elements' bound";
  } else {
    built.dt_bound = 2.0 / std::sqrt(dem_frequency_squared_bound(spec, setup.model, built.dt_bound_from));
  }
  set_time_stepping(built, spec);
  if (spec.solver == Solver::statics) {
    const auto start = std::chrono::steady_clock::now();
    try {
      // A sequentially linear analysis's unit load is the case's own end
      // time's, where a load's table ends (not the step after it).
      built.static_end_time =
          spec.fracture.enabled && spec.end_time ? *spec.end_time : static_cast<double>(built.steps) * setup.dt;
      built.static_displacement =
          static_equilibrium(setup.model, setup.walls, setup.loads, setup.initially_broken, built.static_end_time);
      built.static_solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    } catch (const FreeRigidMotion& e) {
      throw CaseError(spec.walls.empty() ? spec.source.string() : spec.walls.front().origin.where, "walls", e.what());
    }
    // Sequentially linear analysis: its steps are its events, one break each.
    if (spec.fracture.enabled) {
      const auto springs = static_cast<std::int64_t>(setup.model.springs.size());
      // Softening by saw-tooth: an event a tooth, up to `teeth` a spring.
      const std::int64_t most = spec.fracture.softening != Softening::none
                                    ? springs * spec.fracture.teeth.value_or(FractureSpec::kDefaultTeeth)
                                    : springs;
      built.steps =
          spec.stop.breaks && spec.fracture.softening == Softening::none ? std::min(*spec.stop.breaks, most) : most;
      built.history_every = 1;
      built.snapshot_every = 0;
    }
  }
  built.counts = {lat.node_count(), lat.spring_count(), lat.triangle_count()};
  for (std::string& notice : plausibility_notices(spec)) built.notices.push_back(std::move(notice));
  return built;
}

WholeLattice whole_lattice(const BuiltCase& built) {
  if (!built.window) return {};
  return {true, built.window->plate.get(), built.window->lattice.get()};
}

std::optional<std::string> window_build_refusal(const CaseSpec& spec) {
  if (spec.solver == Solver::statics) return "solver = \"static\"";
  // Whether the specimen has come apart is a question about the whole lattice's intact springs.
  if (spec.stop.crack_spans) return "stop.crack_spans";
  return std::nullopt;
}

void agreed_over_ranks(const RankReductions& over, const std::function<void()>& work) {
  std::optional<CaseError> error;
  try {
    work();
  } catch (const CaseError& e) {
    error = e;
  }
  const auto first = static_cast<int>(
      over.min(error ? static_cast<std::uint64_t>(over.rank) : static_cast<std::uint64_t>(over.ranks)));
  if (first == over.ranks) return;
  const auto part = [&](const std::string& mine) { return over.broadcast(mine, first); };
  const std::string where = part(error ? error->where() : ""), key = part(error ? error->key() : "");
  const std::string message = part(error ? error->message() : "");
  throw CaseError(where, key, message);
}

std::uint64_t PartSite::whole_size(const NodeSet& set) const {
  if (over == nullptr) return set.size();
  // Each rank counts its own.
  std::uint64_t mine = 0;
  for (const NodeId n : set) mine += owns(n);
  return over->sum(mine);
}

const NodeSet& PartSite::used(const std::string& name, const KeyOrigin& origin) const {
  const NodeSet& set = built.node_sets.at(name);
  if (whole_size(set) == 0)
    throw CaseError(origin.where, origin.key, fmt::format("node set '{}' holds no lattice node", name));
  return set;
}

void PartSite::agreed(const std::function<void()>& check) const {
  if (over == nullptr) {
    check();
    return;
  }
  agreed_over_ranks(*over, check);
}

namespace {

/// Appends whole spring `id` to a window's ranges of the whole's ids (CaseWindow::springs), ascending.
void append_whole_spring(std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges, std::uint64_t id) {
  if (ranges.empty() || ranges.back().second != id) {
    ranges.emplace_back(id, id + 1);
  } else {
    ++ranges.back().second;
  }
}

/// The springs of `rows` with both ends among its particles [window.first, window.second), ascending.
std::vector<SpringId> springs_among(const Triangulation& rows, std::pair<NodeId, NodeId> window) {
  const auto inside = [&](NodeId n) { return n >= window.first && n < window.second; };
  std::vector<SpringId> kept;
  for (std::size_t e = 0; e < rows.spring_count(); ++e)
    if (inside(rows.spring_i[e]) && inside(rows.spring_j[e])) kept.push_back(static_cast<SpringId>(e));
  return kept;
}

/// Holds a window's rows as its lattice, `kept` the ids in `rows` (the
/// window and a guard row on each side) of its springs: their triangles are
/// counted as the whole lattice counts them (the guard rows hold every
/// triangle of the window's springs), so that its cut rows are no boundary
/// and the boundary's node sets and a traction's edges are the whole's.
void hold_window_rows(BuiltCase& built, HexLattice&& window_rows, const Triangulation& rows,
                      const std::vector<SpringId>& kept) {
  hold_hex_lattice(built, std::move(window_rows));
  if (built.lattice.spring_count() != kept.size())
    throw std::logic_error("build_case_window: the window's lattice and model hold different springs");
  for (std::size_t k = 0; k < kept.size(); ++k) built.lattice.spring_triangles[k] = rows.spring_triangles[kept[k]];
}

/// The FEM on a window (`window`, its particles in the ids of `rows`, the
/// rows around it, which this consumes): its elements are the window's
/// triangles, in the whole mesh's order, and its masses those of the rows
/// around it, which hold every element of the window's particles, so both
/// are the whole mesh's. Returns the stability bound's terms of the rank's
/// own particles (`own`, in the ids of `rows`), whose largest over the
/// ranks is the whole's. Each part is let go once the next is built, so
/// that a rank's peak is about its window's share of one process's.
double build_fem_window(BuiltCase& built, const CaseSpec& spec, HexLattice&& rows, HexLattice&& window_rows,
                        std::pair<NodeId, NodeId> window, std::pair<NodeId, NodeId> own) {
  std::vector<double> mass;
  double bound = 0.0;
  {
    const auto guarded = fem::LinearTriangleModel::setup(rows, spec.material, spec.kinematics);
    mass = guarded.lumped_mass();
    bound = guarded.max_frequency_squared_bound(mass, own.first, own.second);
  }
  hold_window_rows(built, std::move(window_rows), rows, springs_among(rows, window));
  rows = HexLattice{};
  mass.erase(mass.begin() + window.second, mass.end());
  mass.erase(mass.begin(), mass.begin() + window.first);
  hold_fem(built, spec,
           std::make_shared<const fem::LinearTriangleModel>(
               fem::LinearTriangleModel::setup(built.lattice, spec.material, spec.kinematics)),
           std::move(mass));
  return bound;
}

/// What a rank's window of an irregular lattice holds beyond its BuiltCase.
struct TriangulatedWindow {
  NodeId own_begin = 0, own_end = 0;             ///< its particles, in the window's ids
  std::vector<std::uint64_t> weak_zone_springs;  ///< of each weak zone, this rank's own
  double softening_limit = std::numeric_limits<double>::infinity();
  LatticeCounts whole_counts;
  double fem_bound = 0.0;  ///< the FEM's stability terms of its own particles, 1/s^2
};

/// Rank over.rank's window of an irregular lattice (random, meshed, clipped,
/// turned, any [domain]). Every rank builds the whole triangulation, which
/// the Poisson-disc sampling and the Delaunay (or the mesh file) give whole,
/// and the whole's bands and node sets from it; then its slab's part with
/// every triangle of its window's particles (triangle_closure), the model
/// and the fracture data of that part (the whole's bits there: sums in
/// triangle order), cut to the window; and lets the whole go (rank 0 of a
/// case that breaks keeps it, for the break log and the crack record;
/// every rank with BreakPlaces::every_rank).
TriangulatedWindow build_triangulated_window(const CaseSpec& spec, const RankReductions& over, BuiltCase& built,
                                             CaseWindow& window, BreakPlaces places) {
  TriangulatedWindow out;
  BuiltCase whole;  // the whole triangulation and its node sets
  {
    // Refused if even the whole's build would not fit (the window's own is checked below).
    building_whole_for_a_window = true;
    struct Reset {
      ~Reset() { building_whole_for_a_window = false; }
    } reset;
    whole.lattice = build_case_triangulation(spec);
  }
  whole.spacing = built.spacing = *spec.spacing;
  const Triangulation& lat = whole.lattice;
  if (const auto lonely = isolated_nodes(lat); !lonely.empty()) {
    throw CaseError(spec.spring_origin.where, dotted_name(keys::model),
                    fmt::format("node {} belongs to no triangle: it would have no mass and no spring", lonely.front()));
  }
  out.whole_counts = {lat.node_count(), lat.spring_count(), lat.triangle_count()};
  add_edge_node_sets(whole);
  whole.node_sets["boundary"] = boundary_nodes(lat);
  if (spec.mesh)
    for (const auto& [group, nodes] : spec.mesh->node_groups) whole.node_sets[group] = nodes;
  for (const auto& set : spec.node_sets) whole.node_sets[set.name] = resolve_node_set(whole, set);

  // The whole model's bands (build_lattice_model's), and this rank's slab of them.
  window.whole_schedule = band_schedule_by_connectivity(
      lat.node_count(), lat.spring_i, lat.spring_j, lat.triangle_nodes,
      nodes_per_band_for(lat.node_count(), static_cast<std::size_t>(spec.bands.value_or(0))));
  const BandSchedule& schedule = window.whole_schedule;
  std::vector<std::size_t> slabs;
  try {
    slabs = slab_bands(schedule, over.ranks);
  } catch (const std::invalid_argument& e) {
    throw CaseError("mpirun -np " + std::to_string(over.ranks), "", e.what());
  }
  const std::size_t g0 = slabs[static_cast<std::size_t>(over.rank)],
                    g1 = slabs[static_cast<std::size_t>(over.rank) + 1];
  const NodeId own_first = schedule.node_begin[g0], own_end = schedule.node_begin[g1];  // the whole's ids
  const auto map_node_sets = [&](NodeId first, NodeId end) {
    for (auto& [name, set] : whole.node_sets) {
      NodeSet& held = built.node_sets[name];
      for (const NodeId n : set)
        if (n >= first && n < end) held.push_back(n - first);
    }
  };
  if (spec.solver == Solver::fem) {
    // Its elements with a particle of its own and their particles; their
    // masses and the stability terms of its own from every element of theirs.
    const auto [first, end] = triangle_closure(lat, own_first, own_end);
    const auto [guard_first, guard_end] = triangle_closure(lat, first, end);
    require_memory_for(LatticeCounts{guard_end - guard_first, 0, 0}, spec);
    std::vector<double> mass;
    {
      const TriangulationPart guarded = triangulation_part(lat, guard_first, guard_end, PartSprings::of_triangles);
      const auto fem = fem::LinearTriangleModel::setup(guarded.lattice, spec.material, spec.kinematics);
      const std::vector<double> guarded_mass = fem.lumped_mass();
      out.fem_bound = fem.max_frequency_squared_bound(guarded_mass, own_first - guard_first, own_end - guard_first);
      mass.assign(guarded_mass.begin() + (first - guard_first), guarded_mass.begin() + (end - guard_first));
    }
    built.lattice = std::move(triangulation_part(lat, first, end).lattice);
    hold_fem(built, spec,
             std::make_shared<const fem::LinearTriangleModel>(
                 fem::LinearTriangleModel::setup(built.lattice, spec.material, spec.kinematics)),
             std::move(mass));
    window.node_begin = first;
    out.own_begin = own_first - first;
    out.own_end = own_end - first;
    map_node_sets(first, end);
    return out;
  }
  const auto [first, end] = window_particles(lat, schedule, g0, g1);
  // Plain names, not a structured binding: a lambda below reads it (clang's C++20 refuses a binding's capture).
  const std::pair<NodeId, NodeId> closure = triangle_closure(lat, first, end);
  const NodeId part_first = closure.first, part_end = closure.second;
  require_memory_for(LatticeCounts{part_end - part_first, 0, 0}, spec);
  // What needs the whole, before it goes: the part, the window's lattice,
  // node sets and slits (by the whole's spring ids).
  const TriangulationPart part = triangulation_part(lat, part_first, part_end, PartSprings::of_triangles);
  built.lattice = std::move(triangulation_part(lat, first, end).lattice);
  map_node_sets(first, end);
  std::vector<SpringId> slit_springs;  // the whole's
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::slit) continue;
    const auto cut = springs_crossing(lat, d.from, d.to);
    if (cut.empty()) throw CaseError(d.origin.where, d.origin.key, "the slit crosses no spring");
    slit_springs.insert(slit_springs.end(), cut.begin(), cut.end());
  }
  window.initially_broken.assign(slit_springs.begin(), slit_springs.end());
  if (spec.fracture.enabled && (over.rank == 0 || places == BreakPlaces::every_rank)) {
    window.lattice = std::make_shared<const Triangulation>(std::move(whole.lattice));
  }
  whole = BuiltCase{};

  const LatticeModelOptions options{spec.spring_model, spec.kinematics, spec.boundary,
                                    static_cast<std::size_t>(spec.bands.value_or(0))};
  LatticeModel model;
  try {
    model = build_lattice_model_part(part, schedule, spec.material, options);
  } catch (const std::invalid_argument& e) {
    throw CaseError(spec.spring_origin.where, dotted_name(keys::model), e.what());
  }
  // Its own springs (node i its own: springs are node-major), in the part's ids.
  const std::vector<NodeId>& part_i = part.lattice.spring_i;
  const auto part_spring = [&](NodeId whole_node) {
    return static_cast<std::size_t>(std::lower_bound(part_i.begin(), part_i.end(), whole_node - part_first) -
                                    part_i.begin());
  };
  const std::pair<std::size_t, std::size_t> own_springs{part_spring(own_first), part_spring(own_end)};
  if (spec.fracture.enabled) {
    const auto weak_zones = [&](std::vector<double>& capacity) {
      out.weak_zone_springs = scale_weak_zones(spec, part.lattice, capacity, own_springs);
    };
    out.softening_limit = set_fracture_capacities(
        model, part.lattice, built.spacing, spec, [&](std::size_t e) { return std::uint64_t{part.springs[e]}; },
        own_springs, weak_zones);
  }
  ModelWindow kept;
  built.setup.model = model_window(model, first - part_first, end - part_first, &kept);
  model = LatticeModel{};
  std::vector<std::uint64_t> whole_springs;  // of the window's springs
  whole_springs.reserve(kept.springs.size());
  for (const SpringId e : kept.springs) {
    whole_springs.push_back(part.springs[e]);
    append_whole_spring(window.springs, part.springs[e]);
  }
  if (built.lattice.spring_count() != whole_springs.size())
    throw std::logic_error("build_case_window: the window's lattice and model hold different springs");
  window.node_begin = first;
  out.own_begin = own_first - first;
  out.own_end = own_end - first;
  for (const SpringId e : slit_springs) {
    const auto at = std::lower_bound(whole_springs.begin(), whole_springs.end(), std::uint64_t{e});
    if (at != whole_springs.end() && *at == e)
      built.setup.initially_broken.push_back(static_cast<SpringId>(at - whole_springs.begin()));
  }
  std::sort(built.setup.initially_broken.begin(), built.setup.initially_broken.end());
  built.setup.initially_broken.erase(
      std::unique(built.setup.initially_broken.begin(), built.setup.initially_broken.end()),
      built.setup.initially_broken.end());
  return out;
}

/// A double's bits as an integer: of the same order for non-negative doubles.
std::uint64_t ordered_bits(double d) {
  return std::bit_cast<std::uint64_t>(d);
}

}  // namespace

BuiltCase build_case_window(const CaseSpec& spec, const RankReductions& over, BreakPlaces places) {
  if (const auto why = window_build_refusal(spec)) throw std::logic_error("build_case_window: " + *why);
  BuiltCase built;
  CaseWindow window;
  LatticeGeometry geometry;
  std::size_t g0 = 0, g1 = 0;                           // this rank's bands
  NodeId own_begin = 0, own_end = 0;                    // its particles, in the window's ids
  std::pair<std::uint64_t, std::uint64_t> own_springs;  // its springs
  double softening_limit = std::numeric_limits<double>::infinity();
  std::vector<std::uint64_t> weak_zone_springs;  // of each weak zone, this rank's own
  double fem_bound = 0.0;                        // the FEM's stability terms of this rank's particles, 1/s^2
  const bool triangulated = is_triangulated(spec);
  LatticeCounts whole_counts;
  agreed_over_ranks(over, [&] {
    if (triangulated) {
      TriangulatedWindow w = build_triangulated_window(spec, over, built, window, places);
      own_begin = w.own_begin;
      own_end = w.own_end;
      weak_zone_springs = std::move(w.weak_zone_springs);
      softening_limit = w.softening_limit;
      whole_counts = w.whole_counts;
      fem_bound = w.fem_bound;
      if (spec.solver == Solver::fem) return;
      if (auto notice = spring_model_notice(spec.spring_model, spec.material))
        built.notices.push_back(std::move(*notice));
      return;
    }
    geometry = case_hex_geometry(spec);
    window.plate = std::make_shared<const HexPlate>(case_hex_plate(spec, geometry));
    const HexPlate& plate = *window.plate;
    const int rows_per_band = rows_per_band_for(geometry.rows, static_cast<std::size_t>(spec.bands.value_or(0)));
    window.whole_schedule = band_schedule_of_rows(plate, rows_per_band, 0, geometry.rows);
    std::vector<std::size_t> slabs;
    try {
      slabs = slab_bands(window.whole_schedule, over.ranks);
    } catch (const std::invalid_argument& e) {
      throw CaseError("mpirun -np " + std::to_string(over.ranks), "", e.what());
    }
    g0 = slabs[static_cast<std::size_t>(over.rank)];
    g1 = slabs[static_cast<std::size_t>(over.rank) + 1];
    // The slab's rows and one row of each neighbour's (the halo its crossings
    // read), built from one more row on each side: the window's edge rows
    // then have all their triangles, so their masses and springs are the
    // whole lattice's (model_window.hpp).
    const std::vector<int> first_rows = band_first_rows(geometry.rows, rows_per_band);
    const int first = std::max(0, first_rows[g0] - 1), end = std::min(geometry.rows, first_rows[g1] + 1);
    const int built_first = std::max(0, first - 1), built_end = std::min(geometry.rows, end + 1);
    HexLattice rows = plate.rows(built_first, built_end);
    require_memory_for(LatticeCounts{rows.node_count(), rows.spring_count(), rows.triangle_count()}, spec);
    const NodeId window_first = rows.row_start[first - built_first], window_end = rows.row_start[end - built_first];
    window.node_begin = static_cast<NodeId>(plate.row_node_begin(first));
    own_begin = window.whole_schedule.node_begin[g0] - window.node_begin;
    own_end = window.whole_schedule.node_begin[g1] - window.node_begin;
    if (spec.solver == Solver::fem) {
      fem_bound = build_fem_window(built, spec, std::move(rows), plate.rows(first, end), {window_first, window_end},
                                   {window_first + own_begin, window_first + own_end});
    } else {
      const LatticeModelOptions options{spec.spring_model, spec.kinematics, spec.boundary,
                                        static_cast<std::size_t>(spec.bands.value_or(0))};
      LatticeModel model;
      try {
        model = build_lattice_model(rows, spec.material, options);
      } catch (const std::invalid_argument& e) {
        throw CaseError(spec.spring_origin.where, dotted_name(keys::model), e.what());
      }
      // The rows built number their springs as the whole lattice does, less
      // the springs below them: all but the top guard row's, which no window
      // spring is.
      const std::uint64_t built_spring_begin = plate.row_spring_begin(built_first);
      const auto own_spring = [&](int row) { return plate.row_spring_begin(row) - built_spring_begin; };
      own_springs = {own_spring(first_rows[g0]), own_spring(first_rows[g1])};
      if (spec.fracture.enabled) {
        // The ranks count their own springs in each weak zone.
        const auto weak_zones = [&](std::vector<double>& capacity) {
          weak_zone_springs = scale_weak_zones(spec, rows, capacity, own_springs);
        };
        softening_limit = set_fracture_capacities(
            model, rows, rows.geometry.spacing, spec, [&](std::size_t e) { return built_spring_begin + e; },
            own_springs, weak_zones);
      }
      // Own springs in the window's ids from here on.
      const std::uint64_t window_spring_begin = plate.row_spring_begin(first) - built_spring_begin;
      own_springs = {own_springs.first - window_spring_begin, own_springs.second - window_spring_begin};
      ModelWindow kept;
      built.setup.model = model_window(model, window_first, window_end, &kept);
      for (const SpringId e : kept.springs) append_whole_spring(window.springs, built_spring_begin + e);
      hold_window_rows(built, plate.rows(first, end), rows, kept.springs);
      if (auto notice = spring_model_notice(spec.spring_model, spec.material))
        built.notices.push_back(std::move(*notice));
    }
  });
  const Triangulation& lat = built.lattice;
  if (!triangulated) {
    add_edge_node_sets(built);
    built.node_sets["boundary"] = boundary_nodes(lat);
  }
  if (spec.fracture.enabled) {
    for (std::uint64_t& springs : weak_zone_springs) springs = over.sum(springs);
    refuse_empty_weak_zones(spec, weak_zone_springs);
  }
  // The least over the whole lattice's springs: the least of the ranks' own.
  refuse_strength_at_or_above(spec, std::bit_cast<double>(over.min(ordered_bits(softening_limit))));
  for (const DefectSpec& d : spec.defects) {
    if (triangulated || d.kind != DefectSpec::Kind::slit) continue;  // an irregular lattice's: in its window's build
    // Every window spring across it starts broken (those of the crossing below too, which this rank
    // computes for its own particles); the ranks count their own.
    const auto cut = springs_crossing(lat, d.from, d.to);
    std::uint64_t own = 0;
    for (SpringId e : cut) own += e >= own_springs.first && e < own_springs.second;
    if (over.sum(own) == 0) throw CaseError(d.origin.where, d.origin.key, "the slit crosses no spring");
    built.setup.initially_broken.insert(built.setup.initially_broken.end(), cut.begin(), cut.end());
    // The whole plate's, for the crack tracker: from the rows the slit spans.
    const std::vector<std::uint64_t> whole = springs_crossing(*window.plate, d.from, d.to);
    window.initially_broken.insert(window.initially_broken.end(), whole.begin(), whole.end());
  }
  std::sort(window.initially_broken.begin(), window.initially_broken.end());
  window.initially_broken.erase(std::unique(window.initially_broken.begin(), window.initially_broken.end()),
                                window.initially_broken.end());
  if (!triangulated)
    for (const auto& set : spec.node_sets) built.node_sets[set.name] = resolve_node_set(built, set);

  SimulationSetup& setup = built.setup;
  const PartSite site(spec, built, over, window, own_begin, own_end);
  set_up_parts(site);
  for (const ProbeSpec& p : spec.probes) {
    // The nearest of this rank's own candidates, then the nearest of those
    // (ties to the lowest id, as nearest_node's scan gives them).
    NodeSet own;
    for (const NodeId n : site.used(p.on, p.on_origin))
      if (n >= own_begin && n < own_end) own.push_back(n);
    const std::optional<NodeId> mine = nearest_node(lat, own, p.at);
    const double d2 =
        mine ? dot(lat.position[*mine] - p.at, lat.position[*mine] - p.at) : std::numeric_limits<double>::infinity();
    const std::uint64_t nearest = over.min(ordered_bits(d2));
    const std::uint64_t global = mine ? *mine + window.node_begin : std::numeric_limits<std::uint64_t>::max();
    const auto node = static_cast<NodeId>(over.min(ordered_bits(d2) == nearest ? global : ~0ull));
    built.probes.push_back({p.name, node, {}});
  }
  for (Probe& p : built.probes) {
    // Every rank learns the probe's position from the rank that holds it.
    const bool holds = p.node >= window.node_begin + own_begin && p.node < window.node_begin + own_end;
    const Vec2 x = holds ? lat.position[p.node - window.node_begin] : Vec2{};
    p.position = {from_holder(over.min, holds, x.x), from_holder(over.min, holds, x.y)};
  }

  // The whole lattice's bounds: the largest of the ranks' own particles' terms, exactly.
  if (spec.solver == Solver::fem) {
    built.dt_bound = 2.0 / std::sqrt(over.max(fem_bound));
    built.dt_bound_from = "the elements' bound";
    // Its global sums band by band, as one process sums them (fem_partition's bands are the plate's).
    for (const NodeId whole : window.whole_schedule.node_begin)
      setup.sum_band_node_begin.push_back(static_cast<NodeId>(
          std::clamp<std::int64_t>(static_cast<std::int64_t>(whole) - window.node_begin, 0, lat.node_count())));
  } else {
    const WindowOfWhole of{window.node_begin, triangulated ? whole_counts.nodes : window.plate->counts().nodes,
                           own_begin, own_end,
                           [&](std::span<const double> own, std::vector<double>& all) { over.all_gather(own, all); }};
    built.dt_bound = 2.0 / std::sqrt(dem_frequency_squared_bound(spec, setup.model, built.dt_bound_from, &over, &of));
  }
  set_time_stepping(built, spec);
  built.counts = triangulated ? whole_counts : window.plate->counts();
  built.window = std::move(window);
  for (std::string& notice : plausibility_notices(spec)) built.notices.push_back(std::move(notice));
  return built;
}

}  // namespace latdem::io
