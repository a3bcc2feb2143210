#pragma once
// The case part of the rigid walls, [[walls]]: a node set's particles bonded
// to a wall whose x and y displacements are each free or prescribed in time
// (the paper's displacement-driven grips). All a case does with a wall is
// here: its keys (listed in case_schema.cpp's table with the rest), its
// reading, its write-back into resolved-case.toml and its setup as a
// RigidWall, on the whole lattice and on an MPI rank's window alike.
#include "latdem_io/parts/case_part.hpp"

namespace latdem::io {
namespace keys {

// ---- top level --------------------------------------------------------------
inline constexpr CaseKey walls{
    "", "walls", "array of tables", "-", "optional, none", "", "Rigid walls bonded to node sets."};

// ---- [[walls]] --------------------------------------------------------------
inline constexpr CaseKey wall_name{"walls[]",
                                   "name",
                                   "string",
                                   "-",
                                   "required",
                                   "letters, digits, `_`, `-`; unique among walls",
                                   "Names the wall's columns in `history.csv` and its entry in `summary.json`."};
inline constexpr CaseKey wall_nodes{"walls[]",
                                    "nodes",
                                    "string",
                                    "-",
                                    "required",
                                    "a built-in or defined node set, not empty",
                                    "The particles bonded to the wall."};
inline constexpr CaseKey ux{"walls[]",
                            "ux",
                            "motion (below)",
                            "m",
                            "`\"free\"`",
                            "see Wall motion",
                            "The x displacement of the wall's particles."};
inline constexpr CaseKey uy{"walls[]",
                            "uy",
                            "motion (below)",
                            "m",
                            "`\"free\"`",
                            "see Wall motion",
                            "The y displacement of the wall's particles."};

}  // namespace keys

/// [[walls]]: each wall's name, node set and the motion of its ux and uy.
void read_walls(TableReader& root, CaseSpec& c);
/// The case's walls into `root` as resolved-case.toml writes them (none: nothing).
void write_walls(toml::table& root, const CaseSpec& c);
/// A RigidWall per wall of the case in the site's setup, in the case's order;
/// refuses a node set with no particle, and two walls that prescribe the same
/// component of one particle.
void set_up_walls(const PartSite& site);

}  // namespace latdem::io
