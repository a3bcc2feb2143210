#include "latdem_io/output/lammps_export.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>
#include <utility>

#include "latdem/springs/spring_model.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/output/atomic_file.hpp"
#include "latdem_io/run/run_case.hpp"

namespace latdem::io {
namespace {

namespace fs = std::filesystem;

/// Values closer than this (relative) share an atom or bond type: the masses
/// and constants of one kind of particle or spring differ only by round-off.
constexpr double kSameValue = 1e-12;

/// More distinct masses than this are given per atom (fix property/atom
/// rmass, one atom type): LAMMPS holds some tables per pair of atom types
/// (the neighbour cutoffs) even with no pair style, which a random lattice's
/// one mass per particle would make N^2.
constexpr std::size_t kMaxAtomTypes = 64;

/// More distinct types than this are numbered in the order LAMMPS first
/// visits them instead of their values' order (number_types).
constexpr std::size_t kMaxSortedTypes = 64;

/// One class2 angle (i, j, k), j the vertex its two bonds share: a coupling
/// M h_ij h_jk of triangle_springs.
struct Angle {
  std::size_t type = 0;  ///< 1-based
  NodeId i = 0, j = 0, k = 0;
};

std::string num(double v) {
  return fmt::format("{:.17g}", v);
}
/// A number inside a LAMMPS formula: negative ones in parentheses.
std::string term(double v) {
  return v < 0 ? fmt::format("({:.17g})", v) : num(v);
}

/// "walls[1].name" -> "walls[1]"
std::string entry_key(const std::string& name_key) {
  const auto dot = name_key.rfind('.');
  return dot == std::string::npos ? name_key : name_key.substr(0, dot);
}

/// Sorted representatives of `values`, merging those within kSameValue of a
/// representative, and the index of each value's representative.
struct Classes {
  std::vector<double> value;
  std::vector<std::size_t> of;
};
Classes classify(const std::vector<double>& values) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  Classes c;
  for (double v : sorted) {
    if (c.value.empty() || std::abs(v - c.value.back()) > kSameValue * std::abs(c.value.back())) c.value.push_back(v);
  }
  // Each representative is the smallest value of its class, so a value
  // belongs to the last representative not above it (within the tolerance).
  c.of.resize(values.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    const auto it = std::upper_bound(c.value.begin(), c.value.end(), v + kSameValue * std::abs(v));
    c.of[k] = static_cast<std::size_t>(std::distance(c.value.begin(), it) - 1);
  }
  return c;
}

/// Type numbers for items with these keys, in the items' order: `of[item]`
/// (1-based) and `key[type - 1]`. A few types are numbered in the keys'
/// sorted order; many (a random lattice's, about one per spring or coupling)
/// in the order of their first item, which is the order LAMMPS visits them
/// (bonds by their first atom, angles by their middle atom, each atom's in
/// the file's order), so its per-type coefficient arrays are read almost in
/// sequence rather than at random: at 1e5 particles LAMMPS runs 3.8x faster
/// so, within 10 % of the same network with a single bond and angle type.
template <class Key>
struct Types {
  std::vector<std::size_t> of;
  std::vector<Key> key;
};
template <class Key>
Types<Key> number_types(const std::vector<Key>& keys) {
  const std::size_t n = keys.size();
  std::vector<std::size_t> by_key(n);
  for (std::size_t k = 0; k < n; ++k) by_key[k] = k;
  std::stable_sort(by_key.begin(), by_key.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  // Groups of equal keys in sorted order; each group's first item (the
  // sort is stable) is its first in the items' order.
  std::vector<std::size_t> group_of(n), first_of_group;
  for (std::size_t r = 0; r < n; ++r) {
    if (r == 0 || keys[by_key[r - 1]] < keys[by_key[r]]) first_of_group.push_back(by_key[r]);
    group_of[by_key[r]] = first_of_group.size() - 1;
  }
  const std::size_t groups = first_of_group.size();
  std::vector<std::size_t> type_of_group(groups);
  for (std::size_t g = 0; g < groups; ++g) type_of_group[g] = g;
  if (groups > kMaxSortedTypes) {
    std::vector<std::size_t> by_first(groups);
    for (std::size_t g = 0; g < groups; ++g) by_first[g] = g;
    std::sort(by_first.begin(), by_first.end(),
              [&](std::size_t a, std::size_t b) { return first_of_group[a] < first_of_group[b]; });
    for (std::size_t t = 0; t < groups; ++t) type_of_group[by_first[t]] = t;
  }
  Types<Key> t;
  t.key.resize(groups);
  for (std::size_t g = 0; g < groups; ++g) t.key[type_of_group[g]] = keys[first_of_group[g]];
  t.of.resize(n);
  for (std::size_t k = 0; k < n; ++k) t.of[k] = type_of_group[group_of[k]] + 1;
  return t;
}

/// Atom ids (node + 1) as LAMMPS `group ... id` arguments, runs of
/// consecutive ids as a:b, several `group` lines for long lists.
void write_group(std::string& out, const std::string& group, const std::vector<NodeId>& nodes) {
  std::vector<std::string> items;
  for (std::size_t k = 0; k < nodes.size();) {
    std::size_t e = k;
    while (e + 1 < nodes.size() && nodes[e + 1] == nodes[e] + 1) ++e;
    items.push_back(e == k ? fmt::format("{}", nodes[k] + 1) : fmt::format("{}:{}", nodes[k] + 1, nodes[e] + 1));
    k = e + 1;
  }
  constexpr std::size_t kPerLine = 16;
  for (std::size_t k = 0; k < items.size(); k += kPerLine) {
    const auto last = std::min(items.size(), k + kPerLine);
    fmt::format_to(std::back_inserter(out), "group {} id {}\n", group,
                   fmt::join(items.begin() + static_cast<std::ptrdiff_t>(k),
                             items.begin() + static_cast<std::ptrdiff_t>(last), " "));
  }
}

/// f(t) as a LAMMPS equal-style formula in v_t = step*dt, evaluated with the
/// same floating-point operations as TimeFunction::value.
std::string time_function_formula(const TimeFunction& f) {
  switch (f.kind) {
    case TimeFunction::Kind::constant:
      return term(f.value0);
    case TimeFunction::Kind::ramp: {
      const std::string v = fmt::format("({}*v_t)", term(f.rate));
      return fmt::format("(abs({0})<abs({1}))*{0}+(abs({0})>=abs({1}))*{1}", v, term(f.end));
    }
    case TimeFunction::Kind::table: {
      const auto& t = f.times;
      const auto& u = f.values;
      std::string s =
          fmt::format("(v_t<={})*{}+(v_t>={})*{}", term(t.front()), term(u.front()), term(t.back()), term(u.back()));
      for (std::size_t k = 0; k + 1 < t.size(); ++k) {
        s += fmt::format("+(v_t>{0})*(v_t<{1})*(v_t>={2})*(v_t<{3})*({4}+((v_t-{2})/({3}-{2}))*({5}-{4}))",
                         term(t.front()), term(t.back()), term(t[k]), term(t[k + 1]), term(u[k]), term(u[k + 1]));
      }
      return s;
    }
  }
  return "0";
}

/// One prescribed wall component, as LAMMPS moves it.
struct ComponentMotion {
  double initial = 0.0;  ///< u at t = 0, m
  bool ramp = false;
  double rate = 0.0;          ///< m/s
  double end = 0.0;           ///< m
  std::int64_t end_step = 0;  ///< first step at which the ramp is held at `end`

  /// The wall velocity over the step from n - 1 to n that reproduces
  /// TimeFunction::value at every step: the ramp's rate, then one step that
  /// lands exactly on `end`, then 0.
  [[nodiscard]] double velocity_into_step(std::int64_t n, double dt) const {
    if (!ramp || n > end_step) return 0.0;
    if (n < end_step) return rate;
    return (end - rate * (static_cast<double>(end_step - 1) * dt)) / dt;
  }
};

ComponentMotion component_motion(const TimeFunction& f, double dt, std::int64_t steps) {
  ComponentMotion m;
  m.initial = f.value(0.0);
  if (f.kind != TimeFunction::Kind::ramp) return m;
  m.ramp = true;
  m.rate = f.rate;
  m.end = f.end;
  // TimeFunction::value: rate * t while |rate t| < |end|, with t = n dt as the engine computes it.
  const auto moving = [&](std::int64_t n) {
    return std::abs(f.rate * (static_cast<double>(n) * dt)) < std::abs(f.end);
  };
  const double guess = std::floor(f.end / f.rate / dt);
  std::int64_t n =
      guess > static_cast<double>(steps) ? steps + 1 : std::max<std::int64_t>(1, static_cast<std::int64_t>(guess) - 2);
  while (n > 1 && !moving(n - 1)) --n;
  while (n <= steps && moving(n)) ++n;
  m.end_step = n;
  return m;
}

std::string motion_text(const ComponentMotion& m) {
  if (!m.ramp) return m.initial == 0.0 ? "fixed" : fmt::format("held at {} m", num(m.initial));
  return fmt::format("ramp at {} m/s to {} m", num(m.rate), num(m.end));
}

}  // namespace

const std::vector<std::string>& lammps_export_output_names() {
  static const std::vector<std::string> names = {"in.latdem", "lattice.data", "lammps-history.txt", "log.lammps"};
  return names;
}

void check_lammps_exportable(const CaseSpec& spec, const BuiltCase& built) {
  const std::string file = spec.source.string();
  if (spec.solver == Solver::fem || built.setup.internal_forces) {
    throw CaseError(file, dotted_name(keys::solver),
                    "solver = \"fem\" cannot be exported to LAMMPS (its triangles have no bond equivalent); export "
                    "the lattice (solver = \"dem\")");
  }
  if (built.setup.model.terms().shear) {
    throw CaseError(spec.spring_origin.where, dotted_name(keys::model),
                    "springs.model = \"normal_shear\" cannot be exported to LAMMPS: its shear springs, measured "
                    "against fixed directions, have no LAMMPS bond equivalent; use k1 or k2");
  }
  if (built.setup.model.terms().area) {
    throw CaseError(spec.spring_origin.where, dotted_name(keys::model),
                    "springs.model = \"central_area\" cannot be exported to LAMMPS: its triangle area terms have no "
                    "LAMMPS bond or angle equivalent; use k1 or k2");
  }
  if (spec.fracture.enabled || !built.setup.model.springs.capacity.empty()) {
    throw CaseError(spec.fracture.origin.where,
                    spec.fracture.origin.key.empty() ? dotted_name(keys::fracture) : spec.fracture.origin.key,
                    "a case with fracture cannot be exported to LAMMPS: latdem's springs break at their capacity and "
                    "then act in compression only (re-contact); LAMMPS's harmonic bonds never break, and fix "
                    "bond/break has no re-contact; export the case without [fracture]");
  }
  for (const DefectSpec& d : spec.defects) {
    if (d.kind != DefectSpec::Kind::slit) continue;
    throw CaseError(d.origin.where, d.origin.key,
                    "a slit cannot be exported to LAMMPS: its springs start broken and act in compression only "
                    "(re-contact), which no LAMMPS bond style does; a hole (particles removed) can be exported");
  }
  if (!built.setup.initially_broken.empty()) {
    throw CaseError(file, dotted_name(keys::defects),
                    "springs that start broken act in compression only (re-contact), which no LAMMPS "
                    "bond style does: the case cannot be exported to LAMMPS");
  }
  if (built.setup.damping != 0.0) {
    throw CaseError(file, dotted_name(keys::damping),
                    fmt::format("time.damping = {} 1/s cannot be exported to LAMMPS: latdem integrates the viscous "
                                "force semi-implicitly and fix viscous does not, so the runs would differ; export "
                                "the undamped case",
                                built.setup.damping));
  }
  // Debian's LAMMPS, like most builds (-DLAMMPS_SMALLBIG), numbers atoms with 32-bit signed ids.
  constexpr std::size_t kMaxAtoms = 2147483647;
  if (built.setup.model.node_count() > kMaxAtoms) {
    throw CaseError(spec.lattice_origin.where, spec.lattice_origin.key,
                    fmt::format("a lattice of {} particles is too big for LAMMPS's 32-bit atom ids (at most {})",
                                built.setup.model.node_count(), kMaxAtoms));
  }
  for (std::size_t k = 0; k < spec.walls.size(); ++k) {
    const WallSpec& w = spec.walls[k];
    const std::string key = entry_key(w.origin.key);
    for (const auto& [component, motion] : {std::pair{"ux", &w.ux}, std::pair{"uy", &w.uy}}) {
      if (!*motion) {
        throw CaseError(w.origin.where, key + "." + component,
                        fmt::format("wall '{}' leaves {} free: the LAMMPS export handles walls that prescribe both "
                                    "ux and uy (each fixed, a constant or a ramp); LAMMPS has no simple equivalent "
                                    "of a wall free in one direction",
                                    w.name, component));
      }
      if ((*motion)->kind == TimeFunction::Kind::table) {
        throw CaseError(w.origin.where, key + "." + component,
                        fmt::format("wall '{}' moves {} by a table: the LAMMPS export handles fixed, constant and "
                                    "ramp motions only (fix move linear); LAMMPS has no simple equivalent of a "
                                    "tabulated wall motion",
                                    w.name, component));
      }
    }
  }
}

LammpsExport export_lammps(const CaseSpec& spec, const BuiltCase& built, const fs::path& dir) {
  check_lammps_exportable(spec, built);
  const LatticeModel& model = built.setup.model;
  const SpringArrays& springs = model.springs;
  const std::size_t n_atoms = model.node_count();
  const std::size_t n_bonds = springs.size();
  const double dt = built.setup.dt;
  const std::int64_t steps = built.steps;
  const std::int64_t every = built.history_every;

  LammpsExport result;
  result.atoms = n_atoms;
  result.bonds = n_bonds;
  if (model.kinematics == Kinematics::small) {
    result.notes.push_back(
        "springs.kinematics = \"small\": LAMMPS bonds are finite-kinematics (force along the current line), so "
        "only a springs.kinematics = \"finite\" run of latdem is comparable with this export");
  }

  // Types: one per distinct mass, one per distinct (K, L).
  const Classes mass_types = classify(model.mass);
  const Classes k_classes = classify(springs.stiffness_normal);
  const Classes l_classes = classify(springs.rest_length);
  std::vector<std::pair<std::size_t, std::size_t>> bond_keys(n_bonds);
  for (std::size_t e = 0; e < n_bonds; ++e) bond_keys[e] = {k_classes.of[e], l_classes.of[e]};
  const auto bond_types = number_types(bond_keys);
  result.per_atom_masses = mass_types.value.size() > kMaxAtomTypes;
  result.atom_types = result.per_atom_masses ? 1 : mass_types.value.size();
  result.bond_types = bond_types.key.size();

  // Couplings: one angle per non-zero M_kl, one angle type per distinct (M, L_k, L_l).
  const TriangleCouplingTerms& couplings = model.couplings;
  std::vector<Angle> angles;
  std::vector<double> angle_coupling;                     // M of each angle, in `angles`' order
  std::vector<std::array<std::size_t, 2>> angle_lengths;  // the L classes of its two bonds
  {
    for (std::size_t t = 0; t < couplings.size(); ++t) {
      for (int p = 0; p < 3; ++p) {
        const double m = couplings.coupling[3 * t + p];
        if (m == 0.0) continue;  // no energy, no force: no angle
        const SpringId a = couplings.springs[3 * t + p], b = couplings.springs[3 * t + (p + 1) % 3];
        // The shared vertex j: a = (i, j), b = (j, k) in some orientation.
        const NodeId ai = springs.node_i[a], aj = springs.node_j[a], bi = springs.node_i[b], bj = springs.node_j[b];
        Angle angle;
        if (ai == bi || ai == bj) {
          angle = {0, aj, ai, ai == bi ? bj : bi};
        } else if (aj == bi || aj == bj) {
          angle = {0, ai, aj, aj == bi ? bj : bi};
        } else {
          throw std::logic_error(fmt::format("triangle {}: edges {} and {} share no vertex", t, a, b));
        }
        angles.push_back(angle);
        angle_coupling.push_back(m);
        angle_lengths.push_back({l_classes.of[a], l_classes.of[b]});
      }
    }
  }
  const Classes m_classes = classify(angle_coupling);
  // Angles in the order LAMMPS holds them (each with its middle atom, newton_bond on).
  std::vector<std::size_t> angle_order(angles.size());
  for (std::size_t a = 0; a < angles.size(); ++a) angle_order[a] = a;
  std::stable_sort(angle_order.begin(), angle_order.end(),
                   [&](std::size_t a, std::size_t b) { return angles[a].j < angles[b].j; });
  std::vector<std::array<std::size_t, 3>> angle_keys(angles.size());
  for (std::size_t r = 0; r < angles.size(); ++r) {
    const std::size_t a = angle_order[r];
    angle_keys[r] = {m_classes.of[a], angle_lengths[a][0], angle_lengths[a][1]};
  }
  const auto angle_types = number_types(angle_keys);
  {
    std::vector<Angle> sorted(angles.size());
    for (std::size_t r = 0; r < angles.size(); ++r) {
      sorted[r] = angles[angle_order[r]];
      sorted[r].type = angle_types.of[r];
    }
    angles = std::move(sorted);
  }
  result.angles = angles.size();
  result.angle_types = angle_types.key.size();
  const bool with_angles = !angles.empty();
  // The regular lattice's nx where it has rows (BuiltCase::hex_rows), its kind's name where not.
  const bool triangulated = !built.hex_rows;
  if (with_angles) {
    result.notes.push_back(fmt::format(
        "the triangles' couplings are {} class2 angles (bond-bond term only, E = M (r_ij - r1)(r_jk - r2)) of {} "
        "type(s)",
        angles.size(), result.angle_types));
  }
  if (result.per_atom_masses) {
    result.notes.push_back(fmt::format("{} distinct masses: given per atom (fix property/atom rmass), one atom type",
                                       mass_types.value.size()));
  }
  const double max_rest_length = l_classes.value.empty() ? built.spacing : l_classes.value.back();

  // Walls: initial displacement of their atoms and their motion.
  const std::size_t n_walls = built.setup.walls.size();
  std::vector<std::array<ComponentMotion, 2>> motion(n_walls);
  std::vector<Vec2> initial_u(n_atoms);
  std::vector<char> on_wall(n_atoms, 0);
  std::vector<std::int64_t> breaks = {0, steps};
  for (std::size_t w = 0; w < n_walls; ++w) {
    const RigidWall& wall = built.setup.walls[w];
    motion[w] = {component_motion(*wall.ux, dt, steps), component_motion(*wall.uy, dt, steps)};
    for (NodeId n : wall.nodes) {
      initial_u[n] = {motion[w][0].initial, motion[w][1].initial};
      on_wall[n] = 1;
    }
    for (const ComponentMotion& m : motion[w]) {
      if (!m.ramp) continue;
      for (std::int64_t b : {m.end_step - 1, m.end_step})
        if (b > 0 && b < steps) breaks.push_back(b);
    }
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  result.runs = breaks.size() - 1;

  // ---- lattice.data --------------------------------------------------------
  std::string data;
  data.reserve(96 * n_atoms + 48 * n_bonds + 80 * angles.size() + 4096);
  auto d = std::back_inserter(data);
  const char* atom_style = with_angles ? "angle" : "bond";
  if (triangulated) {
    fmt::format_to(
        d,
        "LAMMPS data file (atom_style {}, units si, 2d) written by latdem export lammps: {}, {} lattice, L = {} m\n\n",
        atom_style, spec.source.filename().string(), lattice_kind_name(spec.lattice_kind), num(built.spacing));
  } else {
    fmt::format_to(
        d, "LAMMPS data file (atom_style {}, units si, 2d) written by latdem export lammps: {}, nx = {}, L = {} m\n\n",
        atom_style, spec.source.filename().string(), built.hex_rows->geometry.subdivisions, num(built.spacing));
  }
  if (with_angles) {
    fmt::format_to(d, "{} atoms\n{} bonds\n{} angles\n{} atom types\n{} bond types\n{} angle types\n\n", n_atoms,
                   n_bonds, angles.size(), result.atom_types, result.bond_types, result.angle_types);
  } else {
    fmt::format_to(d, "{} atoms\n{} bonds\n{} atom types\n{} bond types\n\n", n_atoms, n_bonds, result.atom_types,
                   result.bond_types);
  }
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0;
  for (std::size_t n = 0; n < n_atoms; ++n) {
    const Vec2 x = model.reference_position[n] + initial_u[n];
    if (n == 0 || x.x < xlo) xlo = x.x;
    if (n == 0 || x.x > xhi) xhi = x.x;
    if (n == 0 || x.y < ylo) ylo = x.y;
    if (n == 0 || x.y > yhi) yhi = x.y;
  }
  const double pad = max_rest_length;
  fmt::format_to(d, "{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n\n", num(xlo - pad), num(xhi + pad), num(ylo - pad),
                 num(yhi + pad), num(-0.5 * pad), num(0.5 * pad));
  if (!result.per_atom_masses) {
    fmt::format_to(d, "Masses\n\n");
    for (std::size_t t = 0; t < mass_types.value.size(); ++t)
      fmt::format_to(d, "{} {}\n", t + 1, num(mass_types.value[t]));
    fmt::format_to(d, "\n");
  }
  fmt::format_to(d, "Bond Coeffs # harmonic\n\n");
  for (std::size_t t = 0; t < bond_types.key.size(); ++t) {
    // LAMMPS's harmonic bond: E = K_b (r - r0)^2, so K_b = K/2 for the spring's E = K h^2 / 2.
    const auto& [k, l] = bond_types.key[t];
    fmt::format_to(d, "{} {} {}\n", t + 1, num(0.5 * k_classes.value[k]), num(l_classes.value[l]));
  }
  if (with_angles) {
    // class2's bond-bond term E = M (r_ij - r1)(r_jk - r2); its angle and
    // bond-angle coefficients are all 0, set in in.latdem (angle_coeff *).
    fmt::format_to(d, "\nBondBond Coeffs\n\n");
    for (std::size_t t = 0; t < angle_types.key.size(); ++t) {
      const auto& key = angle_types.key[t];
      fmt::format_to(d, "{} {} {} {}\n", t + 1, num(m_classes.value[key[0]]), num(l_classes.value[key[1]]),
                     num(l_classes.value[key[2]]));
    }
  }
  fmt::format_to(d, "\nAtoms # {}\n\n", atom_style);
  for (std::size_t n = 0; n < n_atoms; ++n) {
    const Vec2 x = model.reference_position[n] + initial_u[n];
    fmt::format_to(d, "{} 1 {} {} {} 0\n", n + 1, result.per_atom_masses ? 1 : mass_types.of[n] + 1, num(x.x),
                   num(x.y));
  }
  fmt::format_to(d, "\nBonds\n\n");
  for (std::size_t e = 0; e < n_bonds; ++e) {
    fmt::format_to(d, "{} {} {} {}\n", e + 1, bond_types.of[e], springs.node_i[e] + 1, springs.node_j[e] + 1);
  }
  if (with_angles) {
    fmt::format_to(d, "\nAngles\n\n");
    for (std::size_t a = 0; a < angles.size(); ++a)
      fmt::format_to(d, "{} {} {} {} {}\n", a + 1, angles[a].type, angles[a].i + 1, angles[a].j + 1, angles[a].k + 1);
  }
  if (result.per_atom_masses) {
    // Read by fix property/atom rmass (read_data ... fix latdem_mass NULL PerAtomMasses).
    fmt::format_to(d, "\nPerAtomMasses\n\n");
    for (std::size_t n = 0; n < n_atoms; ++n) fmt::format_to(d, "{} {}\n", n + 1, num(model.mass[n]));
  }

  // ---- in.latdem -----------------------------------------------------------
  std::string in;
  auto o = std::back_inserter(in);
  fmt::format_to(o, "# LAMMPS input written by `latdem export lammps` from {}\n", spec.source.string());
  if (!spec.title.empty()) fmt::format_to(o, "# title: {}\n", spec.title);
  const std::string lattice_text = triangulated ? fmt::format("{} lattice", lattice_kind_name(spec.lattice_kind))
                                                : fmt::format("nx = {}", built.hex_rows->geometry.subdivisions);
  fmt::format_to(o,
                 "# {} atoms (particles) of {} type(s), {} harmonic bonds (springs {}) of {} type(s); {}, L = {} m\n",
                 n_atoms, result.atom_types, n_bonds, spring_model_name(spec.spring_model), result.bond_types,
                 lattice_text, num(built.spacing));
  if (with_angles) {
    fmt::format_to(o, "# {} class2 angles (the triangles' edge couplings, bond-bond term only) of {} type(s)\n",
                   angles.size(), result.angle_types);
  }
  fmt::format_to(
      o,
      "# latdem kinematics: {}{}\n"
      "# Reproduces `latdem run` of the same case: velocity Verlet, dt = {} s, {} steps, walls, loads;\n"
      "# writes lammps-history.txt with the columns of history.csv at step 0, every {} steps and at the last.\n"
      "# Run it in this folder: lmp -in in.latdem (or mpirun -np N lmp -in in.latdem).\n\n",
      case_name(kKinematicsNames, model.kinematics),
      model.kinematics == Kinematics::small ? " (LAMMPS bonds are finite: compare with a finite run only)" : "",
      num(dt), steps, every);
  fmt::format_to(o,
                 "units           si\n"
                 "dimension       2\n"
                 "boundary        s s p\n"
                 "atom_style      {}\n"
                 "atom_modify     sort 0 0.0        # atoms come in lattice order, already local in memory\n"
                 "pair_style      none              # springs only: no pair interactions, no pair neighbour list\n"
                 "bond_style      harmonic          # E = K_b (r - r0)^2, K_b = K/2\n",
                 atom_style);
  if (with_angles) {
    fmt::format_to(o, "angle_style     class2            # bond-bond term only: E = M (r_ij - r1)(r_jk - r2)\n");
  }
  fmt::format_to(o, "special_bonds   lj/coul 1.0 1.0 1.0  # no pair style: no pair is excluded, no 1-3/1-4 lists\n");
  if (result.per_atom_masses) {
    fmt::format_to(o,
                   "# One mass per particle: per-atom masses (rmass), which fix nve and compute ke use; ghost\n"
                   "# atoms need none.\n"
                   "fix             latdem_mass all property/atom rmass ghost no\n"
                   "read_data       lattice.data fix latdem_mass NULL PerAtomMasses\n");
  } else {
    fmt::format_to(o, "read_data       lattice.data\n");
  }
  if (with_angles) {
    fmt::format_to(o,
                   "angle_coeff     * 0.0 0.0 0.0 0.0      # no angle term (theta0 K2 K3 K4)\n"
                   "angle_coeff     * ba 0.0 0.0 0.0 0.0   # no bond-angle term; the bond-bond M, r1, r2 are in "
                   "lattice.data\n");
  }
  fmt::format_to(o,
                 "\n"
                 "# Bonds only: the skin is one spacing (the bond list is rebuilt after an atom has moved L/2),\n"
                 "# and ghost atoms reach every bond partner (LAMMPS asks for at least 1.5 r0 + skin).\n"
                 "neighbor        {} bin\n"
                 "neigh_modify    every 10 delay 0 check yes\n"
                 "comm_modify     cutoff {}\n\n",
                 num(max_rest_length), num(3.0 * max_rest_length));

  // Walls.
  std::vector<std::string> wall_groups;
  for (std::size_t w = 0; w < n_walls; ++w) {
    const RigidWall& wall = built.setup.walls[w];
    const std::string group = fmt::format("wall_{}", w + 1);
    wall_groups.push_back(group);
    fmt::format_to(o, "# wall {}: {} particles, ux {}, uy {}\n", wall.name, wall.nodes.size(),
                   motion_text(motion[w][0]), motion_text(motion[w][1]));
    write_group(in, group, wall.nodes);
  }
  if (n_walls > 0) {
    fmt::format_to(o, "group free subtract all {}\n", fmt::join(wall_groups, " "));
    for (const auto& group : wall_groups) fmt::format_to(o, "velocity {} set 0.0 0.0 0.0\n", group);
  } else {
    fmt::format_to(o, "group free union all\n");
  }
  fmt::format_to(o,
                 "fix integrate free nve           # velocity Verlet on the particles no wall holds\n"
                 "# No fix enforce2d: atoms, bonds and velocities all lie in z = 0, so the z components of\n"
                 "# force and velocity stay exactly 0 (enforce2d would only cost time, about 2.5 %).\n\n"
                 "variable t equal step*dt\n");

  // Loads (not on wall particles: there a load has no effect and is not part of the reaction).
  for (std::size_t l = 0; l < built.setup.loads.size(); ++l) {
    const NodalLoad& load = built.setup.loads[l];
    std::vector<NodeId> nodes;
    for (NodeId n : load.nodes)
      if (!on_wall[n]) nodes.push_back(n);
    if (nodes.empty()) {
      fmt::format_to(o, "# load {}: on wall particles only, which it does not move (as in latdem)\n", load.name);
      continue;
    }
    const std::string id = fmt::format("load_{}", l + 1);
    fmt::format_to(o, "# load {}: ({}, {}) N per particle on {} particles\n", load.name, num(load.force_per_node.x),
                   num(load.force_per_node.y), nodes.size());
    write_group(in, id, nodes);
    if (load.factor.kind == TimeFunction::Kind::constant) {
      const Vec2 f = load.factor.value0 * load.force_per_node;
      fmt::format_to(o, "fix {0} {0} addforce {1} {2} 0.0\n", id, num(f.x), num(f.y));
    } else {
      fmt::format_to(o, "variable {}_factor equal \"{}\"\n", id, time_function_formula(load.factor));
      fmt::format_to(o, "variable {0}_fx equal v_{0}_factor*{1}\nvariable {0}_fy equal v_{0}_factor*{2}\n", id,
                     term(load.force_per_node.x), term(load.force_per_node.y));
      fmt::format_to(o, "fix {0} {0} addforce v_{0}_fx v_{0}_fy 0.0\n", id);
    }
  }

  // Observed quantities, named as in history.csv.
  std::vector<std::string> columns = {"step", "time"};
  std::vector<std::string> values = {"$(step)", "$(v_t:%.17g)"};
  fmt::format_to(o,
                 "\n# Observed as in history.csv: probe displacements x - X, wall reactions (sum of the bond\n"
                 "# forces on the wall's atoms; no fix changes their forces), kinetic energy of the free atoms,\n"
                 "# bond energy.\n");
  for (std::size_t p = 0; p < built.probes.size(); ++p) {
    const Probe& probe = built.probes[p];
    const Vec2 x0 = model.reference_position[probe.node];
    fmt::format_to(o, "variable p{0}_ux equal x[{1}]-{2}   # probe {3} = particle {4}\n", p + 1, probe.node + 1,
                   term(x0.x), probe.name, probe.node);
    fmt::format_to(o, "variable p{0}_uy equal y[{1}]-{2}\n", p + 1, probe.node + 1, term(x0.y));
    columns.push_back(probe.name + "_ux");
    columns.push_back(probe.name + "_uy");
    values.push_back(fmt::format("$(v_p{}_ux:%.17g)", p + 1));
    values.push_back(fmt::format("$(v_p{}_uy:%.17g)", p + 1));
  }
  for (std::size_t w = 0; w < n_walls; ++w) {
    fmt::format_to(o, "variable w{0}_Rx equal fcm({1},x)   # wall {2}\nvariable w{0}_Ry equal fcm({1},y)\n", w + 1,
                   wall_groups[w], built.setup.walls[w].name);
    columns.push_back(built.setup.walls[w].name + "_Rx");
    columns.push_back(built.setup.walls[w].name + "_Ry");
    values.push_back(fmt::format("$(v_w{}_Rx:%.17g)", w + 1));
    values.push_back(fmt::format("$(v_w{}_Ry:%.17g)", w + 1));
  }
  fmt::format_to(o, "compute ke_free free ke\ncompute pe_bond all pe bond{}\n", with_angles ? " angle" : "");
  columns.emplace_back("kinetic_energy");
  columns.emplace_back("elastic_energy");
  values.emplace_back("$(c_ke_free:%.17g)");
  values.emplace_back("$(c_pe_bond:%.17g)");
  const std::string row = fmt::format("{}", fmt::join(values, " "));
  // The next history step after `step`: the next multiple of `every`, or the last step.
  const std::string next = fmt::format("(floor(step/{0})+1)*{0}", every);
  fmt::format_to(o, "variable next_row equal \"{0}-({0}>{1})*(step<{1})*({0}-{1})\"\n", next, steps);
  fmt::format_to(o,
                 "thermo_style custom step time c_ke_free c_pe_bond\n"
                 "thermo 0                         # at the first and last step of each run only\n"
                 "timestep {}\n\n",
                 num(dt));
  // Step 0 comes from a fix print that prints at the setup of `run 0`, the
  // later rows from one that prints on the steps next_row names (it never
  // prints at a run's setup, so a split run gives no duplicate rows).
  fmt::format_to(o,
                 "fix history_start all print 1 \"{0}\" file lammps-history.txt screen no title \"# {1}\"\n"
                 "run 0 post no\n"
                 "unfix history_start\n"
                 "fix history all print v_next_row \"{0}\" append lammps-history.txt screen no &\n"
                 "    title \"# rows every {2} steps from here, and at the last step, {3}\"\n",
                 row, fmt::join(columns, " "), every, steps);

  // The run, split where a wall's velocity changes.
  std::vector<Vec2> wall_velocity(n_walls);  // as LAMMPS has it: 0 until a fix move starts
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    const std::int64_t a = breaks[s], b = breaks[s + 1];
    fmt::format_to(o, "\n# steps {} to {}\n", a, b);
    for (std::size_t w = 0; w < n_walls; ++w) {
      const Vec2 v = {motion[w][0].velocity_into_step(a + 1, dt), motion[w][1].velocity_into_step(a + 1, dt)};
      const Vec2 was = wall_velocity[w];
      if (v.x == was.x && v.y == was.y) continue;
      const std::string& name = built.setup.walls[w].name;
      if (was.x != 0.0 || was.y != 0.0) fmt::format_to(o, "unfix move_{}\n", w + 1);
      if (v.x != 0.0 || v.y != 0.0) {
        fmt::format_to(o, "fix move_{} {} move linear {} {} 0.0   # wall {}\n", w + 1, wall_groups[w], num(v.x),
                       num(v.y), name);
      } else {
        fmt::format_to(o, "velocity {} set 0.0 0.0 0.0   # wall {} held from here on\n", wall_groups[w], name);
      }
      wall_velocity[w] = v;
    }
    fmt::format_to(o, "run {}\n", b - a);
  }

  const std::vector<std::string>& outputs = lammps_export_output_names();
  prepare_output_dir(dir, "in.latdem", outputs);
  result.data_file = dir / "lattice.data";
  result.input_file = dir / "in.latdem";
  result.history_file = dir / "lammps-history.txt";
  write_file_atomically(result.data_file, data);
  write_file_atomically(result.input_file, in);
  return result;
}

}  // namespace latdem::io
