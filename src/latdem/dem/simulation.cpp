#include "latdem/dem/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "latdem/dem/area_forces.hpp"
#include "latdem/dem/coupling_forces.hpp"
#include "latdem/dem/damaged_triangle_forces.hpp"
#include "latdem/dem/kinetic_energy.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/serial_domain.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/step_domain.hpp"
#include "latdem/dem/velocity_verlet.hpp"

namespace latdem {

Simulation::Simulation(SimulationSetup setup)
    : model_(std::move(setup.model)),
      internal_forces_(std::move(setup.internal_forces)),
      dt_(setup.dt),
      damping_(setup.damping),
      parallel_from_particles_(setup.parallel_from_particles) {
  // The passes read the model's terms, not which arrays are filled: a model
  // built by hand must fill what its spring model says it has, and nothing else.
  const SpringModelTerms terms = model_.terms();
  const SpringArrays& springs = model_.springs;
  if ((terms.shear ? springs.stiffness_shear.size() != springs.size() : springs.has_shear()) ||
      (!terms.area && !model_.area.empty()) || (!terms.couplings && !model_.couplings.empty())) {
    throw std::invalid_argument(fmt::format("the lattice model's arrays do not hold what springs.model = \"{}\" has",
                                            spring_model_name(model_.spring_model)));
  }
  const std::size_t n = model_.node_count();
  u_.assign(n, {});
  v_.assign(n, {});
  f_.assign(n, {});
  band_node_begin_ =
      model_.schedule.empty() ? std::vector<NodeId>{0, static_cast<NodeId>(n)} : model_.schedule.node_begin;
  boundary_ = Boundary(std::move(setup.walls), std::move(setup.loads), n, band_node_begin_);
  sum_band_node_begin_ = setup.sum_band_node_begin.empty() ? band_node_begin_ : std::move(setup.sum_band_node_begin);
  if (sum_band_node_begin_.size() < 2 || sum_band_node_begin_.front() != 0 || sum_band_node_begin_.back() != n ||
      !std::is_sorted(sum_band_node_begin_.begin(), sum_band_node_begin_.end()))
    throw std::invalid_argument("the bands of the global sums must cut the particles [0, n) in order");
  if (internal_forces_ && (!model_.springs.capacity.empty() || !setup.initially_broken.empty()))
    throw std::invalid_argument("springs cannot break in a discretisation without springs");
  rupture_ = RuptureRecord(model_, setup.initially_broken);
  if (!internal_forces_ && model_.springs.size() > 0) {
    layout_ = build_force_layout(model_, rupture_.softening() && !rupture_.triangle_damage(), rupture_.enabled(),
                                 rupture_.triangle_damage());
    if (rupture_.triangle_damage() && !layout_.indexed.empty())
      rupture_.set_damage_slot_order(layout_.indexed.spring_of_slot);
    sweep_ = setup.fused_step;
    // The sweep adds each band's kinetic energy as it finishes the band.
    if (sweep_ && sum_band_node_begin_ != band_node_begin_)
      throw std::invalid_argument("the DEM's global sums go by the bands of its schedule");
    if (sweep_) band_kinetic_.resize(band_node_begin_.size() - 1);
  }
  domain_ = std::make_shared<SerialDomain>(n, model_.springs.size(), band_node_begin_.size() - 1);
  for (const InitialVelocity& iv : setup.initial_velocities) {
    for (NodeId node : iv.nodes) {
      if (node >= n) throw std::invalid_argument(fmt::format("initial velocity: particle {} does not exist", node));
      const Vec2 free = boundary_.free(node);
      v_[node] = {free.x * iv.velocity.x, free.y * iv.velocity.y};
    }
  }
  refresh();
}

void Simulation::refresh() {
  band_kinetic_step_ = -1;  // v may have been changed
  boundary_.impose(time_, u_, v_);
  refresh_forces();
}

void Simulation::refresh_forces(bool want_energy) {
  const PendingBreaks pending = evaluate_forces(want_energy, false, rupture_.breaks().size());
  account_breaks(pending.breaks_before, pending.softening_dissipation, StepStage::not_stepped);
  energy_.damping_power = damping_power();
}

void Simulation::set_static_state(std::span<const Vec2> u, std::int64_t steps, double t) {
  if (u.size() != u_.size() || steps < 0) throw std::invalid_argument("a static state that does not fit this model");
  band_kinetic_step_ = -1;
  steps_ = steps;
  time_ = t;
  std::copy(u.begin(), u.end(), u_.begin());
  std::fill(v_.begin(), v_.end(), Vec2{});
  workspace_.damage_measured = false;
  workspace_.damage_named = false;
  elastic_energy_current_ = false;
  // The walls are where u has them: the solve prescribed them. The elastic
  // energy from the force pass (a sequentially linear analysis reads it two
  // or three times an event; the pass is the fast one).
  refresh_forces(true);
  energy_.external_work = elastic_energy() + energy_.fracture_energy;
  energy_.damping_work = 0.0;
}

Vec2 Simulation::displacement_before_step(NodeId node, StepStage stage) const {
  if (stage == StepStage::not_stepped) return u_[node];
  // Undo the second half kick of the free components:
  // v_{n+1/2} = (1 + c dt/2) v_{n+1} - (dt/2) f / m. A wall's are its own.
  const double half_dt = 0.5 * dt_;
  const Vec2 v = v_[node];
  const Vec2 undone = (1.0 + damping_ * half_dt) * v - (half_dt * model_.inverse_mass[node]) * f_[node];
  const Vec2 free = boundary_.free(node);
  const Vec2 drift{free.x != 0.0 ? undone.x : v.x, free.y != 0.0 ? undone.y : v.y};
  return u_[node] - dt_ * drift;
}

double Simulation::released_coupling_energy(std::size_t t, StepStage stage) const {
  // The couplings M h_a h_b of a triangle that loses an edge act at the
  // step's start and not at its end: what velocity Verlet's balance needs
  // them to take with them is the trapezoid (1/2) M (h_a0 h_b1 + h_a1 h_b0),
  // as (1/2) K h0 h1 for the spring itself (tensile_rupture.hpp).
  const TriangleCouplingTerms& c = model_.couplings;
  const SpringArrays& s = model_.springs;
  double h0[3], h1[3];
  for (std::size_t edge = 0; edge < 3; ++edge) {
    const SpringId e = c.springs[3 * t + edge];
    h1[edge] = spring_elongation(s, model_.kinematics, u_, e);
    h0[edge] = spring_elongation_for(
        s, model_.kinematics, e,
        displacement_before_step(s.node_j[e], stage) - displacement_before_step(s.node_i[e], stage));
  }
  const auto pair = [&](std::size_t a, std::size_t z) { return 0.5 * (h0[a] * h1[z] + h1[a] * h0[z]); };
  return c.coupling[3 * t] * pair(0, 1) + c.coupling[3 * t + 1] * pair(1, 2) + c.coupling[3 * t + 2] * pair(2, 0);
}

void Simulation::account_breaks(std::size_t breaks_before, double softening_dissipation, StepStage stage) {
  energy_.fracture_energy += softening_dissipation;
  // The triangles' elements set the flag of a spring whose break they
  // record; over processes the others learn of it from the log.
  if (!layout_.elements.empty()) rupture_.mark_broken(breaks_before, *domain_);
  if (rupture_.couplings_to_release(breaks_before)) {
    // A triangle's owner measures it with its upper neighbour's particles'
    // v and f of the step's end (which undo the step).
    domain_->exchange_upper_halo(v_, f_);
    const auto [own_begin, own_end] = own_nodes();
    rupture_.release_couplings(breaks_before, model_, *domain_, own_begin, own_end,
                               [&](std::size_t t) { return released_coupling_energy(t, stage); });
  }
  rupture_.account(breaks_before, time_, energy_);
}

int Simulation::step_threads() const {
  const int available = omp_get_max_threads();
  if (sweep_) {
    // As step_by_sweep decides: at least two of this process's bands per thread.
    const std::size_t bands = domain_->end_band() - domain_->first_band();
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(available), bands / 2);
    return threads > 1 && threads_pay() ? static_cast<int>(threads) : 1;
  }
  // step_by_passes: the kicks and, for the springs, the force pass decide alone.
  return model_.node_count() >= kThreadsPayFromParticles ? available : 1;
}

