#pragma once
// A DEM run in memory: state arrays, walls, loads and the step loop. It owns
// no files; the I/O layer observes it between steps.
#include <cstdint>
#include <span>
#include <vector>

#include <memory>
#include <optional>
#include <string>

#include "latdem/core/threads.hpp"
#include "latdem/dem/boundary.hpp"
#include "latdem/dem/energy_accounts.hpp"
#include "latdem/dem/internal_forces.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/nodal_load.hpp"
#include "latdem/dem/rigid_wall.hpp"
#include "latdem/dem/rupture_record.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {
class StepDomain;
}

namespace latdem {

/// A velocity given at t = 0 to a set of particles (an impactor, a projectile).
struct InitialVelocity {
  NodeSet nodes;
  Vec2 velocity;  ///< m/s
};

struct SimulationSetup {
  /// Particles (reference positions, lumped masses) and, for the DEM, the springs.
  LatticeModel model;
  std::vector<RigidWall> walls;
  std::vector<NodalLoad> loads;
  double dt = 0.0;       ///< s
  double damping = 0.0;  ///< c of the viscous force -c m v, 1/s
  /// Another internal force law on the same particles (the FEM reference);
  /// null: the springs of `model`.
  std::shared_ptr<const InternalForces> internal_forces;
  /// Springs broken before the start (a slit defect): contact only.
  std::vector<SpringId> initially_broken;
  /// Velocities at t = 0 (later sets win where sets overlap); components a
  /// wall prescribes keep the wall's.
  std::vector<InitialVelocity> initial_velocities;
  /// The fused step runs on the OpenMP threads from this many particles on
  /// (core/threads.hpp says why; tests set 0 to run small lattices on threads).
  std::size_t parallel_from_particles = kThreadsPayFromParticles;
  /// The step as one sweep over the bands (false: as separate passes over the
  /// whole arrays; the same bits, slower; for tests and comparisons).
  bool fused_step = true;
  /// The bands a global sum (the kinetic energy) adds up one by one, as the
  /// first particle of each, then the count: the bands that the processes'
  /// windows are made of (the FEM's partition over MPI ranks). Empty: the
  /// model's schedule's.
  std::vector<NodeId> sum_band_node_begin;
};

/// Everything that changes during a run: enough to continue it bitwise as
/// if it had never stopped (checkpoints).
struct SimulationState {
  std::int64_t steps = 0;
  std::vector<Vec2> u, v, f, reactions;
  EnergyAccounts energy;
  std::vector<std::uint8_t> broken;
  std::vector<SpringBreak> breaks;
  std::vector<double> peak_elongation;  ///< softening springs only, m
  std::vector<double> softening_onset;  ///< softening triangle springs only, m (triangle_damage.hpp)
};

/// Why a run of `setup` cannot be spread over processes (a lattice of one
/// band; the DEM without its fused step), or nothing when it can.
std::optional<std::string> distributed_step_refusal(const SimulationSetup& setup);

class Simulation {
 public:
  /// Starts at t = 0 at rest (but for setup.initial_velocities) with the walls at their t = 0 positions. Throws
  /// std::invalid_argument when two walls prescribe the same component of a node.
  explicit Simulation(SimulationSetup setup);

  /// The OpenMP threads step() runs on with the present omp_get_max_threads():
  /// 1 for lattices too small to gain from more (parallel_from_particles).
  [[nodiscard]] int step_threads() const;

  /// One velocity-Verlet step. With want_energy the force pass also sums the
  /// elastic energy, so elastic_energy() costs nothing afterwards.
  void step(bool want_energy = false);

