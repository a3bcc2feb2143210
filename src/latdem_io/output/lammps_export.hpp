#pragma once
// Writes a built case as a LAMMPS run (`latdem export lammps`): a data file
// of atoms and harmonic bonds and an input script that integrates it as
// `latdem run` does, so that the two codes can be checked against each other
// and timed on the same problem (bench/compare-lammps.sh, docs/performance.md).
//
// What maps onto LAMMPS (units si, dimension 2, atom_style bond; angle with couplings):
//   particle            -> atom, one atom type per distinct mass; where there are
//                          more than 64 distinct masses (a random or mesh
//                          lattice: every particle its own), one atom type and
//                          per-atom masses (fix property/atom rmass, read_data
//                          section PerAtomMasses)
//   spring K, L         -> bond_style harmonic, one bond type per distinct
//                          (K, L), coefficient K/2 (LAMMPS: E = K_b (r - r0)^2) and r0 = L
//   triangle_springs coupling M_kl h_k h_l of a triangle's edges k = (i, j)
//                       and l = (j, k) (they share the vertex j)
//                       -> an angle (i, j, k) of angle_style class2 with only its
//                          bond-bond term, E = M (r_ij - r1)(r_jk - r2), r1 = L_k,
//                          r2 = L_l: one angle type per distinct (M, L_k, L_l),
//                          the angle and bond-angle terms set to 0 (angle_coeff *);
//                          a coupling of exactly 0 gives no angle
//   velocity Verlet, dt -> fix nve on the atoms no wall holds, timestep dt
//   wall, both ux and uy constant (or fixed) -> atoms left out of the integration
//   wall with a ramp    -> fix move linear at the ramp's velocity, then held;
//                          the run is split where a ramp ends
//   load                -> fix addforce (a tabulated factor as an equal-style variable)
//   probe, wall reaction-> columns of lammps-history.txt (fix print), named
//                          as in history.csv; elastic_energy = bond (+ angle) energy
// On a random lattice nearly every spring has its own (K, L) and every
// coupling its own (M, L_k, L_l): the types are as many as the springs and
// the couplings, which LAMMPS accepts (its bond and angle coefficients are
// per type, with no table over pairs of them). More than 64 types are
// numbered in the order LAMMPS visits them (bonds by first atom, angles by
// middle atom, which is also the order the Angles section lists them), so it
// reads its coefficient arrays in sequence. Debian's LAMMPS has no
// angle_style cross; class2 also evaluates its (zero) angle and bond-angle
// terms, which is most of LAMMPS's time. docs/performance.md measures the
// data file's size, its read time and both codes' speed.
// Refused (CaseError, with the key that causes it): solver = "fem",
// springs.model = "normal_shear" (shear springs have no bond equivalent) and
// "central_area" (nor have its triangle area terms), [fracture] and slits
// (broken springs act in compression only), time.damping > 0 (latdem's
// semi-implicit damping has no LAMMPS match), a wall with a free component, a
// wall following a table, more than 2^31 - 1 particles.
// LAMMPS bonds and angles are finite-kinematics: a small-kinematics case is
// exported with a note.
// The library prints nothing; the notes come back in the result.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

struct LammpsExport {
  std::filesystem::path data_file;     ///< DIR/lattice.data
  std::filesystem::path input_file;    ///< DIR/in.latdem
  std::filesystem::path history_file;  ///< DIR/lammps-history.txt, written by LAMMPS when it runs the input
  std::size_t atoms = 0;
  std::size_t bonds = 0;
  std::size_t atom_types = 0;
  std::size_t bond_types = 0;
  std::size_t angles = 0;  ///< class2 angles: the triangle_springs couplings
  std::size_t angle_types = 0;
  bool per_atom_masses = false;  ///< masses per atom (fix property/atom rmass), one atom type
  std::size_t runs = 0;          ///< `run` commands (the run is split where a wall ramp ends)
  /// Things the user should know, e.g. that small kinematics is not what LAMMPS computes.
  std::vector<std::string> notes;
};

/// The files an export writes in its folder (replaced by a new export there).
const std::vector<std::string>& lammps_export_output_names();

/// Throws CaseError if LAMMPS cannot reproduce the case (see above); writes nothing.
void check_lammps_exportable(const CaseSpec& spec, const BuiltCase& built);

/// Checks the case, prepares `dir` (created if missing; refused if it holds
/// files but no in.latdem of an earlier export) and writes lattice.data and
/// in.latdem into it. Throws CaseError for bad input, std::runtime_error when
/// a file cannot be written.
LammpsExport export_lammps(const CaseSpec& spec, const BuiltCase& built, const std::filesystem::path& dir);

}  // namespace latdem::io