bool Simulation::spread_over_processes() const {
  return domain_->ranks() > 1;
}

std::pair<NodeId, NodeId> Simulation::own_nodes() const {
  const auto [begin, end] = domain_->owned_nodes(domain_->rank());
  return {begin - domain_->node_offset(), end - domain_->node_offset()};
}

bool Simulation::threads_pay() const {
  const auto [begin, end] = own_nodes();
  return end - begin >= parallel_from_particles_;
}

std::pair<std::size_t, std::size_t> Simulation::own_springs() const {
  const auto [begin, end] = domain_->owned_springs(domain_->rank());
  return {begin - domain_->spring_offset(), end - domain_->spring_offset()};
}

Simulation::PendingBreaks Simulation::evaluate_forces(bool want_energy, bool after_drift, std::size_t breaks_before) {
  RuptureState rupture = rupture_.state(model_, after_drift ? std::span<const Vec2>(v_) : std::span<const Vec2>(), dt_);
  RuptureState* state = rupture_.enabled() ? &rupture : nullptr;
  if (internal_forces_ && spread_over_processes()) {
    // Over MPI ranks (the FEM): this rank's particles' forces from their
    // elements, once the neighbours' u of those elements is in; the energy
    // summed through the ranks in the elements' order.
    domain_->exchange_element_halo(u_);
    const auto [begin, end] = own_nodes();
    internal_forces_->compute_part(u_, f_, domain_->elements(), begin, end, want_energy ? &energy_terms_ : nullptr);
    if (want_energy) elastic_energy_ = element_energy_over_ranks();
  } else if (internal_forces_) {
    const double energy = internal_forces_->compute(u_, f_, want_energy);
    if (want_energy) elastic_energy_ = energy;
  } else {
    const double energy = compute_lattice_forces(model_, u_, f_, state, want_energy, &workspace_, &layout_);
    if (want_energy) elastic_energy_ = energy;
  }
  elastic_energy_current_ = want_energy;
  // Reactions use spring forces alone: a load on a prescribed component goes
  // straight into the wall. Summed band by band, as the fused step does.
  const auto [begin, end] = own_nodes();
  boundary_.measure_reactions(f_, begin, end, *domain_);
  boundary_.sum_reactions();
  boundary_.add_loads(time_, f_);
  return {breaks_before, rupture.softening_dissipation};
}

