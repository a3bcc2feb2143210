#pragma once
// What a case part is: one boundary kind of the case file (walls, loads,
// initial velocities) with all a case does with it in its own pair of
// files, parts/<kind>_part.{hpp,cpp}:
//  - its keys, keys::... as CaseKey (case_schema.hpp includes the part's
//    header; case_keys() lists the keys in the order docs/case-files.md
//    presents them);
//  - read_<kinds>(TableReader& root, CaseSpec& c), which read_case calls;
//  - write_<kinds>(toml::table& root, const CaseSpec& c), its write-back
//    into resolved-case.toml;
//  - set_up_<kinds>(const PartSite& site), its part of the SimulationSetup,
//    written once for the whole lattice and a rank's window (PartSite,
//    setup/case_setup.hpp, holds what differs), called by set_up_parts.
// It reads and writes its tables with case/case_sections.hpp's helpers. A
// new kind is its pair of files and a line in each of those places (and
// CMakeLists.txt), beside its spec (case_spec.hpp) and its rows in
// docs/case-files.md.
#include <toml++/toml.h>

#include "latdem_io/case/case_key.hpp"

namespace latdem::io {

class TableReader;
struct CaseSpec;
struct PartSite;

}  // namespace latdem::io
