#pragma once
// The lattice part of lattice.kind = "mesh": a Gmsh file's triangles (the
// specimen's shape is the mesh's) or Gmsh's mesh of the [domain] or
// [plate]'s rectangle at a target size. Its keys (listed in
// case_schema.cpp's table with the rest), its reading, its write-back and its
// build are here.
#include "latdem_io/parts/lattice_part.hpp"

namespace latdem::io {

/// The reading, write-back and build of lattice.kind = "mesh".
extern const LatticePart mesh_lattice_part;

// Its keys, beside the [lattice] keys every kind shares (case_schema.hpp).
namespace keys {

inline constexpr CaseKey file{
    "lattice",
    "file",
    "string",
    "-",
    "`\"mesh\"`: `file`, `element_size` or both (a `.geo`)",
    "a `.msh` (any version Gmsh reads, ASCII or binary) or `.geo` file, relative to the case file",
    "The mesh, which is the specimen."};
inline constexpr CaseKey element_size{"lattice",
                                      "element_size",
                                      "number",
                                      "m",
                                      "`\"mesh\"`: `file`, `element_size` or both (a `.geo`)",
                                      "> 0, <= half the specimen's smaller side",
                                      "Gmsh meshes the [domain] (or [plate]'s rectangle) at this target size; "
                                      "beside a `.geo` `file`, the geometry at this size everywhere (its points' "
                                      "sizes ignored)."};

}  // namespace keys

}  // namespace latdem::io
