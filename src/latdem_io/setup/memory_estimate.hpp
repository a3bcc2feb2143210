#pragma once
// What a run holds in memory, before it allocates anything: the figure the
// build refuses a too large lattice by, `latdem check --ranks N` says a rank
// will hold, and summary.json sets beside the run's measured peak. It is a
// process's peak resident set (the build's temporary tables, the model, the
// passes' layouts and the state), bytes a particle by the solver and the law,
// measured (memory_estimate.cpp).
#include <cstdint>
#include <string>

#include "latdem_io/case/case_spec.hpp"

namespace latdem::io {

/// Bytes a run of `spec` on a lattice (or an MPI rank's window) of
/// `particles` holds at its peak, the program's own included: bytes a
/// particle by the solver, the spring law, the kinematics, the fracture law
/// and the snapshots (the springs and triangles a particle are about the
/// same on every lattice).
std::uint64_t estimated_memory_bytes(std::uint64_t particles, const CaseSpec& spec);

/// Bytes building the whole triangulation of `whole_particles` takes at its
/// peak (with Gmsh's copy of a mesh), the program's own included: what each
/// rank of an irregular lattice's windows builds first.
std::uint64_t estimated_whole_build_bytes(std::uint64_t whole_particles, const CaseSpec& spec);

/// Bytes an MPI rank's window of an irregular lattice (random, meshed,
/// clipped: build_case_window) of `window_particles` peaks at: the whole
/// triangulation of `whole_particles` that every rank builds first, or its
/// window's run (estimated_memory_bytes), and with `keeps_whole` (rank 0 of
/// a case that breaks) the whole triangulation it keeps, the larger.
std::uint64_t estimated_window_bytes(std::uint64_t window_particles, std::uint64_t whole_particles,
                                     const CaseSpec& spec, bool keeps_whole);

/// Bytes in words: "12.7 MB", "1.07 GB" (decimal units, 3 digits).
std::string memory_words(std::uint64_t bytes);

/// This process's peak resident set so far, bytes (getrusage; 0 where unknown).
std::uint64_t peak_resident_bytes();

}  // namespace latdem::io
