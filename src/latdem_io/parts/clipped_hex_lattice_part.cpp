#include "latdem_io/parts/clipped_hex_lattice_part.hpp"

#include <fmt/format.h>

#include "latdem/lattice/clipped_hex_lattice.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

namespace {

/// lattice.spacing (required: no rows, so no subdivisions or rows) and lattice.origin.
void read_clipped_hex_lattice(TableReader& r, CaseSpec& c) {
  for (const std::string_view key : {keys::subdivisions.name, keys::rows.name}) {
    if (r.has(key)) {
      r.fail(key,
             "a hex lattice at an angle or on a [domain] is clipped to the shape, without rows: give "
             "lattice.spacing");
    }
  }
  read_lattice_length(r, c, keys::spacing.name,
                      "missing key: a hex lattice at an angle or on a [domain] needs lattice.spacing (L, m)",
                      "specimen");
  c.lattice_node = r.optional_point(keys::origin.name).value_or(c.lower_left);
  const Vec2 upper_right = c.lower_left + Vec2{c.length, c.height};
  const double far = clipped_hex_lattice_origin_spacings(c.lower_left, upper_right, {*c.spacing, 0.0, c.lattice_node});
  if (!(far <= kMaxOriginSpacings)) {
    r.fail(keys::origin.name, fmt::format("lies {:.3g} spacings from the specimen's bounding box; at most 1e6 are "
                                          "allowed: put the node nearer the specimen",
                                          far));
  }
}

/// Its angle, origin node and spacing.
void write_clipped_hex_lattice(toml::table& lattice, const CaseSpec& c) {
  lattice.insert(keys::angle.name, c.lattice_angle);
  lattice.insert(keys::origin.name, toml_point(c.lattice_node));
  lattice.insert(keys::spacing.name, *c.spacing);
}

/// The turned lattice clipped to the [domain], or [plate]'s rectangle.
Triangulation build_case_clipped_hex_lattice(const CaseSpec& spec) {
  const DomainBoundary boundary = case_domain_boundary(spec);
  require_memory_for(clipped_hex_lattice_node_estimate(boundary, *spec.spacing), spec);
  return build_clipped_hex_lattice(boundary, {*spec.spacing, spec.lattice_angle, spec.lattice_node});
}

}  // namespace

const LatticePart clipped_hex_lattice_part{read_clipped_hex_lattice, write_clipped_hex_lattice,
                                           build_case_clipped_hex_lattice};

}  // namespace latdem::io
