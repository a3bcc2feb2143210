#include "latdem_io/parts/wall_part.hpp"

#include <fmt/format.h>
#include <map>

#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

// ---- reading ----------------------------------------------------------------

namespace {

/// A wall component: "free" (nullopt), "fixed", a number (held displacement),
/// { velocity, end_displacement } or { table = [[t, u], ...] }.
std::optional<TimeFunction> read_motion(TableReader& r, std::string_view key) {
  const toml::node* n = r.node(key);
  if (n == nullptr || (n->is_string() && n->as_string()->get() == "free")) return std::nullopt;
  if (const auto* s = n->as_string()) {
    if (s->get() == "fixed") return TimeFunction::constant(0.0);
    r.fail(key, fmt::format("'{}' is not one of: free, fixed, a displacement (m), {{ velocity, end_displacement }}, "
                            "{{ table = [[t, u], ...] }}{}",
                            s->get(), suggestion(s->get(), {"free", "fixed"})));
  }
  if (as_number(*n)) return TimeFunction::constant(r.number(key));
  const auto* t = n->as_table();
  if (t == nullptr)
    r.fail(key, fmt::format("expected \"free\", \"fixed\", a number or a table, got {}", type_name(*n)));
  TableReader m(*t, r.key_path(key), r.sources());
  const toml::array* table = m.optional_array("table");
  const bool has_velocity = m.has("velocity");
  const bool has_end = m.has("end_displacement");
  if (table && (has_velocity || has_end)) m.fail("table", "give either 'table' or 'velocity' with 'end_displacement'");
  TimeFunction f;
  if (table) {
    f = read_table_function(m, "table", *table);
  } else {
    const double velocity = m.number("velocity");
    const double end = m.number("end_displacement");
    if (velocity == 0.0) m.fail("velocity", "must not be 0 (use \"fixed\" for a wall at rest)");
    if (end == 0.0 || (end > 0.0) != (velocity > 0.0))
      m.fail("end_displacement",
             fmt::format("must be non-zero with the sign of velocity ({} m/s), got {} m", velocity, end));
    f = TimeFunction::ramp(velocity, end);
  }
  m.finish();
  return f;
}

}  // namespace

void read_walls(TableReader& root, CaseSpec& c) {
  for_each_table_in_array(root, keys::walls.name, [&](TableReader& r) {
    WallSpec w;
    read_entry_name(r, keys::wall_name, c.walls, w, "walls");
    read_entry_nodes(r, keys::wall_nodes, c, w);
    w.ux = read_motion(r, keys::ux.name);
    w.uy = read_motion(r, keys::uy.name);
    if (!w.ux && !w.uy) r.fail("", "a wall must prescribe ux or uy (or both); both are free");
    c.walls.push_back(std::move(w));
  });
}

// ---- write-back -------------------------------------------------------------

namespace {

/// A wall component the way the case file writes it.
void put_motion(toml::table& wall, std::string_view key, const std::optional<TimeFunction>& f) {
  if (!f) {
    wall.insert(key, "free");
    return;
  }
  switch (f->kind) {
    case TimeFunction::Kind::constant:
      if (f->value0 == 0.0)
        wall.insert(key, "fixed");
      else
        wall.insert(key, f->value0);
      return;
    case TimeFunction::Kind::ramp:
      wall.insert(key, toml::table{{"velocity", f->rate}, {"end_displacement", f->end}});
      return;
    case TimeFunction::Kind::table:
      wall.insert(key, toml::table{{"table", toml_rows(f->times, f->values)}});
      return;
  }
}

}  // namespace

void write_walls(toml::table& root, const CaseSpec& c) {
  write_array_of_tables(root, keys::walls, c.walls, [](const WallSpec& w) {
    toml::table t{{keys::wall_name.name, w.name}, {keys::wall_nodes.name, w.nodes}};
    put_motion(t, keys::ux.name, w.ux);
    put_motion(t, keys::uy.name, w.uy);
    return t;
  });
}

// ---- setup ------------------------------------------------------------------

namespace {

/// Two walls may share a particle only if they prescribe different components.
void refuse_shared_wall_components(const std::vector<RigidWall>& walls, const CaseSpec& spec,
                                   const Triangulation& lat) {
  std::map<std::pair<NodeId, int>, std::string> owner;
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const RigidWall& wall = walls[k];
    const KeyOrigin& origin = spec.walls[k].nodes_origin;
    for (NodeId n : wall.nodes) {
      for (int component : {0, 1}) {
        if (!(component == 0 ? wall.ux : wall.uy)) continue;
        auto [it, inserted] = owner.emplace(std::pair{n, component}, wall.name);
        if (!inserted) {
          throw CaseError(
              origin.where, origin.key,
              fmt::format("walls '{}' and '{}' both prescribe u{} of the particle at ({:.6g}, {:.6g}) m", it->second,
                          wall.name, component == 0 ? 'x' : 'y', lat.position[n].x, lat.position[n].y));
        }
      }
    }
  }
}

}  // namespace

void set_up_walls(const PartSite& site) {
  SimulationSetup& setup = site.built.setup;
  for (const WallSpec& w : site.spec.walls) {
    setup.walls.push_back({w.name, site.used(w.nodes, w.nodes_origin), w.ux, w.uy});
    // A window's walls hold its particles; the summary counts the whole wall's.
    if (site.window) site.window->wall_particles.push_back(site.whole_size(setup.walls.back().nodes));
  }
  site.agreed([&] { refuse_shared_wall_components(setup.walls, site.spec, site.built.lattice); });
}

}  // namespace latdem::io
