#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/case/case_table.hpp"
#include "latdem_io/case/toml_reader.hpp"
#include "latdem_io/parts/initial_velocity_part.hpp"
#include "latdem_io/parts/lattice_part.hpp"
#include "latdem_io/parts/load_part.hpp"
#include "latdem_io/parts/wall_part.hpp"

namespace latdem::io {

bool is_identifier(std::string_view name) {
  return !name.empty() &&
         std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-'; });
}

KeyOrigin origin_of(TableReader& r, std::string_view key) {
  return {r.sources().where(r.node(key), r.key_path(key)), r.key_path(key)};
}

void require_positive(TableReader& r, std::string_view key, double value) {
  if (!(value > 0.0)) r.fail(key, fmt::format("must be > 0, got {}", value));
}

namespace {

// ---- --set overrides --------------------------------------------------------

struct PathSegment {
  std::string key;
  std::optional<std::size_t> index;  ///< "walls[1]" -> key walls, index 1
};

std::vector<PathSegment> split_key_path(const std::string& path, const std::string& where) {
  std::vector<PathSegment> segments;
  std::stringstream in(path);
  std::string part;
  while (std::getline(in, part, '.')) {
    PathSegment seg;
    const auto bracket = part.find('[');
    if (bracket != std::string::npos) {
      const auto close = part.find(']', bracket);
      const std::string digits = part.substr(bracket + 1, close == std::string::npos ? 0 : close - bracket - 1);
      if (close != part.size() - 1 || digits.empty() ||
          !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); })) {
        throw CaseError(where, path, "bad array index: write name[N] with N counted from 0");
      }
      seg.index = std::stoul(digits);
      part = part.substr(0, bracket);
    }
    if (part.empty()) throw CaseError(where, path, "empty key in key path");
    seg.key = part;
    segments.push_back(std::move(seg));
  }
  if (segments.empty()) throw CaseError(where, path, "empty key path");
  return segments;
}

void apply_override(toml::table& root, const std::string& text, SourceNames& sources) {
  const std::string where = "--set " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw CaseError(where, "", "expected key=value, e.g. --set material.poisson_ratio=0.25");
  std::string path = text.substr(0, eq);
  path.erase(std::remove_if(path.begin(), path.end(), [](unsigned char c) { return std::isspace(c); }), path.end());
  const std::string value_text = text.substr(eq + 1);

  // A value that is not TOML (k2, auto, results/run-1) is taken as a string.
  toml::table parsed;
  try {
    parsed = toml::parse("value = " + value_text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{};
    parsed.insert("value", value_text);
  }
  const toml::node& value = *parsed.get("value");

  const auto segments = split_key_path(path, where);
  toml::table* table = &root;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const PathSegment& seg = segments[s];
    const bool last = s + 1 == segments.size();
    if (seg.index) {
      auto* array = table->get_as<toml::array>(seg.key);
      if (array == nullptr || *seg.index >= array->size()) {
        throw CaseError(
            where, path,
            fmt::format("'{}' has no element [{}] (it has {})", seg.key, *seg.index, array ? array->size() : 0));
      }
      if (last) {
        array->replace(array->begin() + static_cast<std::ptrdiff_t>(*seg.index), value);
        break;
      }
      table = array->get_as<toml::table>(*seg.index);
      if (table == nullptr) throw CaseError(where, path, fmt::format("'{}[{}]' is not a table", seg.key, *seg.index));
      continue;
    }
    if (last) {
      table->insert_or_assign(seg.key, value);
      break;
    }
    toml::node* next = table->get(seg.key);
    if (next == nullptr) {
      table->insert(seg.key, toml::table{});
      next = table->get(seg.key);
    }
    if (!next->is_table()) throw CaseError(where, path, fmt::format("'{}' is not a table", seg.key));
    table = next->as_table();
  }
  // Canonical form, as TableReader writes key paths: a.b[1].c
  std::string canonical;
  for (const auto& seg : segments) {
    if (!canonical.empty()) canonical += '.';
    canonical += seg.key;
    if (seg.index) canonical += fmt::format("[{}]", *seg.index);
  }
  sources.add_override(canonical, text);
}

// ---- sections -----------------------------------------------------------------

/// The points of an array of [x, y] arrays (a polygon's vertices).
std::vector<Vec2> read_points(TableReader& r, std::string_view key) {
  const toml::array* a = r.optional_array(key);
  if (a == nullptr) r.fail("", fmt::format("missing key '{}' (an array of [x, y] points)", key));
  std::vector<Vec2> points;
  for (const auto& v : *a) {
    const auto* xy = v.as_array();
    const auto x = xy != nullptr && xy->size() == 2 ? as_number(*xy->get(0)) : std::nullopt;
    const auto y = xy != nullptr && xy->size() == 2 ? as_number(*xy->get(1)) : std::nullopt;
    if (!x || !y || !std::isfinite(*x) || !std::isfinite(*y))
      r.fail(key, fmt::format("point {} is not an array of two finite numbers [x, y]", points.size()));
    points.push_back({*x, *y});
  }
  return points;
}