void Simulation::step(bool want_energy) {
  const std::size_t breaks_before = rupture_.breaks().size();
  // Softening triangle springs: the damage of the step's start, which its forces use.
  if (rupture_.triangle_damage()) {
    // What the last force pass measured at these u, where it was the indexed
    // pass of the whole lattice; over processes each updates its own springs
    // from its particles and halo, and they share what changed.
    const bool spread = spread_over_processes();
    const EdgeMeasures measured{workspace_.damage_h, workspace_.damage_coupling, layout_.indexed.spring_of_slot,
                                layout_.indexed.stiffness_normal};
    if (workspace_.damage_named) {
      // The triangles' elements named the springs whose damage can change
      // (over processes, this one's passes its own springs).
      rupture_.update_damage_named(model_, u_, workspace_.element_candidates);
    } else {
      rupture_.update_damage(model_, u_, step_threads(), workspace_.damage_measured && !spread ? &measured : nullptr);
    }
    if (spread) rupture_.share_damage(*domain_, breaks_before);
  }
  if (sweep_) {
    step_by_sweep(want_energy, breaks_before);
  } else {
    step_by_passes(want_energy, breaks_before);
  }
  energy_.add_damping_step(dt_, damping_power());
}

void Simulation::step_by_passes(bool want_energy, std::size_t breaks_before) {
  const double t_before = time_;
  // Over MPI ranks (the FEM) each rank kicks its own particles.
  const auto [own_begin, own_end] = own_nodes();
  kick_first_half_and_drift(u_, v_, f_, model_.inverse_mass, dt_, damping_, own_begin, own_end);
  ++steps_;
  time_ = static_cast<double>(steps_) * dt_;  // no drift of t from repeated additions
  // Work as force times displacement increment, with the force averaged over
  // the step: exact for the piecewise-linear wall motions (a kink in a table
  // or the start of a ramp) where a power-based rule would not be.
  // v holds v_{n+1/2}, so u_{n+1} - u_n = dt v.
  boundary_.measure_load_work(t_before, time_, dt_, own_begin, own_end, [&](NodeId node) { return v_[node]; });
  domain_->sum_owned_terms(boundary_.load_work_terms());
  energy_.external_work += boundary_.load_work();
  boundary_.impose(time_, u_, v_);
  boundary_.keep_reactions_of_step_start();
  const PendingBreaks pending = evaluate_forces(want_energy, true, breaks_before);
  energy_.external_work += boundary_.wall_work(t_before, time_);
  kick_second_half(v_, f_, model_.inverse_mass, dt_, damping_, own_begin, own_end);
  domain_->complete_watched(u_);
  boundary_.impose(time_, u_, v_);
  // After the kick, as the fused step does: the same state, the same bits.
  account_breaks(pending.breaks_before, pending.softening_dissipation, StepStage::kicked);
}

