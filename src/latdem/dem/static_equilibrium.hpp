#pragma once
// The lattice at rest under its walls and loads at one time: what
// solver = "static" gives instead of stepping there (docs/statics.md). The
// small-kinematics stiffness of every law (springs, shear springs, area
// terms, triangle couplings) is assembled once and factorised by sparse
// Cholesky (sparse_cholesky.hpp), with each wall's prescribed components at
// their values at t and each load at its factor at t. StaticEquilibrium
// keeps the factorisation, so that sequentially linear analysis can take a
// spring out and solve again by a low-rank update of it.
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <tuple>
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

class SparseCholesky;

/// The same equilibrium, kept with its factorisation so that springs can
/// break one at a time: break_spring takes a spring out of K (with the
/// couplings and area terms of the triangles it borders, as a slit's) by a
/// rank <= 8 update and downdate of the factor (the change's positive and
/// negative parts), and solves again. Where the updated factor's residual
/// passes 1e-10 of the right-hand side, K is factorised afresh. The walls
/// and loads stay those at t; the model must outlive this object.
class StaticEquilibrium {
 public:
  StaticEquilibrium(const LatticeModel& model, std::span<const RigidWall> walls, std::span<const NodalLoad> loads,
                    std::span<const SpringId> broken, double t, double grounding = 0.0);
  ~StaticEquilibrium();
  StaticEquilibrium(StaticEquilibrium&&) noexcept;
  StaticEquilibrium& operator=(StaticEquilibrium&&) = delete;
  StaticEquilibrium(const StaticEquilibrium&) = delete;
  StaticEquilibrium& operator=(const StaticEquilibrium&) = delete;

  /// u at t, m: one per particle.
  [[nodiscard]] const std::vector<Vec2>& displacement() const { return u_; }
  /// How break_spring changes the factor: by its update (the default), or
  /// from scratch (what the update saves: the same u to round-off).
  enum class FactorChange { update, refactor };
  /// Spring e breaks (nothing where it is broken already); u is solved again.
  /// Throws FreeRigidMotion where, without grounding, that frees a motion.
  void break_spring(SpringId e, FactorChange how = FactorChange::update);
  /// Softening triangle springs (the model's triangle_damage): spring e's
  /// tension scale becomes s in [0, 1] (0: broken), in K's secant law
  /// (assemble_secant_stiffness: its spring s^2 K, its coupling pairs s s_l
  /// M), by the same update, and u is solved again. break_spring is
  /// set_spring_scale(e, 0) there.
  void set_spring_scale(SpringId e, double s, FactorChange how = FactorChange::update);
  /// The springs' tension scales: 1 intact, 0 broken (all 1 or 0 but for softening triangle springs).
  [[nodiscard]] std::span<const double> tension_scale() const { return scale_; }
  /// 1/2 u^T K u at u, the grounding left out, J: what the lattice stores,
  /// which falls to round-off where only mechanisms join its pieces.
  [[nodiscard]] double stored_energy() const { return stored_energy_; }
  /// Whether a piece of intact springs holds particles of two walls: where
  /// none does, the lattice has come apart between its walls.
  [[nodiscard]] bool walls_joined() const { return walls_joined_; }
  /// How many times K was factorised from scratch (1 at construction), and
  /// updated instead.
  [[nodiscard]] std::size_t factorisations() const { return factorisations_; }
  [[nodiscard]] std::size_t updates() const { return updates_; }

 private:
  void factorise();
  void solve();
  /// K += the entries of `change` (spring e's), and the factor with it, then solve.
  void change_stiffness(const std::vector<std::tuple<int, int, double>>& change, SpringId e, FactorChange how);

  const LatticeModel& model_;
  double grounding_;
  std::vector<std::uint8_t> broken_;
  bool secant_ = false;        ///< softening triangle springs: K is assemble_secant_stiffness's at scale_
  std::vector<double> scale_;  ///< per spring: its tension scale
  /// The coupling and area triangles each spring borders, 2 a spring (triangles_bordering_springs).
  std::vector<std::uint32_t> coupling_triangles_, area_triangles_;
  std::vector<std::array<bool, 2>> wall_holds_;  ///< per particle: a wall prescribes its x, its y
  std::vector<std::int32_t> wall_of_;            ///< per particle: the first wall it is on, -1 for none
  bool walls_joined_ = false;
  double ground_ = 0.0;  ///< the grounding springs' stiffness, N/m
  double stored_energy_ = 0.0;
  std::vector<bool> prescribed_;          ///< per dof: held by a wall, or a piece's pin
  Eigen::VectorXd prescribed_u_, force_;  ///< per dof: the prescribed values (0 where free), f(t)
  std::vector<Eigen::Index> moved_dofs_;  ///< the dofs whose prescribed value is not 0, ascending
  /// The pieces the intact springs hold together (piece_roots) and which
  /// components a wall holds each in, as of the last break (breaks alone change them).
  std::vector<NodeId> piece_root_;
  std::vector<std::array<bool, 2>> piece_holds_;
  bool pieces_current_ = false;
  Eigen::SparseMatrix<double> K_;           ///< every dof's, grounding included
  std::unique_ptr<SparseCholesky> factor_;  ///< of K_ff, the prescribed rows an identity's
  std::vector<Vec2> u_;
  Eigen::VectorXd b_;                   ///< the last solve's right-hand side (0 at the prescribed rows)
  bool refresh_kept_solution_ = false;  ///< the factor's kept solution is not of b_'s successor
  std::size_t factorisations_ = 0, updates_ = 0, updates_since_factorisation_ = 0;
};

}  // namespace latdem
