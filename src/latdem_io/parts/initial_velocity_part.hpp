#pragma once
// The case part of the initial velocities, [[initial_velocities]]: the
// particles of a node set moving at a given velocity at t = 0 (an impact,
// a specimen set in motion). All a case does with one is here: its keys
// (listed in case_schema.cpp's table with the rest), its reading, its
// write-back into resolved-case.toml and its setup as an InitialVelocity,
// on the whole lattice and on an MPI rank's window alike.
#include "latdem_io/parts/case_part.hpp"

namespace latdem::io {
namespace keys {

// ---- [[initial_velocities]] -------------------------------------------------
inline constexpr CaseKey velocity_nodes{
    "initial_velocities[]", "nodes", "string", "-", "required", "a node set, not empty", "The particles set moving."};
inline constexpr CaseKey velocity{"initial_velocities[]",
                                  "velocity",
                                  "array [vx, vy]",
                                  "m/s",
                                  "required",
                                  "finite numbers",
                                  "The velocity of each of its particles at t = 0."};

// ---- top level --------------------------------------------------------------
inline constexpr CaseKey initial_velocities{
    "", "initial_velocities", "array of tables", "-", "optional, none", "", "Velocities of node sets at t = 0."};

}  // namespace keys

/// [[initial_velocities]]: each one's node set and velocity.
void read_initial_velocities(TableReader& root, CaseSpec& c);
/// The case's initial velocities into `root` as resolved-case.toml writes them (none: nothing).
void write_initial_velocities(toml::table& root, const CaseSpec& c);
/// An InitialVelocity per initial velocity of the case in the site's setup,
/// in the case's order; refuses a node set with no particle.
void set_up_initial_velocities(const PartSite& site);

}  // namespace latdem::io