std::optional<std::string> distributed_step_refusal(const SimulationSetup& setup) {
  if (setup.internal_forces) return std::nullopt;  // the FEM: slabs of the lattice's bands (MpiDomain)
  const bool springs = setup.model.springs.size() > 0;
  if (!springs || !setup.fused_step) return "a run over several processes needs the DEM's fused step";
  if (setup.model.schedule.bands() < 2) return "a run over several processes needs a lattice of two bands or more";
  return std::nullopt;
}

void Simulation::set_domain(std::shared_ptr<StepDomain> domain) {
  if (!sweep_ && !internal_forces_)
    throw std::invalid_argument("this run cannot be spread over processes (distributed_step_refusal says why)");
  const std::size_t bands = band_node_begin_.size() - 1;
  // (The FEM's slabs are of the lattice's bands; its own sums have one band.)
  if (sweep_ && (domain->first_band() >= domain->end_band() || domain->end_band() > bands))
    throw std::invalid_argument("a domain's bands must be a non-empty range of the model's");
  domain_ = std::move(domain);
  // The forces of the start were found without the domain: on a window,
  // the reactions of the bands this process does not own are partial.
  // Each band's reaction from its owner (from the spring forces alone, as
  // refresh() found them), summed over the processes.
  if (sweep_) {
    boundary_.keep_own_band_reactions(domain_->first_band(), domain_->end_band(), *domain_);
    boundary_.sum_reactions();
  }
  count_broken();  // springs started broken (a slit): each once, by its owner
  if (rupture_.triangle_damage() && spread_over_processes()) {
    const auto [e0, e1] = own_springs();
    rupture_.set_damage_own_springs(model_, e0, e1);
  }
}

void Simulation::count_broken() {
  const auto [e0, e1] = own_springs();
  rupture_.count(*domain_, e0, e1);
}

void Simulation::set_load_factor(std::size_t k, TimeFunction factor) {
  boundary_.set_load_factor(k, std::move(factor));
}

SimulationState Simulation::state() const {
  return {steps_,
          u_,
          v_,
          f_,
          boundary_.reactions(),
          energy_,
          {rupture_.broken().begin(), rupture_.broken().end()},
          rupture_.breaks(),
          {rupture_.peak_elongation().begin(), rupture_.peak_elongation().end()},
          {rupture_.softening_onset().begin(), rupture_.softening_onset().end()}};
}

