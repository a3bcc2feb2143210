#include "latdem_io/parts/load_part.hpp"

#include <fmt/format.h>

#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

// ---- reading ----------------------------------------------------------------

void read_loads(TableReader& root, CaseSpec& c) {
  for_each_table_in_array(root, keys::loads.name, [&](TableReader& r) {
    LoadSpec l;
    read_entry_name(r, keys::load_name, c.loads, l, "loads");
    read_entry_nodes(r, keys::load_nodes, c, l);
    if (r.has(keys::force.name) == r.has(keys::traction.name))
      r.fail("", "give exactly one of 'force' (N on each particle) or 'traction' (Pa on the set's boundary)");
    if (r.has(keys::force.name)) {
      l.force_per_node = r.point(keys::force.name);
    } else {
      l.traction = r.point(keys::traction.name);
    }
    if (const toml::array* factor = r.optional_array(keys::load_factor.name))
      l.factor = read_table_function(r, keys::load_factor.name, *factor);
    c.loads.push_back(std::move(l));
  });
}

// ---- write-back -------------------------------------------------------------

void write_loads(toml::table& root, const CaseSpec& c) {
  write_array_of_tables(root, keys::loads, c.loads, [](const LoadSpec& l) {
    toml::table t{{keys::load_name.name, l.name}, {keys::load_nodes.name, l.nodes}};
    if (l.traction) {
      t.insert(keys::traction.name, toml_point(*l.traction));
    } else {
      t.insert(keys::force.name, toml_point(l.force_per_node));
    }
    if (l.factor.kind == TimeFunction::Kind::table)
      t.insert(keys::load_factor.name, toml_rows(l.factor.times, l.factor.values));
    return t;
  });
}

// ---- setup ------------------------------------------------------------------

namespace {

/// A traction t (Pa) on the boundary between a set's particles gives
/// particle k the force t s l_k, with l_k half the length of each boundary
/// edge (a spring bordering one triangle) that joins it to another particle
/// of the set: the consistent load of linear edges under a uniform traction.
/// Refuses a particle of `checked` (PartSite's own: all of them on the whole
/// lattice) that has no such edge.
std::vector<double> traction_weights(const Triangulation& lat, const NodeSet& nodes, double thickness,
                                     const std::string& name, const KeyOrigin& origin,
                                     std::pair<NodeId, NodeId> checked) {
  std::vector<std::int64_t> index(lat.node_count(), -1);
  for (std::size_t k = 0; k < nodes.size(); ++k) index[nodes[k]] = static_cast<std::int64_t>(k);
  std::vector<double> weight(nodes.size(), 0.0);
  for (std::size_t e = 0; e < lat.spring_count(); ++e) {
    const std::int64_t a = index[lat.spring_i[e]], b = index[lat.spring_j[e]];
    if (lat.spring_triangles[e] != 1 || a < 0 || b < 0) continue;
    const double half = 0.5 * norm(lat.position[lat.spring_j[e]] - lat.position[lat.spring_i[e]]) * thickness;
    weight[static_cast<std::size_t>(a)] += half;
    weight[static_cast<std::size_t>(b)] += half;
  }
  // (On a window only its own particles are checked: a halo particle's
  // boundary edge may lie beyond the window, and its owner loads it.)
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (weight[k] == 0.0 && nodes[k] >= checked.first && nodes[k] < checked.second) {
      throw CaseError(origin.where, origin.key,
                      fmt::format("node set '{}' holds particle {} at ({:.6g}, {:.6g}) m, which no boundary edge joins "
                                  "to another particle of the set: a traction acts on a stretch of boundary",
                                  name, nodes[k], lat.position[nodes[k]].x, lat.position[nodes[k]].y));
    }
  }
  return weight;
}

}  // namespace

void set_up_loads(const PartSite& site) {
  const Triangulation& lat = site.built.lattice;
  for (const LoadSpec& l : site.spec.loads) {
    NodalLoad load{
        l.name, site.used(l.nodes, l.nodes_origin), l.traction ? *l.traction : l.force_per_node, l.factor, {}, {}, 0};
    if (l.traction) {
      site.agreed([&] {
        load.weight = traction_weights(lat, load.nodes, site.spec.thickness, l.nodes, l.nodes_origin,
                                       {site.own_begin, site.own_end});
      });
    }
    if (site.over) {
      // Each own particle's place among the whole load's: after the ranks' below.
      std::uint64_t own = 0;
      for (const NodeId n : load.nodes) own += site.owns(n);
      std::uint64_t place = site.over->sum_below(own);
      load.whole_count = site.over->sum(own);
      for (const NodeId n : load.nodes)
        load.whole_place.push_back(site.owns(n) ? static_cast<std::uint32_t>(place++) : NodalLoad::kNotOwned);
    }
    site.built.setup.loads.push_back(std::move(load));
  }
}

}  // namespace latdem::io
