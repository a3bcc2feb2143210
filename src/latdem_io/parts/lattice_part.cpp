#include "latdem_io/parts/lattice_part.hpp"

#include <stdexcept>

#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/parts/clipped_hex_lattice_part.hpp"
#include "latdem_io/parts/mesh_lattice_part.hpp"
#include "latdem_io/parts/random_lattice_part.hpp"

namespace latdem::io {

const LatticePart& lattice_part(const CaseSpec& c) {
  switch (c.lattice_kind) {
    case LatticeKind::hex:
      return clipped_hex_lattice_part;
    case LatticeKind::random:
      return random_lattice_part;
    case LatticeKind::mesh:
      return mesh_lattice_part;
  }
  throw std::logic_error("unknown lattice kind");
}

}  // namespace latdem::io