void Simulation::restore(const SimulationState& s) {
  if (s.u.size() != u_.size() || s.v.size() != v_.size() || s.f.size() != f_.size() ||
      s.reactions.size() != boundary_.reactions().size() || s.broken.size() != rupture_.broken().size() ||
      s.peak_elongation.size() != rupture_.peak_elongation().size() ||
      s.softening_onset.size() != rupture_.softening_onset().size() || s.steps < 0) {
    throw std::invalid_argument("the saved state does not fit this model");
  }
  band_kinetic_step_ = -1;
  steps_ = s.steps;
  time_ = static_cast<double>(steps_) * dt_;
  u_ = s.u;
  v_ = s.v;
  f_ = s.f;
  boundary_.restore_reactions(s.reactions);
  energy_ = s.energy;
  rupture_.restore(model_, s.broken, s.breaks, s.peak_elongation, s.softening_onset);
  workspace_.broken_slot_current = false;
  workspace_.damage_measured = false;  // measured at other positions
  workspace_.damage_named = false;
  count_broken();
  elastic_energy_current_ = false;
}

double Simulation::damping_power() const {
  // Every step: over MPI ranks one reduction (kinetic_energy).
  if (damping_ == 0.0) return 0.0;
  return 2.0 * damping_ * kinetic_energy();
}

double Simulation::band_kinetic_energy(NodeId b0, NodeId b1) const {
  return twice_kinetic_energy(model_.mass, v_, boundary_.free_components(), b0, b1);
}

double Simulation::kinetic_energy() const {
  // Each band's particles in order, then the bands' sums added exactly
  // (core/exact_sum.hpp): the bands are fixed by the lattice and every
  // process owns whole ones, so the bits are the same on any number of
  // processes (and of threads), and over MPI ranks the total is one
  // reduction. A band partly held is a window's halo, which its owner adds.
  // The sweep of a damped step has each band's sum already (sweep_bands).
  const auto [first, last] = own_nodes();
  const bool swept = band_kinetic_step_ == steps_;
  ExactSum sum;
  for (std::size_t b = 0; b + 1 < sum_band_node_begin_.size(); ++b) {
    const NodeId b0 = std::max(sum_band_node_begin_[b], first), b1 = std::min(sum_band_node_begin_[b + 1], last);
    if (b0 >= b1) continue;
    if (b0 != sum_band_node_begin_[b] || b1 != sum_band_node_begin_[b + 1])
      throw std::logic_error("a process owns part of a band of the global sums");
    sum.add(swept ? band_kinetic_[b] : band_kinetic_energy(b0, b1));
  }
  return 0.5 * domain_->exact_sum(sum);
}

double Simulation::elastic_energy() {
  if (!elastic_energy_current_) {
    if (internal_forces_ && !spread_over_processes()) {
      std::vector<Vec2> scratch(u_.size());
      elastic_energy_ = internal_forces_->compute(u_, scratch, true);
    } else if (internal_forces_) {
      // The FEM: the u its elements read of the neighbours' particles is still the step's.
      std::vector<Vec2> scratch(u_.size());
      const auto [begin, end] = own_nodes();
      internal_forces_->compute_part(u_, scratch, domain_->elements(), begin, end, &energy_terms_);
      elastic_energy_ = element_energy_over_ranks();
    } else {
      elastic_energy_ = springs_elastic_energy();
    }
    elastic_energy_current_ = true;
  }
  return elastic_energy_;
}

double Simulation::element_energy_over_ranks() const {
  // Each term once, added exactly, as the FEM's own pass on one process does.
  ExactSum twice;
  for (const double term : energy_terms_) twice.add(term);
  return 0.5 * domain_->exact_sum(twice);
}

double Simulation::springs_elastic_energy() const {
  // This process's bands, each band's sums in order, added exactly
  // (lattice_elastic_energy on one process): over MPI ranks one reduction,
  // the halo's u being the step's (exchanged before its forces), so the
  // triangles at a rank's edges read what one process would.
  const EnergyState state = rupture_.triangle_damage() ? EnergyState{{}, {}, rupture_.tension_scale()}
                                                       : EnergyState{rupture_.broken(), rupture_.peak_elongation(), {}};
  ExactSum sum;
  add_lattice_energy_terms(model_, u_, state, domain_->first_band(), domain_->end_band(), sum);
  return domain_->exact_sum(sum);
}

double Simulation::spring_damage(SpringId e) const {
  return rupture_.damage(model_.springs, e);
}

}  // namespace latdem