/// [domain]: [[domain.parts]] added to or cut from one another in order.
void read_domain(TableReader& root, CaseSpec& c) {
  const toml::table* t = root.optional_table(keys::domain.name);
  if (t == nullptr) return;
  TableReader d(*t, std::string(keys::domain.name), root.sources());
  Domain domain;
  for_each_table_in_array(d, keys::parts.name, [&](TableReader& r) {
    DomainPrimitive p;
    p.name = r.path();
    if (!r.has(keys::part_kind.name))
      r.fail("", "missing key 'kind' (\"polygon\", \"rectangle\", \"disc\" or \"notch\")");
    const std::string kind = r.choice(keys::part_kind.name, {"polygon", "rectangle", "disc", "notch"}, "polygon");
    p.cut = r.optional_boolean(keys::part_cut.name).value_or(false);
    if (kind == "polygon") {
      p.kind = DomainPrimitive::Kind::polygon;
      p.vertices = read_points(r, keys::part_vertices.name);
      if (p.vertices.size() < 3)
        r.fail(keys::part_vertices.name, fmt::format("a polygon needs at least 3 vertices, got {}", p.vertices.size()));
    } else if (kind == "rectangle") {
      p.kind = DomainPrimitive::Kind::rectangle;
      p.min = r.point(keys::part_min.name);
      p.max = r.point(keys::part_max.name);
      if (!(p.min.x < p.max.x && p.min.y < p.max.y)) r.fail(keys::part_max.name, "must be above and right of 'min'");
    } else if (kind == "disc") {
      p.kind = DomainPrimitive::Kind::disc;
      p.centre = r.point(keys::part_centre.name);
      p.radius = r.number(keys::part_radius.name);
      require_positive(r, keys::part_radius.name, p.radius);
    } else {
      p.kind = DomainPrimitive::Kind::notch;
      p.from = r.point(keys::part_from.name);
      p.to = r.point(keys::part_to.name);
      if (norm(p.to - p.from) == 0.0) r.fail(keys::part_to.name, "a notch needs 'to' apart from 'from'");
      p.width = r.number(keys::part_width.name);
      require_positive(r, keys::part_width.name, p.width);
    }
    if (domain.parts.empty() && p.cut)
      r.fail(keys::part_cut.name, "the first part must add to the domain (cut = false)");
    // A part an override changed is that override's to answer for.
    std::string where = origin_of(r, keys::part_kind.name).where;
    for (const CaseKey& key :
         {keys::part_kind, keys::part_cut, keys::part_vertices, keys::part_min, keys::part_max, keys::part_centre,
          keys::part_radius, keys::part_from, keys::part_to, keys::part_width}) {
      if (!r.has(key.name)) continue;
      if (std::string w = origin_of(r, key.name).where; w.starts_with("--set")) {
        where = std::move(w);
        break;
      }
    }
    c.domain_part_where.push_back(std::move(where));
    domain.parts.push_back(std::move(p));
  });
  if (domain.parts.empty()) d.fail(keys::parts.name, "expected at least one [[domain.parts]]");
  c.domain_origin = origin_of(d, keys::parts.name);
  d.finish();
  // The bounding box of what is added: the specimen's length scale.
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -1.0 * lo;
  const auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (const auto& p : domain.parts) {
    if (p.cut) continue;
    switch (p.kind) {
      case DomainPrimitive::Kind::polygon:
        for (const Vec2 v : p.vertices) grow(v);
        break;
      case DomainPrimitive::Kind::rectangle:
        grow(p.min);
        grow(p.max);
        break;
      case DomainPrimitive::Kind::disc:
        grow(p.centre - Vec2{p.radius, p.radius});
        grow(p.centre + Vec2{p.radius, p.radius});
        break;
      case DomainPrimitive::Kind::notch:
        grow(p.from);
        grow(p.to);
        break;
    }
  }
  c.lower_left = lo;
  c.length = hi.x - lo.x;
  c.height = hi.y - lo.y;
  if (!(c.length > 0.0 && c.height > 0.0)) d.fail(keys::parts.name, "the parts that add to the domain enclose no area");
  c.domain = std::move(domain);
}

/// Whether the case's lattice is a mesh file, whose nodes are the specimen's shape.
bool shape_from_mesh_file(const toml::table& root) {
  const toml::table* lattice = root[keys::lattice.name].as_table();
  return lattice != nullptr &&
         (*lattice)[keys::lattice_kind.name].value<std::string>() == case_name(kLatticeKindNames, LatticeKind::mesh) &&
         lattice->contains(keys::file.name);
}

/// `lattice.kind = "K"` as a message names a triangulated lattice, with
/// what puts a hex lattice off its fast path.
std::string lattice_words(const CaseSpec& c) {
  return fmt::format("lattice.kind = \"{}\"{}", case_name(kLatticeKindNames, c.lattice_kind),
                     c.lattice_kind != LatticeKind::hex ? ""
                     : c.domain                         ? " on a [domain]"
                                                        : " at an angle");
}

void read_plate(TableReader& root, CaseSpec& c, bool shape_from_mesh) {
  TableReader r(root.table(keys::plate.name), std::string(keys::plate.name), root.sources());
  if (shape_from_mesh) {
    for (const std::string_view key : {keys::length.name, keys::height.name}) {
      if (r.has(key)) r.fail(key, "a mesh file (lattice.file) is the specimen's shape: give plate.thickness only");
    }
    c.thickness = r.number(keys::thickness.name);
    require_positive(r, keys::thickness.name, c.thickness);
    r.finish();
    return;
  }
  if (c.domain) {
    // The shape is the domain's: a length and height here would be ignored.
    for (const std::string_view key : {keys::length.name, keys::height.name}) {
      if (r.has(key)) r.fail(key, "with a [domain] the specimen's shape is the domain's: give plate.thickness only");
    }
    c.thickness = r.number(keys::thickness.name);
    require_positive(r, keys::thickness.name, c.thickness);
    r.finish();
    return;
  }
  c.length = r.number(keys::length.name);
  require_positive(r, keys::length.name, c.length);
  c.height = r.number(keys::height.name);
  require_positive(r, keys::height.name, c.height);
  c.thickness = r.number(keys::thickness.name);
  require_positive(r, keys::thickness.name, c.thickness);
  r.finish();
}

}  // namespace

double read_lattice_length(TableReader& r, CaseSpec& c, std::string_view key, const char* missing, const char* shape) {
  const std::optional<double> value = r.optional_number(key);
  if (!value) r.fail("", missing);
  require_positive(r, key, *value);
  if (*value > std::min(c.length, c.height) / 2) {
    r.fail(key, fmt::format("must be at most half the {}'s smaller side, {} m, got {} m", shape,
                            std::min(c.length, c.height) / 2, *value));
  }
  c.spacing = value;
  c.lattice_origin = origin_of(r, key);
  return *value;
}

