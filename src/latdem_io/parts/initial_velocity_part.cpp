#include "latdem_io/parts/initial_velocity_part.hpp"

#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

void read_initial_velocities(TableReader& root, CaseSpec& c) {
  for_each_table_in_array(root, keys::initial_velocities.name, [&](TableReader& t) {
    InitialVelocitySpec v;
    read_entry_nodes(t, keys::velocity_nodes, c, v);
    v.velocity = t.point(keys::velocity.name);
    c.initial_velocities.push_back(std::move(v));
  });
}

void write_initial_velocities(toml::table& root, const CaseSpec& c) {
  write_array_of_tables(root, keys::initial_velocities, c.initial_velocities, [](const InitialVelocitySpec& v) {
    return toml::table{{keys::velocity_nodes.name, v.nodes}, {keys::velocity.name, toml_point(v.velocity)}};
  });
}

void set_up_initial_velocities(const PartSite& site) {
  for (const InitialVelocitySpec& v : site.spec.initial_velocities)
    site.built.setup.initial_velocities.push_back({site.used(v.nodes, v.nodes_origin), v.velocity});
}

}  // namespace latdem::io
