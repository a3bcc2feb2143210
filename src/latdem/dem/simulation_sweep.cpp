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
// barrier each thread does the boundary above its group and finishes the two
// bands beside it. A band's first and last rows differ (bands have two rows
// or more), so each particle still gets its forces in the same order: the
// result is bitwise the same for any number of threads.
#include <omp.h>
#include <algorithm>
#include <cstring>

#include "latdem/dem/simulation.hpp"
#include "latdem/dem/step_domain.hpp"
#include "latdem/dem/velocity_verlet.hpp"

namespace latdem {

void Simulation::step_by_sweep(bool want_energy) {
  const double t_before = time_;
  const double half_dt = 0.5 * dt_;
  const double keep = 1.0 - damping_ * half_dt;
  // The loads' work uses the drift velocity v_{n+1/2} of their particles:
  // computed here, ahead of the kick, exactly as the kick will compute it.
  // Over several processes each term comes from its particle's process, and
  // the sum, in the same order, once every term is in (complete_step).
  const auto [owned_begin, owned_end] = own_nodes();
  double load_work = 0.0;
  if (domain_) std::fill(load_work_terms_.begin(), load_work_terms_.end(), 0.0);
  for (std::size_t l = 0; l < loads_.size(); ++l) {
    const NodalLoad& load = loads_[l];
    const Vec2 mean = 0.5 * (load.force_at(t_before) + load.force_at(static_cast<double>(steps_ + 1) * dt_));
    for (std::size_t k = 0; k < load.nodes.size(); ++k) {
      const NodeId node = load.nodes[k];
      if (domain_ && (node < owned_begin || node >= owned_end)) continue;
      const Vec2 force = load.on(k, mean);
      const double a = half_dt * model_.inverse_mass[node];
      const double vx = keep * v_[node].x + a * f_[node].x, vy = keep * v_[node].y + a * f_[node].y;
      const double w = dt_ * (force.x * free_[node].x * vx + force.y * free_[node].y * vy);
      if (domain_) {
        load_work_terms_[load_term(l, k)] = w;
      } else {
        load_work += w;
      }
    }
  }
  if (!domain_) energy_.external_work += load_work;
  ++steps_;
  time_ = static_cast<double>(steps_) * dt_;
  reactions_before_ = reactions_;

  // Walls and loads at the new time, evaluated once for all bands.
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_motion_[w] = wall_motion_at(walls_[w], time_);
  for (std::size_t l = 0; l < loads_.size(); ++l) load_force_[l] = loads_[l].force_at(time_);

  const std::size_t breaks_before = breaks_.size();
  RuptureState rupture = rupture_state(true);
  LatticeForcePass pass(model_, &layout_, u_, f_, broken_.empty() ? nullptr : &rupture, want_energy, workspace_);
  const std::size_t bands = pass.bands();
  const std::vector<NodeId>& node_begin = band_node_begin_;

  const auto impose_walls = [&](std::size_t b) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      impose_wall_motion(walls_[w], wall_motion_[w], wall_nodes_in_band(w, b), u_, v_);
    }
  };
  const auto start_band = [&](std::size_t b) {
    kick_first_half_drift_and_clear_force(u_, v_, f_, model_.inverse_mass, dt_, damping_, node_begin[b],
                                          node_begin[b + 1]);
    impose_walls(b);
  };
  const auto finish_band = [&](std::size_t b) {
    band_reactions(b);
    for (std::size_t l = 0; l < loads_.size(); ++l) {
      const std::vector<NodeId>& nodes = load_nodes_[l];
      const NodalLoad& load = loads_[l];
      for (std::size_t k = load_band_begin_[l][b]; k < load_band_begin_[l][b + 1]; ++k)
        f_[nodes[k]] += load.on(k, load_force_[l]);
    }
    kick_second_half(v_, f_, model_.inverse_mass, dt_, damping_, node_begin[b], node_begin[b + 1]);
    impose_walls(b);
  };
  // Bands [g0, g1) of one thread; with g0 > 0 band g0 waits for the boundary
  // below it, with g1 < bands band g1 - 1 for the boundary above.
  // `done(b)`: band b is already started and has its inside forces (a
  // process's edge bands, whose halo goes out first). `progress`: let the
  // halo's messages move on before each band (an MPI library moves a large
  // message only inside its calls: without this the halo would travel only
  // once the interior is done).
  const auto sweep_group = [&](std::size_t g0, std::size_t g1, const auto& done, bool progress = false) {
    for (std::size_t b = g0; b < g1; ++b) {
      if (progress) domain_->progress();
      if (b == g0 && !done(b)) start_band(b);
      if (b + 1 < g1 && !done(b + 1)) start_band(b + 1);
      if (!done(b)) pass.inside(b);
      if (b > g0) {
        pass.crossing(b - 1);
        if (b - 1 > g0 || g0 == 0) finish_band(b - 1);
      }
    }
    if (g1 == bands && (g1 - 1 > g0 || g0 == 0)) finish_band(g1 - 1);
  };

  const auto none_done = [](std::size_t) { return false; };
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(omp_get_max_threads()), bands / 2);
  if (domain_) {
    // This process's bands [g0, g1): the edge bands drift first, so that
    // their halo travels while the interior forces are computed; the
    // crossings at the edges wait for the neighbours' halo.
    const std::size_t g0 = domain_->first_band(), g1 = domain_->end_band();
    start_band(g0);
    if (g1 - 1 > g0) start_band(g1 - 1);
    domain_->start_halo(u_, v_);
    // The edge bands' inside forces first: the indexed pass's crossings read
    // what they measured, which then travels while the interior is computed.
    pass.inside(g0);
    if (g1 - 1 > g0) pass.inside(g1 - 1);
    if (pass.indexed()) domain_->start_region_halo(pass.region_h(), layout_.indexed);
    if (!broken_.empty() && model_.terms().triangle_terms()) {
      if (pass.indexed()) {
        domain_->start_broken_slot_halo(workspace_.broken_indexed, broken_, layout_.indexed);
      } else {
        domain_->start_broken_halo(broken_);
      }
    }
    const auto is_edge = [&](std::size_t b) { return b == g0 || b == g1 - 1; };
    // What sweep_group leaves: band a (a > 0) and band e - 1 (e < bands),
    // which wait for the crossings beside their group.
    const auto finish_group_edges = [&](std::size_t a, std::size_t e) {
      if (a > 0) finish_band(a);
      if (e < bands && !(e - 1 == a && a > 0)) finish_band(e - 1);
    };
    const auto edge_crossings = [&] {
      domain_->finish_halo();
      if (g0 > 0) pass.crossing(g0 - 1);
      if (g1 < bands) pass.crossing(g1 - 1);
    };
    const std::size_t group_threads =
        std::min<std::size_t>(static_cast<std::size_t>(omp_get_max_threads()), (g1 - g0) / 2);
    if (group_threads > 1 && threads_pay()) {
#pragma omp parallel num_threads(static_cast <int>(group_threads))
      {
        const auto t = static_cast<std::size_t>(omp_get_thread_num());
        const std::size_t n = static_cast<std::size_t>(omp_get_num_threads());
        const auto group_begin = [&](std::size_t k) { return g0 + (g1 - g0) * k / n; };
        // Thread 0 is the one that initialised MPI (MPI_THREAD_FUNNELED): it moves the halo on.
        sweep_group(group_begin(t), group_begin(t + 1), is_edge, t == 0);
#pragma omp barrier
        if (t + 1 < n) pass.crossing(group_begin(t + 1) - 1);
          // The messages on the thread that initialised MPI (MPI_THREAD_FUNNELED).
#pragma omp master
        edge_crossings();
#pragma omp barrier
        finish_group_edges(group_begin(t), group_begin(t + 1));
      }
    } else {
      sweep_group(g0, g1, is_edge, true);
      edge_crossings();
      finish_group_edges(g0, g1);
    }
    domain_->complete_step(workspace_.slots, band_reactions_, reaction_stride(), load_work_terms_, u_);
    for (const double w : load_work_terms_) load_work += w;
    energy_.external_work += load_work;
  } else if (threads > 1 && threads_pay()) {
#pragma omp parallel num_threads(static_cast <int>(threads))
    {
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      const std::size_t group_threads = static_cast<std::size_t>(omp_get_num_threads());
      const auto group_begin = [&](std::size_t k) { return bands * k / group_threads; };
      sweep_group(group_begin(t), group_begin(t + 1), none_done);
#pragma omp barrier
      if (pass.can_split_crossing()) {
        // Each thread gives the springs across its two boundaries the forces
        // on its own particles: it reads a row of its neighbours' u and
        // writes nothing of theirs, so no cache line changes cores twice.
        if (t + 1 < group_threads) {
          pass.crossing_i_ends(group_begin(t + 1) - 1);
          finish_band(group_begin(t + 1) - 1);
        }
        if (t > 0) {
          pass.crossing_j_ends(group_begin(t) - 1);
          finish_band(group_begin(t));
        }
      } else if (t + 1 < group_threads) {
        const std::size_t boundary = group_begin(t + 1) - 1;
        pass.crossing(boundary);
        finish_band(boundary);
        finish_band(boundary + 1);
      }
    }
  } else {
    sweep_group(0, bands, none_done);
  }

  const double energy = pass.finish();
  if (want_energy) elastic_energy_ = energy;
  elastic_energy_current_ = want_energy;
  account_breaks(breaks_before, rupture.softening_dissipation, StepStage::kicked);
  sum_reactions();
  energy_.external_work += wall_work(t_before);
}

}  // namespace latdem