namespace {

void read_lattice(TableReader& root, CaseSpec& c) {
  TableReader r(root.table(keys::lattice.name), std::string(keys::lattice.name), root.sources());
  const std::string kind = r.choice(keys::lattice_kind.name, case_names(kLatticeKindNames), "hex");
  c.lattice_kind = case_value(kLatticeKindNames, kind);
  if (const auto bands = r.optional_integer(keys::bands.name)) {
    if (*bands < 1 || *bands > 100'000'000)
      r.fail(keys::bands.name, fmt::format("must be an integer in [1, 1e8], got {}", *bands));
    c.bands = static_cast<int>(*bands);
  }
  if (c.lattice_kind == LatticeKind::hex) {
    if (const auto angle = r.optional_number(keys::angle.name)) {
      if (!std::isfinite(*angle))
        r.fail(keys::angle.name, fmt::format("must be a finite angle in degrees, got {}", *angle));
      c.lattice_angle = *angle;
    }
  } else {
    for (const std::string_view key : {keys::angle.name, keys::origin.name})
      if (r.has(key)) r.fail(key, fmt::format("only a hex lattice has an angle and an origin node, not \"{}\"", kind));
  }
  if (c.lattice_kind != LatticeKind::random && r.has(keys::lattice_seed.name))
    r.fail(keys::lattice_seed.name, fmt::format("only a random lattice has a seed, not \"{}\"", kind));
  if (c.lattice_kind != LatticeKind::mesh) {
    for (const std::string_view key : {keys::file.name, keys::element_size.name})
      if (r.has(key)) r.fail(key, fmt::format("only a mesh lattice (lattice.kind = \"mesh\") has lattice.{}", key));
  }
  const bool triangulated = is_triangulated(c);
  if (triangulated) {
    // No rows, and masses from the triangles: the regular lattice's keys do not apply.
    if (c.lattice_kind != LatticeKind::hex) {
      for (const std::string_view key : {keys::subdivisions.name, keys::rows.name}) {
        if (r.has(key))
          r.fail(key, fmt::format(
                          "a {} lattice (lattice.kind = \"{}\") has no rows: give lattice.{}", kind, kind,
                          c.lattice_kind == LatticeKind::mesh ? "file or lattice.element_size" : keys::spacing.name));
      }
    }
    if (c.lattice_kind == LatticeKind::mesh && r.has(keys::spacing.name))
      r.fail(keys::spacing.name, "a mesh lattice's spacing is its mesh's: give lattice.element_size to set it");
    if (r.has(keys::boundary.name) &&
        case_value(kBoundaryNames, r.choice(keys::boundary.name, case_names(kBoundaryNames), "consistent")) ==
            BoundaryTreatment::paper) {
      r.fail(keys::boundary.name,
             "this lattice's masses are a third of each of a particle's triangles (\"consistent\"); "
             "\"paper\" is the regular lattice's uniform hexagon mass on [plate]'s rectangle");
    }
    c.boundary = BoundaryTreatment::consistent;
    lattice_part(c).read(r, c);
    r.finish();
    return;
  }
  if (r.has(keys::origin.name))
    r.fail(keys::origin.name, "the hex lattice on [plate] at angle 0 starts at (0, 0); give lattice.angle");
  const auto nx = r.optional_integer(keys::subdivisions.name);
  c.spacing = r.optional_number(keys::spacing.name);
  if (const auto rows = r.optional_integer(keys::rows.name)) {
    if (*rows < 2 || *rows > 100'000'000)
      r.fail(keys::rows.name, fmt::format("must be an integer in [2, 1e8], got {}", *rows));
    c.rows = static_cast<int>(*rows);
  }
  c.boundary = case_value(kBoundaryNames, r.choice(keys::boundary.name, case_names(kBoundaryNames), "paper"));
  if (nx && c.spacing) r.fail(keys::spacing.name, "give either lattice.subdivisions or lattice.spacing, not both");
  if (!nx && !c.spacing) r.fail("", "missing key: give lattice.subdivisions (nx) or lattice.spacing (L, m)");
  if (nx) {
    if (*nx < 2 || *nx > 100'000'000)
      r.fail(keys::subdivisions.name, fmt::format("must be an integer in [2, 1e8], got {}", *nx));
    c.subdivisions = static_cast<int>(*nx);
    c.lattice_origin = origin_of(r, keys::subdivisions.name);
  } else {
    require_positive(r, keys::spacing.name, *c.spacing);
    if (c.length / *c.spacing < 2.0 - 1e-9)
      r.fail(keys::spacing.name,
             fmt::format("must be at most plate.length / 2 = {} m, got {} m", c.length / 2, *c.spacing));
    c.lattice_origin = origin_of(r, keys::spacing.name);
  }
  r.finish();
}

void read_material(TableReader& root, CaseSpec& c) {
  TableReader r(root.table(keys::material.name), std::string(keys::material.name), root.sources());
  Material& m = c.material;
  m.youngs_modulus = r.number(keys::youngs_modulus.name);
  require_positive(r, keys::youngs_modulus.name, m.youngs_modulus);
  m.poisson_ratio = r.number(keys::poisson_ratio.name);
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    r.fail(keys::poisson_ratio.name, fmt::format("must be in (-1, 0.5), got {}", m.poisson_ratio));
  c.poisson_origin = origin_of(r, keys::poisson_ratio.name);
  m.density = r.number(keys::density.name);
  require_positive(r, keys::density.name, m.density);
  m.plane = case_value(kPlaneNames, r.choice(keys::plane.name, case_names(kPlaneNames), "stress"));
  m.thickness = c.thickness;
  r.finish();
}

void read_springs(TableReader& root, CaseSpec& c) {
  static const toml::table empty;
  const toml::table* t = root.optional_table(keys::springs.name);
  TableReader r(t ? *t : empty, std::string(keys::springs.name), root.sources());
  std::vector<std::string> names;
  for (const auto& m : spring_models()) names.emplace_back(m.name);
  // The default is the law the lattice needs: k1 is calibrated on the
  // regular lattice's rows alone; any other lattice takes the per-triangle law
  // that gives the material's E and nu on it.
  c.spring_model_defaulted = !r.has(keys::model.name);
  c.spring_model =
      *find_spring_model(r.choice(keys::model.name, names, is_triangulated(c) ? "triangle_springs" : "k1"));
  c.spring_origin = origin_of(r, keys::model.name);
  c.kinematics = case_value(kKinematicsNames, r.choice(keys::kinematics.name, case_names(kKinematicsNames), "small"));
  // The FEM reference has no springs: their limits do not apply to it.
  if (c.solver == Solver::fem) {
    r.finish();
    return;
  }
  if (is_triangulated(c) && !is_per_triangle(c.spring_model)) {
    r.fail(keys::model.name,
           fmt::format("\"{}\" is calibrated for the regular lattice's rows on [plate]'s rectangle; on "
                       "{} use \"triangle_springs\" (docs/theory.md)",
                       spring_model_name(c.spring_model), lattice_words(c)));
  }
  if (auto why = spring_model_refusal(c.spring_model, c.material)) {
    throw CaseError(c.spring_origin.where, r.key_path(keys::model.name),
                    *why + fmt::format(" [material.poisson_ratio at {}]", c.poisson_origin.where));
  }
  if (c.spring_model == SpringModel::normal_shear && c.kinematics == Kinematics::finite) {
    r.fail(keys::kinematics.name,
           "\"finite\" is not defined for springs.model = \"normal_shear\" (its shear spring is measured "
           "against fixed directions, so a rigid rotation would load it); use \"small\"");
  }
  if (c.solver == Solver::statics && c.kinematics == Kinematics::finite) {
    r.fail(keys::kinematics.name,
           "solver = \"static\" solves the small-kinematics equilibrium: use \"small\", or solver = \"dem\" for "
           "finite rotations");
  }
  r.finish();
}

void read_time(TableReader& root, CaseSpec& c) {
  TableReader r(root.table(keys::time.name), std::string(keys::time.name), root.sources());
  c.dt_origin = origin_of(r, keys::dt.name);
  const toml::node* dt = r.node(keys::dt.name);
  if (dt == nullptr) r.fail("", "missing key 'time.dt' (seconds, or \"auto\")");
  if (const auto* s = dt->as_string()) {
    if (s->get() != "auto")
      r.fail(keys::dt.name, fmt::format("expected a time step in seconds or \"auto\", got \"{}\"", s->get()));
  } else {
    c.dt = r.number(keys::dt.name);
    require_positive(r, keys::dt.name, *c.dt);
  }
  if (auto safety = r.optional_number(keys::safety.name)) {
    if (!(*safety > 0.0 && *safety <= 1.0))
      r.fail(keys::safety.name, fmt::format("must be in (0, 1], got {}", *safety));
    if (c.dt) r.fail(keys::safety.name, "applies to time.dt = \"auto\" only; remove it or set dt = \"auto\"");
    c.dt_safety = *safety;
  }
  c.steps = r.optional_integer(keys::steps.name);
  c.end_time = r.optional_number(keys::end_time.name);
  if (c.steps && c.end_time) r.fail(keys::end_time.name, "give either time.steps or time.end_time, not both");
  if (!c.steps && !c.end_time) r.fail("", "missing key: give time.steps or time.end_time (s)");
  if (c.steps && (*c.steps < 1 || *c.steps > 1'000'000'000'000LL))
    r.fail(keys::steps.name, fmt::format("must be in [1, 1e12], got {}", *c.steps));
  if (c.end_time) require_positive(r, keys::end_time.name, *c.end_time);
  c.damping = r.optional_number(keys::damping.name).value_or(0.0);
  if (c.damping < 0.0) r.fail(keys::damping.name, fmt::format("must be >= 0 (1/s), got {}", c.damping));
  if (c.solver == Solver::statics && c.damping != 0.0)
    r.fail(keys::damping.name,
           fmt::format("solver = \"static\" has no velocities to damp: remove it (got {} 1/s)", c.damping));
  r.finish();
}

void read_fracture(TableReader& root, CaseSpec& c) {
  const toml::table* t = root.optional_table(keys::fracture.name);
  if (t == nullptr) return;
  TableReader r(*t, std::string(keys::fracture.name), root.sources());
  FractureSpec& f = c.fracture;
  f.enabled = true;
  StrengthSpec& s = f.strength;
  f.softening = case_value(kSofteningNames, r.choice(keys::softening.name, case_names(kSofteningNames), "none"));
  f.fracture_energy = r.optional_number(keys::fracture_energy.name);
  f.softening_length = r.optional_number(keys::softening_length.name);
  if (r.has(keys::criterion.name)) {
    f.criterion = case_value(kCriterionNames, r.choice(keys::criterion.name, case_names(kCriterionNames), "spring"));
    f.criterion_origin = origin_of(r, keys::criterion.name);
  }
  f.compressive_strength = r.optional_number(keys::compressive_strength.name);
  if (f.compressive_strength) {
    f.compressive_origin = origin_of(r, keys::compressive_strength.name);
    require_positive(r, keys::compressive_strength.name, *f.compressive_strength);
  }
  if (const auto phi = r.optional_number(keys::friction_angle.name)) {
    if (!f.compressive_strength)
      r.fail(keys::friction_angle.name, "applies with fracture.compressive_strength (Pa) only: the cap it shapes");
    if (!(*phi >= 0.0 && *phi < 90.0))
      r.fail(keys::friction_angle.name, fmt::format("must be in [0, 90) degrees, got {}", *phi));
    f.friction_angle = *phi;
  }
  if (const auto teeth = r.optional_integer(keys::teeth.name)) {
    if (!(*teeth >= 2 && *teeth <= 1000))
      r.fail(keys::teeth.name, fmt::format("must be an integer in [2, 1000] (one tooth would break each spring at "
                                           "its onset), got {}",
                                           *teeth));
    f.teeth = static_cast<int>(*teeth);
    f.teeth_origin = origin_of(r, keys::teeth.name);
  }
  // The strength, as sigma_0 (R = sigma_0 A_eff) or as f_t (R = K l f_t / E'): one of them, if any.
  const bool spring_strength = r.has(keys::strength.name), tensile = r.has(keys::tensile_strength.name);
  if (spring_strength && tensile) {
    r.fail(keys::tensile_strength.name,
           "give fracture.strength (sigma_0, Pa) or fracture.tensile_strength (f_t, Pa), not both");
  }
  const auto read_strength = [&] {
    const CaseKey& key = tensile ? keys::tensile_strength : keys::strength;
    f.tensile = tensile;
    f.origin = origin_of(r, key.name);
    s.mean = r.number(key.name);
    require_positive(r, key.name, s.mean);
  };
  if (f.softening != Softening::none) {
    // The strength is the peak; G_F or a length says how far past it the spring softens.
    const char* curve = case_name(kSofteningNames, f.softening);
    f.softening_origin = origin_of(r, keys::softening.name);
    if (!spring_strength && !tensile) {
      r.fail("", fmt::format("missing key 'fracture.strength' or 'fracture.tensile_strength' (Pa): "
                             "fracture.softening = \"{}\" needs the strength at which springs start to soften",
                             curve));
    }
    if (f.softening != Softening::linear && f.softening_length) {
      r.fail(keys::softening_length.name,
             fmt::format("applies to fracture.softening = \"linear\" only; the \"{}\" curve is set by "
                         "fracture.fracture_energy (J/m^2)",
                         curve));
    }
    read_strength();
    if (f.fracture_energy && f.softening_length) {
      r.fail(keys::softening_length.name,
             "give fracture.fracture_energy (J/m^2) or fracture.softening_length (m), not both");
    }
    if (!f.fracture_energy && !f.softening_length) {
      r.fail("", fmt::format("missing key 'fracture.fracture_energy' (J/m^2){}: fracture.softening = \"{}\" "
                             "needs the energy its springs take as they soften",
                             f.softening == Softening::linear ? " or 'fracture.softening_length' (m)" : "", curve));
    }
    if (f.fracture_energy) require_positive(r, keys::fracture_energy.name, *f.fracture_energy);
    if (f.softening_length && !(*f.softening_length > 0.0 && std::isfinite(*f.softening_length))) {
      r.fail(keys::softening_length.name,
             fmt::format("must be > 0 (m), got {} (a spring that breaks at once is fracture.softening = \"none\")",
                         *f.softening_length));
    }
  } else if (f.softening_length) {
    r.fail(keys::softening_length.name, "applies to fracture.softening = \"linear\" only");
  } else if (f.fracture_energy) {
    // A strength (R = sigma_0 A_eff) or a fracture energy (R = sqrt(2 K e)), not both.
    f.origin = origin_of(r, keys::fracture_energy.name);
    if (spring_strength || tensile) {
      r.fail(tensile ? keys::tensile_strength.name : keys::strength.name,
             fmt::format("give fracture.{} (Pa) or fracture.fracture_energy (J/m^2), not both (both only with "
                         "a softening curve: the strength is then the peak)",
                         tensile ? keys::tensile_strength.name : keys::strength.name));
    }
    require_positive(r, keys::fracture_energy.name, *f.fracture_energy);
    s.mean = 1.0;  // the strength factor's distribution about 1
  } else {
    if (!spring_strength && !tensile) {
      // A misspelt one is the likely cause: name it.
      std::string hint;
      for (const auto& [name, node] : *t) {
        const std::string near =
            suggestion(name.str(), {std::string(keys::strength.name), std::string(keys::fracture_energy.name),
                                    std::string(keys::tensile_strength.name)});
        if (!near.empty()) hint = fmt::format("; '{}'{}", name.str(), near);
      }
      r.fail("", fmt::format("missing key 'fracture.strength' (Pa): give it, 'fracture.tensile_strength' (Pa) or "
                             "'fracture.fracture_energy' (J/m^2){}",
                             hint));
    }
    read_strength();
  }
  const StrengthDistribution distribution =
      case_value(kDistributionNames, r.choice(keys::distribution.name, case_names(kDistributionNames), "homogeneous"));
  const auto alpha = r.optional_number(keys::alpha.name);
  const auto sd = r.optional_number(keys::standard_deviation.name);
  const auto modulus = r.optional_number(keys::weibull_modulus.name);
  const auto seed = r.optional_integer(keys::fracture_seed.name);
  const auto only_for = [&](bool given, std::string_view key, std::string_view for_what) {
    if (given) r.fail(key, fmt::format("applies to fracture.distribution = \"{}\" only", for_what));
  };
  if (distribution == StrengthDistribution::homogeneous) {
    s.distribution = StrengthDistribution::homogeneous;
    only_for(alpha.has_value(), keys::alpha.name, "gaussian");
    only_for(sd.has_value(), keys::standard_deviation.name, "gaussian");
    only_for(modulus.has_value(), keys::weibull_modulus.name, "weibull");
  } else if (distribution == StrengthDistribution::gaussian) {
    s.distribution = StrengthDistribution::gaussian;
    only_for(modulus.has_value(), keys::weibull_modulus.name, "weibull");
    if (!alpha) r.fail("", "missing key 'fracture.alpha' (strengths are kept within [(1-alpha), (1+alpha)] strength)");
    if (!(*alpha >= 0.0 && *alpha < 1.0)) r.fail(keys::alpha.name, fmt::format("must be in [0, 1), got {}", *alpha));
    s.alpha = *alpha;
    // Default: the band is +-2 standard deviations (the paper gives none).
    s.standard_deviation = sd.value_or(0.5 * s.alpha * s.mean);
    if (sd && f.fracture_energy && f.softening == Softening::none) {
      r.fail(keys::standard_deviation.name,
             "is in Pa and applies with fracture.strength; with fracture.fracture_energy each spring's capacity "
             "factor has the standard deviation alpha/2");
    }
    if (sd) require_positive(r, keys::standard_deviation.name, *sd);
    if (s.alpha > 0.0 && s.alpha * s.mean < 1e-4 * s.standard_deviation)
      r.fail(keys::alpha.name, "the band (1 +- alpha) strength is too narrow for this standard deviation");
  } else {
    s.distribution = StrengthDistribution::weibull;
    only_for(alpha.has_value(), keys::alpha.name, "gaussian");
    only_for(sd.has_value(), keys::standard_deviation.name, "gaussian");
    if (!modulus) r.fail("", "missing key 'fracture.weibull_modulus' (the Weibull shape m > 0)");
    require_positive(r, keys::weibull_modulus.name, *modulus);
    s.weibull_modulus = *modulus;
  }
  if (seed && *seed < 0) r.fail(keys::fracture_seed.name, fmt::format("must be >= 0, got {}", *seed));
  s.seed = static_cast<std::uint64_t>(seed.value_or(1));
  r.finish();
}

/// `box = { min, max }` or `circle = { centre, radius }` in table r: node
/// sets and weak zones share the form.
struct Region {
  bool box = false;
  Vec2 min, max, centre;
  double radius = 0.0;
};

Region read_region(TableReader& r) {
  const toml::table* box = r.optional_table(keys::defect_box.name);
  const toml::table* circle = r.optional_table(keys::defect_circle.name);
  if ((box != nullptr) == (circle != nullptr)) r.fail("", "give exactly one of 'box' or 'circle'");
  Region g;
  if (box) {
    TableReader rb(*box, r.key_path(keys::defect_box.name), r.sources());
    g.box = true;
    g.min = rb.point("min");
    g.max = rb.point("max");
    if (!(g.min.x <= g.max.x && g.min.y <= g.max.y)) rb.fail("max", "must not be below 'min' in x or y");
    rb.finish();
  } else {
    TableReader rc(*circle, r.key_path(keys::defect_circle.name), r.sources());
    g.centre = rc.point("centre");
    g.radius = rc.number("radius");
    require_positive(rc, "radius", g.radius);
    rc.finish();
  }
  return g;
}

void read_node_sets(TableReader& root, CaseSpec& c) {
  const toml::table* t = root.optional_table(keys::node_sets.name);
  if (t == nullptr) return;
  TableReader r(*t, std::string(keys::node_sets.name), root.sources());
  const auto& builtin = builtin_node_set_names();
  for (auto&& [key, node] : *t) {
    const std::string name(key.str());
    (void)r.node(name);
    NodeSetSpec set;
    set.name = name;
    set.origin = origin_of(r, name);
    if (!is_identifier(name)) r.fail(name, "a node set name may hold only letters, digits, '_' and '-'");
    if (c.mesh && c.mesh->node_groups.contains(name))
      r.fail(name, fmt::format("the mesh file {} already has a physical group named '{}'", c.mesh_file.string(), name));
    if (std::find(builtin.begin(), builtin.end(), name) != builtin.end())
      r.fail(name, fmt::format("'{}' is a built-in node set and cannot be redefined", name));
    if (const auto* s = node.as_string()) {
      const std::string ref = s->get();
      if (ref == "all") {
        set.kind = NodeSetSpec::Kind::all;
      } else if (ref == "boundary") {
        set.kind = NodeSetSpec::Kind::boundary;
      } else if (ref == "left" || ref == "right" || ref == "bottom" || ref == "top") {
        set.kind = NodeSetSpec::Kind::edge;
        set.edge = ref == "left"     ? LatticeEdge::left
                   : ref == "right"  ? LatticeEdge::right
                   : ref == "bottom" ? LatticeEdge::bottom
                                     : LatticeEdge::top;
      } else {
        r.fail(name, fmt::format("'{}' is not one of: {}{}", ref, fmt::join(builtin, ", "), suggestion(ref, builtin)));
      }
    } else if (const auto* part = node.as_table();
               part != nullptr && (part->contains("segment") || part->contains("arc"))) {
      // Parts of the boundary, by geometry.
      TableReader rr(*part, r.key_path(name), root.sources());
      if (part->contains("segment") && part->contains("arc")) rr.fail("", "give exactly one of 'segment' or 'arc'");
      const bool segment = part->contains("segment");
      TableReader rg(rr.table(segment ? "segment" : "arc"), rr.key_path(segment ? "segment" : "arc"), root.sources());
      if (segment) {
        set.kind = NodeSetSpec::Kind::segment;
        set.from = rg.point("from");
        set.to = rg.point("to");
      } else {
        set.kind = NodeSetSpec::Kind::arc;
        set.centre = rg.point("centre");
        set.radius = rg.number("radius");
        require_positive(rg, "radius", set.radius);
        set.from_degrees = rg.number("from_degrees");
        set.to_degrees = rg.number("to_degrees");
        if (!(set.to_degrees >= set.from_degrees))
          rg.fail("to_degrees", fmt::format("must be >= from_degrees = {}, got {}", set.from_degrees, set.to_degrees));
      }
      if (const auto tol = rg.optional_number("tolerance")) {
        require_positive(rg, "tolerance", *tol);
        set.tolerance = *tol;
      }
      rg.finish();
      rr.finish();
    } else if (const auto* region = node.as_table()) {
      TableReader rr(*region, r.key_path(name), root.sources());
      const Region g = read_region(rr);
      set.kind = g.box ? NodeSetSpec::Kind::box : NodeSetSpec::Kind::circle;
      set.box_min = g.min;
      set.box_max = g.max;
      set.centre = g.centre;
      set.radius = g.radius;
      rr.finish();
    } else {
      r.fail(name,
             fmt::format("expected a built-in set name or a table with 'box', 'circle', 'segment' or 'arc', got {}",
                         type_name(node)));
    }
    c.node_sets.push_back(std::move(set));
  }
}

std::vector<std::string> known_node_sets(const CaseSpec& c) {
  std::vector<std::string> names = builtin_node_set_names();
  // A mesh's physical group takes the place of a built-in set of its name
  // (the curve a user drew and called "left" is what they mean by left).
  if (c.mesh)
    for (const auto& [group, nodes] : c.mesh->node_groups)
      if (std::find(names.begin(), names.end(), group) == names.end()) names.push_back(group);
  for (const auto& s : c.node_sets) names.push_back(s.name);
  return names;
}

}  // namespace

