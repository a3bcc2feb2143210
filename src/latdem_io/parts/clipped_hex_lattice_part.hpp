#pragma once
// The lattice part of lattice.kind = "hex" at an angle or on a [domain]: the
// paper's lattice turned about one of its nodes and clipped to the shape,
// without rows. Its keys (listed in case_schema.cpp's table with the rest;
// read_lattice reads the angle, which decides whether a hex lattice is this
// one), its reading, its write-back and its build are here.
#include "latdem_io/parts/lattice_part.hpp"

namespace latdem::io {

/// The reading, write-back and build of lattice.kind = "hex" at an angle or on a [domain].
extern const LatticePart clipped_hex_lattice_part;

// Its keys, beside the [lattice] keys every kind shares (case_schema.hpp).
namespace keys {

inline constexpr CaseKey angle{"lattice",
                               "angle",
                               "number",
                               "degrees",
                               "`0`",
                               "finite; `\"hex\"` only",
                               "The direction of the lattice's first spring family, counter-clockwise from +x."};
inline constexpr CaseKey origin{"lattice",
                                "origin",
                                "[x, y]",
                                "m",
                                "the specimen's lower left corner",
                                "within 1e6 spacings of the specimen's bounding box; `\"hex\"` at an angle or on a "
                                "[domain] only",
                                "One lattice node; the lattice turns about it."};

}  // namespace keys

}  // namespace latdem::io
