// The fused step: one velocity-Verlet step as a single sweep over the bands
// of the lattice (band_schedule.hpp), so that each band's particles are
// kicked, drifted, given their forces and kicked again while they are in
// the cache, instead of four passes over arrays that do not fit in it.
//
// Sweeping the bands b = 0, 1, ...: kick and drift band b + 1 (its forces of
// the last step are still in f; then clear them), the springs inside band b,
// the springs crossing from band b - 1 into b; band b - 1 now has all its
// forces: its wall reactions, loads, second half kick. Every particle gets
// the same operations in the same order as in step_by_passes, except the sums
// whose order is fixed by the bands here and there alike (forces, reactions).
//
// On T threads the bands are cut into T groups of at least two; each thread
// sweeps its group, leaving the springs across group boundaries; after one
// barrier the springs across each boundary are done (each thread its own
// particles' ends where the pass can split them, else the thread below the
// boundary both) and the two bands beside it finished. A band's first and
// last rows differ (bands have two rows or more), so each particle still
// gets its forces in the same order: the result is bitwise the same for any
// number of threads. Over processes the same holds for this process's bands,
// whose edges wait for the neighbours' halo (sweep_bands).
#include <omp.h>
#include <algorithm>

#include "latdem/dem/simulation.hpp"
#include "latdem/dem/step_domain.hpp"
#include "latdem/dem/velocity_verlet.hpp"