std::string read_node_set_ref(TableReader& r, std::string_view key, const CaseSpec& c, std::string_view fallback) {
  const auto known = known_node_sets(c);
  std::string name = fallback.empty() ? r.string(key) : r.optional_string(key).value_or(std::string(fallback));
  if (std::find(known.begin(), known.end(), name) == known.end())
    r.fail(key,
           fmt::format("no node set named '{}'; known: {}{}", name, fmt::join(known, ", "), suggestion(name, known)));
  return name;
}

TimeFunction read_table_function(TableReader& r, std::string_view key, const toml::array& rows) {
  std::vector<double> times, values;
  for (const auto& row : rows) {
    const auto* pair = row.as_array();
    const auto t = pair && pair->size() == 2 ? as_number(*pair->get(0)) : std::nullopt;
    const auto v = pair && pair->size() == 2 ? as_number(*pair->get(1)) : std::nullopt;
    if (!t || !v || !std::isfinite(*t) || !std::isfinite(*v))
      r.fail(key, "expected rows [t, value] of two finite numbers");
    if (!times.empty() && *t <= times.back()) r.fail(key, "times must increase strictly from row to row");
    times.push_back(*t);
    values.push_back(*v);
  }
  if (times.size() < 2) r.fail(key, "needs at least two rows [t, value]");
  if (times.front() < 0.0) r.fail(key, "times must be >= 0");
  return TimeFunction::table(std::move(times), std::move(values));
}

