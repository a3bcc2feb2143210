#pragma once
// What a lattice part is: one kind of [lattice] that reaches the engine as a
// triangulation (random, mesh, and hex at an angle or on a [domain]) with
// all a case does with it in its own pair of files,
// parts/<kind>_lattice_part.{hpp,cpp}: its own keys, keys::... as CaseKey
// (case_schema.hpp includes the part's header; case_keys() lists them with
// the [lattice] keys every kind shares: kind, spacing, bands, boundary, ...),
// and a LatticePart of its reading, write-back and build. lattice_part(c)
// picks the case's; read_lattice (case_loader.cpp), the resolved-case writer
// and case_setup.cpp call it. The refusals of another kind's keys (whose
// order fixes which message a bad [lattice] gets) and the regular hex
// lattice on [plate], which has rows and no part, stay with them. A new kind
// is its pair of files, its LatticeKind and name (case_spec.hpp,
// case_names.hpp) and a line in lattice_part() (and CMakeLists.txt, the
// refusals of its keys on other kinds, its rows in docs/case-files.md).
#include "latdem/lattice/triangulation.hpp"
#include "latdem_io/parts/case_part.hpp"

namespace latdem::io {

struct LatticePart {
  /// Its keys from the [lattice] reader, once read_lattice has refused the
  /// keys the kind may not have and made its boundary consistent.
  void (*read)(TableReader& lattice, CaseSpec& c);
  /// Its keys into the resolved case's [lattice].
  void (*write)(toml::table& lattice, const CaseSpec& c);
  /// Its triangulation, refused by require_memory_for (case_setup.hpp)
  /// before it is built when it would not fit.
  Triangulation (*build)(const CaseSpec& spec);
};

/// The part of the case's lattice; only for a lattice that is_triangulated.
const LatticePart& lattice_part(const CaseSpec& c);

}  // namespace latdem::io