  /// For tests and initial conditions: change u or v, then call refresh() so
  /// forces, reactions and powers match the new state.
  std::span<Vec2> mutable_displacement() { return u_; }
  std::span<Vec2> mutable_velocity() { return v_; }
  void refresh();
  /// A static solve's state (solver = "static", static_equilibrium.hpp): the
  /// displacements u at rest, the walls' components included as the solve
  /// prescribed them, as step `steps` at time t, with the forces, reactions
  /// and breaks refresh() gives them, and the external work set to what the
  /// lattice then stores and has dissipated (quasi-static loading: no
  /// kinetic energy, no damping).
  void set_static_state(std::span<const Vec2> u, std::int64_t steps, double t);
  /// A static state's time, which restore() sets to steps x dt: sequentially
  /// linear analysis's is its load path's length (docs/statics.md), s.
  void set_static_time(double t) { time_ = t; }
  /// Steps only the bands `domain` gives this process (step_domain.hpp),
  /// for a run spread over processes. Throws std::invalid_argument for what
  /// the distributed step does not do yet (distributed_step_refusal).
  void set_domain(std::shared_ptr<StepDomain> domain);
  /// Replaces load k's factor of time (setup.loads order) from the next
  /// step on: a load driven from outside the engine (the Python module's
  /// load hooks) is given piece by piece. The force now is not recomputed;
  /// the new factor should agree with the old one at the present time.
  void set_load_factor(std::size_t k, TimeFunction factor);
  /// 1 for each of particle n's components that is free, 0 for one a wall prescribes.
  [[nodiscard]] Vec2 free_components(NodeId n) const { return boundary_.free(n); }

  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::int64_t steps_done() const { return steps_; }
  [[nodiscard]] double dt() const { return dt_; }
  [[nodiscard]] const LatticeModel& model() const { return model_; }
  /// How the step's force pass reads the model's springs (force_layout.hpp).
  [[nodiscard]] const ForceLayout& layout() const { return layout_; }
  [[nodiscard]] const std::vector<RigidWall>& walls() const { return boundary_.walls(); }
  [[nodiscard]] const std::vector<NodalLoad>& loads() const { return boundary_.loads(); }
  [[nodiscard]] std::span<const Vec2> displacement() const { return u_; }
  [[nodiscard]] std::span<const Vec2> velocity() const { return v_; }
  /// Total force on each particle (springs + external loads), N.
  [[nodiscard]] std::span<const Vec2> force() const { return f_; }

  /// Sum of spring forces on wall w's particles at the current time, N.
  [[nodiscard]] Vec2 wall_reaction(std::size_t w) const { return boundary_.reaction(w); }
  /// Kinetic energy of the free velocity components (wall components move as
  /// the wall prescribes and belong to it), J.
  [[nodiscard]] double kinetic_energy() const;
  /// Elastic energy stored in the springs (or elements), J.
  [[nodiscard]] double elastic_energy();
  /// Work done on the plate by walls and external loads since t = 0, J: per
  /// step, the force averaged over the step times the displacement increment.
  [[nodiscard]] double external_work() const { return energy_.external_work; }
  /// Energy taken out by viscous damping since t = 0, J.
  [[nodiscard]] double damping_work() const { return energy_.damping_work; }

  /// Whether springs can break (capacities given) or some started broken.
  [[nodiscard]] bool has_rupture() const { return rupture_.enabled(); }
  /// 1 for each broken spring (empty without rupture).
  [[nodiscard]] std::span<const std::uint8_t> broken() const { return rupture_.broken(); }
  [[nodiscard]] std::size_t broken_count() const { return rupture_.broken_count(); }
  /// The particles this process steps, [first, second), in its ids: all of them on one process.
  [[nodiscard]] std::pair<NodeId, NodeId> own_nodes() const;
  /// Likewise the springs of those particles.
  [[nodiscard]] std::pair<std::size_t, std::size_t> own_springs() const;
  /// Spring e's damage D: 1 broken, 0 intact, and in between for a softening
  /// spring past its peak (linear_softening.hpp).
  [[nodiscard]] double spring_damage(SpringId e) const;
  /// Softening springs' largest elongation so far, m (empty: brittle springs).
  [[nodiscard]] std::span<const double> peak_elongation() const { return rupture_.peak_elongation(); }
  [[nodiscard]] std::span<const double> softening_onset() const { return rupture_.softening_onset(); }
  /// Every break so far, in time order (and spring order within a step),
  /// on every process, by the whole lattice's spring ids (a window's own
  /// ids plus StepDomain::spring_offset()).
  [[nodiscard]] const std::vector<SpringBreak>& breaks() const { return rupture_.breaks(); }
  /// Elastic energy the broken springs held when they broke, J: with it the
  /// balance kinetic + elastic + fracture + damping = external work closes.
  [[nodiscard]] double fracture_energy() const { return energy_.fracture_energy; }
  [[nodiscard]] const EnergyAccounts& energy_accounts() const { return energy_; }

  [[nodiscard]] SimulationState state() const;
  /// Continues from a saved state of the same model. Throws
  /// std::invalid_argument if its array sizes do not fit this model.
  void restore(const SimulationState& state);

