#pragma once
// The lattice at rest under its walls and loads at one time: what
// solver = "static" gives instead of stepping there (docs/statics.md). The
// small-kinematics stiffness of every law (springs, shear springs, area
// terms, triangle couplings) is assembled once and factorised by sparse
// Cholesky (linear_statics.hpp), with each wall's prescribed components at
// their values at t and each load at its factor at t.
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/nodal_load.hpp"
#include "latdem/dem/rigid_wall.hpp"

namespace latdem {

/// The walls leave a rigid motion free: K is singular. what() names it.
class FreeRigidMotion : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// u with K u = f(t) on the free components and the walls' values at t on
/// the prescribed ones, for the model in small kinematics. Springs flagged
/// `broken` (a slit's, at the start) carry nothing, nor do the triangle
/// couplings and area terms they border: the slit open. Along a direction
/// no wall holds (rollers) the loads must balance, and the centre of mass
/// stays at rest, as in a run from rest. Throws FreeRigidMotion where the
/// loads push along such a direction, or the walls leave a rotation or a
/// mechanism free.
/// `grounding` > 0 adds to every free component a spring to rest of that
/// fraction of the stiffness's mean diagonal: a mechanism the breaks left
/// (a particle on one spring) then stays put instead of making K singular.
std::vector<Vec2> static_equilibrium(const LatticeModel& model, std::span<const RigidWall> walls,
                                     std::span<const NodalLoad> loads, std::span<const SpringId> broken, double t,
                                     double grounding = 0.0);

}  // namespace latdem
