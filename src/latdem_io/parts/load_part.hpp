#pragma once
// The case part of the loads, [[loads]]: a force on each particle of a node
// set, or a traction on the boundary edges between them, times a factor
// piecewise linear in time. All a case does with a load is here: its keys
// (listed in case_schema.cpp's table with the rest), its reading, its
// write-back into resolved-case.toml and its setup as a NodalLoad, on the
// whole lattice and on an MPI rank's window alike.
#include "latdem_io/parts/case_part.hpp"

namespace latdem::io {
namespace keys {

// ---- [[loads]] --------------------------------------------------------------
inline constexpr CaseKey load_name{
    "loads[]", "name", "string", "-", "required", "letters, digits, `_`, `-`; unique among loads", "The load's name."};
inline constexpr CaseKey load_nodes{
    "loads[]", "nodes", "string", "-", "required", "a node set, not empty", "The loaded particles."};
inline constexpr CaseKey force{"loads[]",
                               "force",
                               "array [Fx, Fy]",
                               "N",
                               "one of `force`, `traction`",
                               "finite numbers",
                               "The force on each particle of the set."};
inline constexpr CaseKey traction{"loads[]",
                                  "traction",
                                  "array [tx, ty]",
                                  "Pa",
                                  "one of `force`, `traction`",
                                  "finite numbers",
                                  "A traction on the boundary edges joining the set's particles."};
inline constexpr CaseKey load_factor{"loads[]",
                                     "factor",
                                     "array of [t, f] rows",
                                     "s, -",
                                     "constant 1",
                                     "as for a wall table: at least two rows, times >= 0 and strictly increasing",
                                     "A multiplier of `force` or `traction`, piecewise linear in time."};

// ---- top level --------------------------------------------------------------
inline constexpr CaseKey loads{"", "loads", "array of tables", "-", "optional, none", "", "Forces on node sets."};

}  // namespace keys

/// [[loads]]: each load's name, node set, force or traction, and factor.
void read_loads(TableReader& root, CaseSpec& c);
/// The case's loads into `root` as resolved-case.toml writes them (none: nothing).
void write_loads(toml::table& root, const CaseSpec& c);
/// A NodalLoad per load of the case in the site's setup, in the case's order,
/// a traction's weights from the lattice's boundary edges; refuses a node
/// set with no particle, and a traction's particle that no boundary edge
/// joins to another of its set. On a window, each of its particles' place
/// among the whole load's.
void set_up_loads(const PartSite& site);

}  // namespace latdem::io
