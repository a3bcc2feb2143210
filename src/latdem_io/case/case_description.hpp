#pragma once
// What a built case means physically, in the words `run` and `check` print
// beside its lattice and time step: the material and its wave speeds, and for
// a breaking case the spring capacities and the tensile strength and
// fracture energy they stand for, whichever of strength, tensile_strength and
// fracture_energy the case gave.
#include <string>

#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

/// "material    E = 3e+10 Pa, nu = 0.2, rho = 2400 kg/m^3, plane stress; c_P = ..., c_S = ..., c_R = ... m/s\n"
std::string material_text(const CaseSpec& spec);

/// The capacities R of the springs (least, median, largest) and what they
/// imply over the springs: f_t = R E' / (K l), the uniaxial stress at which a
/// spring of stiffness K and length l along the load reaches R, and
/// G_F = R^2 / (2 K e1), e1 the energy per unit G_F its share of a crack is
/// worth (fracture_energy.hpp); empty without [fracture] or springs. Reads
/// the whole lattice (not a window's).
std::string fracture_text(const CaseSpec& spec, const BuiltCase& built);

}  // namespace latdem::io
