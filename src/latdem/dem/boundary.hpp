#pragma once
// The plate's boundary in a run: the rigid walls, which prescribe
// displacement components of their particles, and the loads, which add
// forces to theirs; what the walls take from the springs (the reactions);
// the work both do. The fused step meets them band by band of the lattice's
// schedule, the step by passes all at once, each particle in the same order:
// the same bits.
#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/dem/nodal_load.hpp"
#include "latdem/dem/rigid_wall.hpp"

namespace latdem {

class StepDomain;

class Boundary {
 public:
  Boundary() = default;
  /// On a lattice of `nodes` particles cut into bands at `band_node_begin`
  /// (their first particles, then the count). Throws std::invalid_argument
  /// when two walls prescribe the same component of a particle, or a load's
  /// weights or places do not match its particles.
  Boundary(std::vector<RigidWall> walls, std::vector<NodalLoad> loads, std::size_t nodes,
           std::vector<NodeId> band_node_begin);

  [[nodiscard]] const std::vector<RigidWall>& walls() const { return walls_; }
  [[nodiscard]] const std::vector<NodalLoad>& loads() const { return loads_; }
  /// 1 for each of particle n's components that is free, 0 for one a wall prescribes.
  [[nodiscard]] Vec2 free(NodeId n) const { return free_[n]; }
  [[nodiscard]] std::span<const Vec2> free_components() const { return free_; }
  /// Replaces load k's factor of time from the next step on.
  void set_load_factor(std::size_t k, TimeFunction factor);

  /// The walls' particles where the walls are at time t, all of them.
  void impose(double t, std::span<Vec2> u, std::span<Vec2> v) const;
  /// f += every load at time t.
  void add_loads(double t, std::span<Vec2> f) const;
  /// The walls' motion and the loads' forces at time t, for the band calls below.
  void move_to(double t);
  void impose_in_band(std::size_t band, std::span<Vec2> u, std::span<Vec2> v) const;
  void add_loads_in_band(std::size_t band, std::span<Vec2> f) const;

  /// Wall w's reaction at the present time: the sum of the spring forces on its particles, N.
  [[nodiscard]] Vec2 reaction(std::size_t w) const { return reactions_[w]; }
  [[nodiscard]] const std::vector<Vec2>& reactions() const { return reactions_; }
  /// A saved state's reactions (as many as walls).
  void restore_reactions(const std::vector<Vec2>& reactions) { reactions_ = reactions; }
  /// The reactions of band b's wall particles, from the spring forces f.
  void measure_band_reactions(std::size_t band, std::span<const Vec2> f);
  /// Every band's, where each process holds the forces of its own
  /// particles [begin, end) alone: each wall particle's force from its
  /// process, summed over the processes, then per band in the serial order.
  /// Where each process holds only its window of the lattice (one band, the
  /// FEM's), the walls' particles it owns, gathered in the processes'
  /// order: the whole wall's, in the serial order.
  void measure_reactions(std::span<const Vec2> f, NodeId begin, NodeId end, StepDomain& domain);
  /// The bands [first_band, end_band) are this process's: the others' band
  /// reactions come from their processes (a run just spread over them).
  void keep_own_band_reactions(std::size_t first_band, std::size_t end_band, StepDomain& domain);
  /// The reactions from the band reactions, the bands in order.
  void sum_reactions();
  /// The band reactions as the step's completion fills them (StepDomain::complete_step): stride() entries a band.
  [[nodiscard]] std::span<Vec2> band_reactions() { return band_reactions_; }
  /// 64 bytes apart, so that threads finishing neighbouring bands never write the same cache line.
  [[nodiscard]] std::size_t stride() const { return walls_.size() + 4; }

  /// Marks the start of a step: its wall work averages these reactions with the step's end's.
  void keep_reactions_of_step_start() { reactions_before_ = reactions_; }
  /// The loads' work over the step [t_before, t_after], one term per
  /// particle of each whole load, for this process's particles [begin, end)
  /// (zero for the others'): the force averaged over the step times dt times
  /// the free components of drift_velocity(node), v_{n+1/2}.
  template <class DriftVelocity>
  void measure_load_work(double t_before, double t_after, double dt, NodeId begin, NodeId end,
                         DriftVelocity&& drift_velocity);
  /// The terms of the last measure_load_work, made whole by the step's completion over processes.
  [[nodiscard]] std::span<double> load_work_terms() { return load_work_terms_; }
  /// Their sum, in the terms' order: J.
  [[nodiscard]] double load_work() const;
  /// The walls' work on the plate over [t_before, t]: each wall holds its
  /// particles against the springs with -R, R averaged over the step. J.
  [[nodiscard]] double wall_work(double t_before, double t) const;

 private:
  void measure_window_reactions(std::span<const Vec2> f, NodeId begin, NodeId end, StepDomain& domain);
  /// Where load l's particle k puts its work term.
  [[nodiscard]] std::size_t load_term(std::size_t l, std::size_t k) const;
  /// Wall w's particles in band b, ascending.
  [[nodiscard]] std::span<const NodeId> wall_nodes_in_band(std::size_t w, std::size_t b) const {
    return std::span<const NodeId>(wall_nodes_[w])
        .subspan(wall_band_begin_[w][b], wall_band_begin_[w][b + 1] - wall_band_begin_[w][b]);
  }

  std::vector<RigidWall> walls_;
  std::vector<NodalLoad> loads_;
  std::vector<Vec2> free_;  ///< 1 for a free component, 0 for one a wall prescribes
  // Walls and loads by band: each wall's (load's) particles in ascending
  // order, and where each band starts in them.
  std::vector<NodeId> band_node_begin_;
  std::vector<std::vector<NodeId>> wall_nodes_, load_nodes_;
  std::vector<std::vector<std::size_t>> wall_band_begin_, load_band_begin_;
  std::vector<WallMotion> wall_motion_;  ///< at the time of the step in progress
  std::vector<Vec2> load_force_;         ///< likewise
  std::vector<Vec2> reactions_, reactions_before_;
  std::vector<Vec2> band_reactions_;          ///< band * stride() + wall
  std::vector<double> reaction_terms_;        ///< over processes: per wall particle, x and y
  std::vector<double> gathered_terms_;        ///< over windows: each process's counts per wall, then its terms
  std::vector<double> load_work_terms_;       ///< per load particle, in order (of the whole loads)
  std::vector<std::size_t> load_term_begin_;  ///< where each load's terms start in load_work_terms_
};

template <class DriftVelocity>
void Boundary::measure_load_work(double t_before, double t_after, double dt, NodeId begin, NodeId end,
                                 DriftVelocity&& drift_velocity) {
  std::fill(load_work_terms_.begin(), load_work_terms_.end(), 0.0);
  for (std::size_t l = 0; l < loads_.size(); ++l) {
    const NodalLoad& load = loads_[l];
    const Vec2 mean = 0.5 * (load.force_at(t_before) + load.force_at(t_after));
    for (std::size_t k = 0; k < load.nodes.size(); ++k) {
      const NodeId node = load.nodes[k];
      if (node < begin || node >= end) continue;
      const Vec2 force = load.on(k, mean);
      const Vec2 v = drift_velocity(node);
      load_work_terms_[load_term(l, k)] = dt * (force.x * free_[node].x * v.x + force.y * free_[node].y * v.y);
    }
  }
}

}  // namespace latdem