namespace latdem {

void Simulation::step_by_sweep(bool want_energy, std::size_t breaks_before) {
  const double t_before = time_;
  // The loads' work uses the drift velocity v_{n+1/2} of their particles:
  // computed here, ahead of the kick, exactly as the kick will compute it.
  // Each term comes from its particle's process; the sum, in the same order
  // on every process, once every term is in (complete_step).
  const double half_dt = 0.5 * dt_;
  const double keep = 1.0 - damping_ * half_dt;
  const auto [owned_begin, owned_end] = own_nodes();
  boundary_.measure_load_work(t_before, static_cast<double>(steps_ + 1) * dt_, dt_, owned_begin, owned_end,
                              [&](NodeId node) {
                                const double a = half_dt * model_.inverse_mass[node];
                                return Vec2{keep * v_[node].x + a * f_[node].x, keep * v_[node].y + a * f_[node].y};
                              });
  ++steps_;
  time_ = static_cast<double>(steps_) * dt_;
  boundary_.keep_reactions_of_step_start();
  boundary_.move_to(time_);  // the walls and loads at the new time, once for all bands

  RuptureState rupture = rupture_.state(model_, v_, dt_);
  LatticeForcePass pass(model_, &layout_, u_, f_, rupture_.enabled() ? &rupture : nullptr, want_energy, workspace_);
  sweep_bands(pass);
  band_kinetic_step_ = damping_ != 0.0 ? steps_ : -1;
  domain_->complete_step(workspace_.slots, boundary_.band_reactions(), boundary_.stride(), boundary_.load_work_terms(),
                         u_);
  energy_.external_work += boundary_.load_work();
  const double energy = pass.finish();
  if (want_energy) elastic_energy_ = energy;
  elastic_energy_current_ = want_energy;
  account_breaks(breaks_before, rupture.softening_dissipation, StepStage::kicked);
  boundary_.sum_reactions();
  energy_.external_work += boundary_.wall_work(t_before, time_);
}

void Simulation::sweep_bands(LatticeForcePass& pass) {
  const std::size_t bands = pass.bands();
  const std::vector<NodeId>& node_begin = band_node_begin_;
  const auto start_band = [&](std::size_t b) {
    kick_band_first_half_drift_and_clear_force(u_, v_, f_, model_.inverse_mass, dt_, damping_, node_begin[b],
                                               node_begin[b + 1]);
    boundary_.impose_in_band(b, u_, v_);
  };
  const auto finish_band = [&](std::size_t b) {
    boundary_.measure_band_reactions(b, f_);
    boundary_.add_loads_in_band(b, f_);
    kick_band_second_half(v_, f_, model_.inverse_mass, dt_, damping_, node_begin[b], node_begin[b + 1]);
    boundary_.impose_in_band(b, u_, v_);
    // The damping power's kinetic energy, while the band's v is in cache.
    if (damping_ != 0.0) band_kinetic_[b] = band_kinetic_energy(node_begin[b], node_begin[b + 1]);
  };

  // This process's bands [g0, g1): all of them on one process. Where other
  // processes hold bands beside them, the edge bands drift first, so that
  // their halo travels while the interior's forces are computed, and the
  // crossings at the edges wait for the neighbours' halo.
  const std::size_t g0 = domain_->first_band(), g1 = domain_->end_band();
  const bool remote_below = g0 > 0, remote_above = g1 < bands;
  const bool remote = remote_below || remote_above;
  const auto early = [&](std::size_t b) { return remote && (b == g0 || b == g1 - 1); };
  if (remote) {
    start_band(g0);
    if (g1 - 1 > g0) start_band(g1 - 1);
    domain_->start_halo(u_, v_);
    // The edge bands' inside forces first: the indexed pass's crossings read
    // what they measured, which then travels while the interior is computed.
    pass.inside(g0);
    if (g1 - 1 > g0) pass.inside(g1 - 1);
    if (pass.indexed()) domain_->start_region_halo(pass.region_h(), layout_.indexed);
    // (Softening triangle springs read their scales, shared at the step's
    // start, not the flags; the triangles' elements their edges' own states.)
    if (rupture_.enabled() && model_.terms().triangle_terms() && !rupture_.triangle_damage() && !pass.elements()) {
      if (pass.indexed()) {
        domain_->start_broken_slot_halo(workspace_.broken_indexed, rupture_.broken_flags(), layout_.indexed);
      } else {
        domain_->start_broken_halo(rupture_.broken_flags());
      }
    }
  }

  // Bands [a, e) of one thread, in order: kick and drift band b + 1, the
  // springs inside band b, the crossing from b - 1; band b - 1 then has all
  // its forces and is finished. Band a waits for the crossing below it where
  // a > 0, band e - 1 for the one above where e < bands. `progress`: let the
  // halo's messages move on before each band (an MPI library moves a large
  // message only inside its calls: without this the halo would travel only
  // once the interior is done).
  const auto sweep_group = [&](std::size_t a, std::size_t e, bool progress) {
    for (std::size_t b = a; b < e; ++b) {
      if (progress) domain_->progress();
      if (b == a && !early(b)) start_band(b);
      if (b + 1 < e && !early(b + 1)) start_band(b + 1);
      if (!early(b)) pass.inside(b);
      if (b > a) {
        pass.crossing(b - 1);
        if (b - 1 > a || a == 0) finish_band(b - 1);
      }
    }
    if (e == bands && (e - 1 > a || a == 0)) finish_band(e - 1);
  };
  // Thread t of n sweeps its group of at least two bands; after one barrier
  // it does the crossings between its group and its neighbours' and finishes
  // the bands beside them; thread 0, which moves the messages (MPI is
  // initialised MPI_THREAD_FUNNELED), does the crossings at the process's
  // edges once the neighbours' halo is in, and finishes the edge bands.
  const auto thread_part = [&](std::size_t t, std::size_t n) {
    const auto group_begin = [&](std::size_t k) { return g0 + (g1 - g0) * k / n; };
    sweep_group(group_begin(t), group_begin(t + 1), remote && t == 0);
    if (n > 1) {
#pragma omp barrier
      if (pass.can_split_crossing()) {
        // Each thread gives the springs across its two boundaries the forces
        // on its own particles: it reads a row of its neighbours' u and
        // writes nothing of theirs, so no cache line changes cores twice.
        if (t + 1 < n) {
          pass.crossing_i_ends(group_begin(t + 1) - 1);
          finish_band(group_begin(t + 1) - 1);
        }
        if (t > 0) {
          pass.crossing_j_ends(group_begin(t) - 1);
          finish_band(group_begin(t));
        }
      } else if (t + 1 < n) {
        const std::size_t boundary = group_begin(t + 1) - 1;
        pass.crossing(boundary);
        finish_band(boundary);
        finish_band(boundary + 1);
      }
    }
    if (t == 0 && remote) {
      domain_->finish_halo();
      if (remote_below) pass.complete_received_region(g0 - 1, true);
      if (remote_above) pass.complete_received_region(g1 - 1, false);
      if (remote_below) pass.crossing(g0 - 1);
      if (remote_above) pass.crossing(g1 - 1);
      if (remote_below) finish_band(g0);
      if (remote_above && !(g1 - 1 == g0 && remote_below)) finish_band(g1 - 1);
    }
  };

  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(omp_get_max_threads()), (g1 - g0) / 2);
  if (threads > 1 && threads_pay()) {
#pragma omp parallel num_threads(static_cast <int>(threads))
    thread_part(static_cast<std::size_t>(omp_get_thread_num()), static_cast<std::size_t>(omp_get_num_threads()));
  } else {
    thread_part(0, 1);
  }
}

}  // namespace latdem
