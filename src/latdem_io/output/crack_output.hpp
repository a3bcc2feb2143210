#pragma once
// What a run with breakable springs writes about its cracks
// (fracture/crack_tracker.hpp): crack.csv, one row per break (the crack it
// joined, where, the crack's length and windowed speed then), and the
// cracks' part of summary.json: each crack, the branch and merge events, and
// the peak crack speed beside the material's Rayleigh speed c_R, which a
// running crack in a continuum cannot exceed.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>

#include "latdem/dem/simulation.hpp"
#include "latdem/lattice/hex_plate.hpp"
#include "latdem/material/material.hpp"
#include "latdem_io/output/whole_lattice.hpp"

namespace latdem::io {

/// Tracks the run's cracks from its breaks so far (the springs broken and
/// not in the break log started broken: a slit), writes DIR/crack.csv
/// (atomically; not with an empty `dir`) and returns the summary part.
/// `spacing`: the lattice's L (or mean spacing), the scale of the front
/// speed's reach. `whole`: where `lattice` holds an MPI rank's window
/// alone, the whole lattice's geometry; the tracker then reads the broken
/// springs' neighbourhood of the whole (built a few rows at a time on the
/// hex plate, crack_neighbourhood.hpp), with the same results;
/// `window_initially_broken` are the whole's springs that started broken
/// (CaseWindow::initially_broken). A window's rank without that geometry
/// (WholeLattice::placed) tracks nothing and returns null.
nlohmann::json write_crack_record(const std::filesystem::path& dir, const Triangulation& lattice, double spacing,
                                  const Simulation& sim, const Material& material, const WholeLattice& whole = {},
                                  std::span<const std::uint64_t> window_initially_broken = {});

}  // namespace latdem::io
