#include "latdem_io/parts/random_lattice_part.hpp"

#include <fmt/format.h>

#include "latdem/lattice/random_lattice.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/case_sections.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

namespace {

/// lattice.spacing (required: no rows) and lattice.seed.
void read_random_lattice(TableReader& r, CaseSpec& c) {
  read_lattice_length(r, c, keys::spacing.name,
                      "missing key: a random lattice needs lattice.spacing (the mean spring length, m)", "plate");
  if (const auto seed = r.optional_integer(keys::lattice_seed.name)) {
    if (*seed < 0) r.fail(keys::lattice_seed.name, fmt::format("must be an integer >= 0, got {}", *seed));
    c.lattice_seed = static_cast<std::uint64_t>(*seed);
  }
}

/// Its seed and spacing.
void write_random_lattice(toml::table& lattice, const CaseSpec& c) {
  lattice.insert(keys::lattice_seed.name, static_cast<std::int64_t>(c.lattice_seed));
  lattice.insert(keys::spacing.name, *c.spacing);
}

/// The random lattice on the [domain], or [plate]'s rectangle.
Triangulation build_case_random_lattice(const CaseSpec& spec) {
  if (!spec.domain) {
    const RandomLatticeSpec random{spec.length, spec.height, *spec.spacing, spec.lattice_seed};
    require_memory_for(random_lattice_node_estimate(random), spec);
    return build_random_lattice(random);
  }
  const DomainBoundary boundary = case_domain_boundary(spec);
  require_memory_for(random_lattice_node_estimate(boundary, *spec.spacing), spec);
  return build_random_lattice(boundary, *spec.spacing, spec.lattice_seed);
}

}  // namespace

const LatticePart random_lattice_part{read_random_lattice, write_random_lattice, build_case_random_lattice};

}  // namespace latdem::io