 private:
  /// How far the present step has gone when its forces' breaks are accounted.
  enum class StepStage { not_stepped, kicked };
  /// The breaks a force evaluation found, to account (account_breaks) once the step is done.
  struct PendingBreaks {
    std::size_t breaks_before;
    double softening_dissipation;
  };
  /// after_drift: v holds the drift velocity v_{n+1/2} (inside step()).
  /// breaks_before: the break log's length before this step's (the damage
  /// update's breaks, at the step's start, are the step's).
  [[nodiscard]] PendingBreaks evaluate_forces(bool want_energy, bool after_drift, std::size_t breaks_before);
  /// The step as separate passes over the arrays (kick and drift, walls,
  /// forces, kick): for the FEM and for models without spring runs.
  /// refresh() less the walls' imposing: forces, breaks and powers from u and
  /// v as they are; with want_energy the force pass sums the elastic energy too.
  void refresh_forces(bool want_energy = false);
  void step_by_passes(bool want_energy, std::size_t breaks_before);
  /// The same step as one sweep over the bands (simulation_sweep.cpp).
  void step_by_sweep(bool want_energy, std::size_t breaks_before);
  /// The sweep's schedule: this process's bands on its threads, and the
  /// crossings at its edges once the neighbours' halo is in.
  void sweep_bands(LatticeForcePass& pass);
  /// Whether other processes step the rest of the lattice: then the FEM's
  /// forces and the elastic energy are summed from this process's part, in
  /// the serial order (on one process, whole, as they always were).
  [[nodiscard]] bool spread_over_processes() const;
  /// After a force evaluation: time stamps and energy of the new breaks.
  /// Times the new breaks and adds them, and the softening springs' damage
  /// (J), to the fracture energy.
  void account_breaks(std::size_t breaks_before, double softening_dissipation, StepStage stage);
  /// The broken count from the flags: over processes each counts its own springs.
  void count_broken();
  /// Whether this process has enough particles of its own for threads to pay (parallel_from_particles).
  [[nodiscard]] bool threads_pay() const;
  /// The springs' and triangles' elastic energy: each band's of this process,
  /// added exactly over all processes (lattice_forces.hpp).
  [[nodiscard]] double springs_elastic_energy() const;
  /// The FEM over MPI ranks: half the exact sum of energy_terms_ (this rank's elements') over the ranks.
  [[nodiscard]] double element_energy_over_ranks() const;
  [[nodiscard]] double damping_power() const;
  /// Twice the kinetic energy of particles [b0, b1) (kinetic_energy.hpp).
  [[nodiscard]] double band_kinetic_energy(NodeId b0, NodeId b1) const;

  LatticeModel model_;
  ForceLayout layout_;
  std::shared_ptr<const InternalForces> internal_forces_;
  /// The processes this one steps beside: a SerialDomain until set_domain.
  std::shared_ptr<StepDomain> domain_;
  std::vector<double> energy_terms_;  ///< over MPI ranks, the FEM: this rank's elements' energy terms
  Boundary boundary_;
  double dt_;
  double damping_;
  std::size_t parallel_from_particles_;
  std::vector<Vec2> u_, v_, f_;
  bool sweep_ = false;                   ///< the fused step (step_by_sweep)
  std::vector<NodeId> band_node_begin_;  ///< the first particle of each band of the model's schedule, then the count
  std::vector<NodeId> sum_band_node_begin_;  ///< SimulationSetup::sum_band_node_begin, or band_node_begin_
  /// A damped step's sweep: each band's twice kinetic energy at its end (the
  /// damping power's), current while band_kinetic_step_ is steps_.
  std::vector<double> band_kinetic_;
  std::int64_t band_kinetic_step_ = -1;
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  EnergyAccounts energy_;
  double elastic_energy_ = 0.0;
  bool elastic_energy_current_ = false;
  ForceWorkspace workspace_;
  RuptureRecord rupture_;
  /// The energy the couplings of triangle t take with it when an edge breaks, J.
  [[nodiscard]] double released_coupling_energy(std::size_t t, StepStage stage) const;
  /// Where a particle was at the step's start, from the present state: u
  /// itself before any step, and after the second kick u - dt v_{n+1/2}
  /// with that kick undone.
  [[nodiscard]] Vec2 displacement_before_step(NodeId node, StepStage stage) const;
};

}  // namespace latdem
