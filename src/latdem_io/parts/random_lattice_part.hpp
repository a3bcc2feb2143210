#pragma once
// The lattice part of lattice.kind = "random": seeded points at a mean
// spacing and their Delaunay triangulation, on [plate]'s rectangle or the
// [domain]. Its key (listed in case_schema.cpp's table with the rest), its
// reading, its write-back and its build are here.
#include "latdem_io/parts/lattice_part.hpp"

namespace latdem::io {

/// The reading, write-back and build of lattice.kind = "random".
extern const LatticePart random_lattice_part;

// Its keys, beside the [lattice] keys every kind shares (case_schema.hpp).
namespace keys {

inline constexpr CaseKey lattice_seed{
    "lattice", "seed", "integer", "-", "`0`", ">= 0; `\"random\"` only", "The random point set's seed."};

}  // namespace keys

}  // namespace latdem::io