namespace {

/// solver = "static" with [fracture] (sequentially linear analysis, docs/statics.md): brittle springs whose own
/// tension breaks them or softening triangle_springs, the walls and loads in proportion to time, and a [stop].
void refuse_what_sequentially_linear_analysis_lacks(const CaseSpec& c) {
  const std::string fracture(keys::fracture.name);
  if (c.fracture.softening != Softening::none && c.spring_model != SpringModel::triangle_springs)
    throw CaseError(c.fracture.softening_origin.where, fracture + ".softening",
                    fmt::format("solver = \"static\" softens triangle_springs by Rots' saw-tooth; softening \"{}\" "
                                "springs are not there yet: use springs.model = \"triangle_springs\", remove "
                                "fracture.softening, or use solver = \"dem\"",
                                spring_model_name(c.spring_model)));
  if (c.spring_model != SpringModel::k1 && c.spring_model != SpringModel::k2 &&
      c.spring_model != SpringModel::triangle_springs)
    throw CaseError(c.spring_origin.where, "springs.model",
                    fmt::format("solver = \"static\" with [fracture] breaks a spring where its own tension K h reaches "
                                "its capacity: \"k1\", \"k2\" or \"triangle_springs\", not \"{}\"",
                                spring_model_name(c.spring_model)));
  if (!c.stop.any())
    throw CaseError(c.fracture.origin.where, "stop",
                    "a sequentially linear analysis breaks a spring an event and ends at a [stop]: give stop.breaks, "
                    "stop.load_fraction or stop.crack_spans");
  for (std::size_t k = 0; k < c.loads.size(); ++k)
    if (c.loads[k].factor.value(0.0) != 0.0)
      throw CaseError(c.loads[k].origin.where, fmt::format("loads[{}].factor", k),
                      fmt::format("solver = \"static\" with [fracture] scales every load with the walls from "
                                  "nothing: load {} must start at 0 (a table from [0.0, 0.0] that grows in "
                                  "proportion to time), not at {}",
                                  c.loads[k].name, c.loads[k].factor.value(0.0)));
  for (const WallSpec& w : c.walls)
    for (const auto& motion : {w.ux, w.uy})
      if (motion && motion->kind == TimeFunction::Kind::table)
        throw CaseError(w.origin.where, "walls",
                        fmt::format("wall {}: solver = \"static\" with [fracture] scales the end time's displacements, "
                                    "which a table of times does not keep in proportion: give a velocity",
                                    w.name));
}

/// Whether a wall component's prescribed motion ever leaves 0.
bool moves(const std::optional<TimeFunction>& f) {
  if (!f) return false;
  switch (f->kind) {
    case TimeFunction::Kind::constant:
      return f->value0 != 0.0;
    case TimeFunction::Kind::ramp:
      return f->rate != 0.0 && f->end != 0.0;
    case TimeFunction::Kind::table:
      return std::any_of(f->values.begin(), f->values.end(), [](double v) { return v != 0.0; });
  }
  return false;
}

void read_stop(TableReader& root, CaseSpec& c) {
  const toml::table* t = root.optional_table(keys::stop.name);
  if (t == nullptr) return;
  TableReader r(*t, std::string(keys::stop.name), root.sources());
  StopSpec& s = c.stop;
  s.origin = origin_of(root, keys::stop.name);
  if (auto f = r.optional_number(keys::stop_load_fraction.name)) {
    if (!(*f > 0.0 && *f < 1.0)) r.fail(keys::stop_load_fraction.name, fmt::format("must be in (0, 1), got {}", *f));
    s.load_fraction = *f;
  }
  if (auto w = r.optional_string(keys::stop_wall.name)) {
    if (!s.load_fraction) r.fail(keys::stop_wall.name, "names the load of stop.load_fraction: give that too");
    const auto named = std::find_if(c.walls.begin(), c.walls.end(), [&](const WallSpec& x) { return x.name == *w; });
    if (named == c.walls.end()) {
      std::vector<std::string> names;
      for (const WallSpec& x : c.walls) names.push_back("'" + x.name + "'");
      r.fail(keys::stop_wall.name,
             fmt::format("no wall named '{}'; the case's walls: {}", *w,
                         names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
    }
    s.wall = *w;
  } else if (s.load_fraction) {
    const auto moving =
        std::find_if(c.walls.begin(), c.walls.end(), [](const WallSpec& x) { return moves(x.ux) || moves(x.uy); });
    if (moving == c.walls.end())
      r.fail(keys::stop_load_fraction.name,
             "needs a load: no wall of the case moves; name the wall whose reaction is the load with stop.wall");
    s.wall = moving->name;
  }
  if (auto n = r.optional_integer(keys::stop_breaks.name)) {
    if (*n < 1) r.fail(keys::stop_breaks.name, fmt::format("must be >= 1, got {}", *n));
    s.breaks = *n;
  }
  s.crack_spans = r.optional_boolean(keys::stop_crack_spans.name).value_or(false);
  if (s.any() && !c.fracture.enabled)
    throw CaseError(s.origin.where, std::string(keys::stop.name),
                    "ends a run that breaks: the case has no [fracture], so nothing can fail; remove [stop] or add "
                    "[fracture]");
  r.finish();
}

void read_defects(TableReader& root, CaseSpec& c) {
  for_each_table_in_array(root, keys::defects.name, [&](TableReader& r) {
    DefectSpec d;
    const std::string kind = r.choice(keys::defect_kind.name, {"hole", "slit", "weak_zone"}, "");
    d.origin = origin_of(r, keys::defect_kind.name);
    if (kind == "hole") {
      d.kind = DefectSpec::Kind::hole;
      d.centre = r.point(keys::defect_centre.name);
      d.radius = r.number(keys::defect_radius.name);
      require_positive(r, keys::defect_radius.name, d.radius);
    } else if (kind == "slit") {
      if (c.solver == Solver::fem) r.fail(keys::defect_kind.name, "a slit cuts springs; the FEM reference has none");
      d.kind = DefectSpec::Kind::slit;
      d.from = r.point(keys::defect_from.name);
      d.to = r.point(keys::defect_to.name);
      if (norm(d.to - d.from) == 0.0) r.fail(keys::defect_to.name, "the slit's ends coincide");
    } else {
      d.kind = DefectSpec::Kind::weak_zone;
      if (!c.fracture.enabled)
        r.fail(keys::defect_kind.name, "a weak zone needs a [fracture] table (it scales strengths)");
      const Region g = read_region(r);
      d.box = g.box;
      d.box_min = g.min;
      d.box_max = g.max;
      d.centre = g.centre;
      d.radius = g.radius;
      d.factor = r.number(keys::defect_factor.name);
      if (d.factor < 0.0) r.fail(keys::defect_factor.name, fmt::format("must be >= 0, got {}", d.factor));
    }
    c.defects.push_back(d);
  });
}

void read_probes(TableReader& root, CaseSpec& c) {
  for_each_table_in_array(root, keys::probes.name, [&](TableReader& r) {
    ProbeSpec p;
    read_entry_name(r, keys::probe_name, c.probes, p, "probes");
    p.at = r.point(keys::at.name);
    p.at_origin = origin_of(r, keys::at.name);
    const double tol = 1e-9 * std::max(c.length, c.height);
    const Vec2 lo = c.lower_left, hi = c.lower_left + Vec2{c.length, c.height};
    if (p.at.x < lo.x - tol || p.at.x > hi.x + tol || p.at.y < lo.y - tol || p.at.y > hi.y + tol) {
      r.fail(keys::at.name, fmt::format("[{}, {}] is outside the specimen's bounding box [{}, {}] x [{}, {}] m", p.at.x,
                                        p.at.y, lo.x, hi.x, lo.y, hi.y));
    }
    p.on = read_node_set_ref(r, keys::on.name, c, "all");
    p.on_origin = origin_of(r, keys::on.name);
    c.probes.push_back(std::move(p));
  });
}

void read_output(TableReader& root, CaseSpec& c) {
  static const toml::table empty;
  const toml::table* t = root.optional_table(keys::output.name);
  TableReader r(t ? *t : empty, std::string(keys::output.name), root.sources());
  const std::string stem = c.source.stem().string();
  c.output_dir = r.optional_string(keys::dir.name).value_or("results/" + (stem.empty() ? std::string("case") : stem));
  if (c.output_dir.empty()) r.fail(keys::dir.name, "must not be empty");
  if (auto h = r.optional_number(keys::history_interval.name)) {
    require_positive(r, keys::history_interval.name, *h);
    c.history_interval = *h;
  }
  if (auto s = r.optional_number(keys::snapshot_interval.name)) {
    if (*s < 0.0)
      r.fail(keys::snapshot_interval.name, fmt::format("must be >= 0 (0: first and last state only), got {}", *s));
    c.snapshot_interval = *s;
  }
  c.write_vtu = r.optional_boolean(keys::vtu.name).value_or(true);
  r.finish();
}

CaseSpec read_case(toml::table& root, SourceNames& sources, const std::filesystem::path& source,
                   const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) apply_override(root, o, sources);
  CaseSpec c;
  c.source = source;
  TableReader r(root, "", sources);
  c.title = r.optional_string(keys::title.name).value_or("");
  c.solver = case_value(kSolverNames, r.choice(keys::solver.name, case_names(kSolverNames), "dem"));
  read_domain(r, c);
  read_plate(r, c, shape_from_mesh_file(root));
  read_lattice(r, c);
  read_material(r, c);
  read_springs(r, c);
  read_time(r, c);
  read_fracture(r, c);
  if (c.solver == Solver::fem && c.fracture.enabled) {
    throw CaseError(c.fracture.origin.where, std::string(keys::fracture.name),
                    "the FEM reference has no springs to break: remove [fracture] or use solver = \"dem\"");
  }
  read_defects(r, c);
  if (is_triangulated(c)) {
    // A hole removes particles from the regular lattice's rows; elsewhere the
    // [domain] says where there is material.
    for (const DefectSpec& d : c.defects) {
      if (d.kind == DefectSpec::Kind::hole) {
        throw CaseError(d.origin.where, d.origin.key,
                        fmt::format("a hole defect is defined on the regular lattice's rows, not on {}: cut a disc "
                                    "from the [domain] instead",
                                    lattice_words(c)));
      }
    }
  }
  read_node_sets(r, c);
  read_walls(r, c);
  read_loads(r, c);
  read_stop(r, c);
  read_probes(r, c);
  read_initial_velocities(r, c);
  if (c.solver == Solver::statics && c.fracture.enabled) refuse_what_sequentially_linear_analysis_lacks(c);
  if (c.fracture.teeth && !(c.solver == Solver::statics && c.fracture.softening != Softening::none &&
                            c.spring_model == SpringModel::triangle_springs))
    throw CaseError(c.fracture.teeth_origin.where, std::string(keys::fracture.name) + ".teeth",
                    "is the saw-tooth of a sequentially linear analysis: it applies with solver = \"static\" and a "
                    "fracture.softening curve of triangle_springs only");
  if (c.solver == Solver::statics && !c.initial_velocities.empty()) {
    throw CaseError(c.initial_velocities.front().nodes_origin.where, "initial_velocities",
                    "solver = \"static\" finds the state at rest: an initial velocity has no meaning there; remove "
                    "[[initial_velocities]] or use solver = \"dem\"");
  }
  read_output(r, c);
  // Every top-level key is a suggestion for a typo, also those this case did not read.
  std::vector<std::string> top_level;
  for (const CaseKey& k : table_keys("")) top_level.emplace_back(k.name);
  r.finish(top_level);
  return c;
}

[[noreturn]] void rethrow_parse_error(const toml::parse_error& e, const std::string& source_name) {
  throw CaseError(fmt::format("{}:{}:{}", source_name, e.source().begin.line, e.source().begin.column), "",
                  fmt::format("TOML syntax error: {}", e.description()));
}

}  // namespace

const char* lattice_kind_name(LatticeKind kind) {
  return case_name(kLatticeKindNames, kind);
}

bool is_triangulated(const CaseSpec& c) {
  return c.lattice_kind != LatticeKind::hex || c.domain.has_value() || c.lattice_angle != 0.0;
}

const std::vector<std::string>& builtin_node_set_names() {
  static const std::vector<std::string> names = {"left", "right", "bottom", "top", "all", "boundary"};
  return names;
}

namespace {

/// The case's TOML, a syntax error reported as a CaseError at its line.
toml::table parse_case_text(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    rethrow_parse_error(e, source_name);
  }
}

}  // namespace

toml::table case_table(std::string_view text, const std::string& source_name,
                       const std::vector<std::string>& overrides) {
  toml::table root = parse_case_text(text, source_name);
  SourceNames sources(source_name);
  for (const auto& o : overrides) apply_override(root, o, sources);
  return root;
}

const toml::node* find_case_key(const toml::table& root, const std::string& key_path) {
  const toml::node* node = &root;
  for (const PathSegment& seg : split_key_path(key_path, key_path)) {
    const toml::table* table = node->as_table();
    node = table != nullptr ? table->get(seg.key) : nullptr;
    if (node != nullptr && seg.index) {
      const toml::array* array = node->as_array();
      node = array != nullptr && *seg.index < array->size() ? array->get(*seg.index) : nullptr;
    }
    if (node == nullptr) return nullptr;
  }
  return node;
}

CaseSpec parse_case(std::string_view text, const std::string& source_name, const std::vector<std::string>& overrides) {
  toml::table root = parse_case_text(text, source_name);
  SourceNames sources(source_name);
  return read_case(root, sources, source_name, overrides);
}

CaseSpec load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CaseError(file.string(), "", "cannot open the case file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_case(buffer.str(), file.string(), overrides);
}

}  // namespace latdem::io
