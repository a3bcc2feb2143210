#include "latdem/dem/lattice_forces.hpp"

#include <omp.h>
#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "latdem/core/threads.hpp"
#include "latdem/dem/area_forces.hpp"
#include "latdem/dem/coupling_forces.hpp"
#include "latdem/dem/damaged_triangle_forces.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/spring_runs.hpp"

namespace latdem {

namespace {
const ForceLayout kNoLayout;
}  // namespace

LatticeForcePass::LatticeForcePass(const LatticeModel& m, const ForceLayout* layout, std::span<const Vec2> u,
                                   std::span<Vec2> f, RuptureState* rupture, bool want_energy, ForceWorkspace& ws)
    : m_(m),
      layout_(layout != nullptr ? *layout : kNoLayout),
      terms_(m.terms()),
      u_(u),
      f_(f),
      rupture_(rupture),
      want_energy_(want_energy),
      ws_(ws) {
  const SpringRuns& runs = layout_.runs;
  const IndexedSprings& indexed = layout_.indexed;
  if (m.schedule.empty())
    single_ = single_band(m.node_count(), m.springs.size(), std::max(m.area.size(), m.couplings.size()));
  schedule_ = m.schedule.empty() ? &single_ : &m.schedule;
  const std::size_t bands = schedule_->bands();
  if (ws.slots.size() < 2 * bands) ws.slots.resize(2 * bands);
  for (auto& slot : ws.slots) {
    slot.energy = 0.0;
    slot.softening_dissipation = 0.0;
    slot.breaks.clear();
  }
  // The run pass needs runs over the same bands, and with rupture the
  // springs' capacities in run order (the layout the caller gives; without
  // one, the one-spring-at-a-time pass).
  // Softening central springs have the one-spring-at-a-time pass alone;
  // softening triangle springs the triangles' elements or the indexed pass,
  // whichever their layout has.
  const bool damage = rupture != nullptr && !rupture->tension_scale.empty();
  const bool softening = rupture != nullptr && !rupture->peak_elongation.empty();
  use_elements_ = !layout_.elements.empty() && layout_.elements.size() == 2 * bands &&
                  (rupture == nullptr ||
                   (!softening && layout_.elements.front().breakable() && (!damage || rupture->damage != nullptr)));
  element_damage_ = use_elements_ && damage;
  ws.damage_named = false;
  if (element_damage_) {
    ws.element_damage.sync(layout_.elements, m, *rupture->damage);
    ws.element_candidates.resize(layout_.elements.size());
    for (auto& names : ws.element_candidates) names.clear();
  }
  if (use_elements_ && rupture != nullptr && !element_damage_ &&
      (!ws.broken_slot_current || ws.element_breaks.size() != layout_.elements.size())) {
    if (ws.element_onset.size() != m.springs.size())
      ws.element_onset = spring_break_onsets(m.springs, rupture->capacity);
    ws.element_breaks.resize(layout_.elements.size());
    for (std::size_t p = 0; p < layout_.elements.size(); ++p)
      gather_element_breaks(layout_.elements[p], ws.element_onset, rupture->broken, ws.element_breaks[p]);
    ws.broken_slot_current = true;
  }
  if (use_elements_) {
    // Sized once (grown, never shrunk), one per thread number the bands may run on.
    const auto threads = static_cast<std::size_t>(std::max({1, omp_get_max_threads(), omp_get_num_threads()}));
    if (ws.element_corner.size() < threads) ws.element_corner.resize(threads);
    std::size_t most = 0;
    for (const TriangleElements& e : layout_.elements) most = std::max(most, e.scratch_size());
    for (auto& corner : ws.element_corner)
      if (corner.size() < most) corner.resize(most);
  }
  use_indexed_ = !softening && !indexed.empty() && indexed.bands() == bands && indexed.kinematics == m.kinematics &&
                 terms_.indexed_pass() && (rupture == nullptr || indexed.capacity.size() == indexed.slots());
  use_runs_ = !softening && !damage && !use_indexed_ && !runs.empty() && runs.band_run_crossing.size() == bands &&
              (rupture == nullptr || runs.capacity.size() == runs.slots());
  use_damage_ = damage && use_indexed_;
  ws.damage_measured = false;
  if (use_damage_) {
    const std::size_t slots = indexed.slots();
    ws.damage_h.resize(slots);
    ws.damage_coupling.resize(slots);
    ws.damage_factor.resize(slots);
    ws.damage_g.resize(slots);
    ws.damage_h0.resize(slots);
    ws.damage_changed.assign(slots, 0);
    if (rupture->tension_scale_in_slots.size() == slots) {
      // The damage keeps them in this layout's order.
      damage_scale_ = rupture->tension_scale_in_slots;
      damage_scale_before_ = rupture->tension_scale_before_in_slots;
    } else {
      ws.damage_scale.resize(slots);
      ws.damage_scale_before.resize(slots);
      for (std::size_t k = 0; k < slots; ++k) {
        const SpringId e = indexed.spring_of_slot[k];
        ws.damage_scale[k] = rupture->tension_scale[e];
        ws.damage_scale_before[k] = rupture->tension_scale_before[e];
      }
      damage_scale_ = ws.damage_scale;
      damage_scale_before_ = ws.damage_scale_before;
    }
  }
  if (use_indexed_) {
    // Sized once (grown, never shrunk): the step allocates nothing after its first call.
    // One scratch per thread number the bands may run on: those of a region
    // the pass starts, or of the region it is called in.
    const auto threads = static_cast<std::size_t>(std::max({1, omp_get_max_threads(), omp_get_num_threads()}));
    if (ws.indexed_local.size() < threads) ws.indexed_local.resize(threads);
    for (IndexedScratch& scratch : ws.indexed_local) scratch.reserve(indexed.max_inside_slots);
    ws.indexed_regions.reserve(indexed.region_slots);
    if (rupture != nullptr && (!ws.broken_slot_current || ws.broken_indexed.size() != indexed.slots())) {
      gather_indexed_slots(indexed, rupture->broken, ws.broken_indexed);
      ws.broken_slot_current = true;
    }
  }
  split_ = use_runs_ && rupture == nullptr && terms_.one_end_at_a_time();
  if (use_runs_ && rupture != nullptr) {
    if (!ws.broken_slot_current || ws.broken_slot.size() != runs.slots()) {
      gather_slots(runs, rupture->broken, ws.broken_slot);
      runs_with_broken(runs, ws.broken_slot, ws.run_has_broken);
      ws.broken_slot_current = true;
    }
  }
}

void LatticeForcePass::inside(std::size_t b) {
  run(b, false, b);
}

void LatticeForcePass::crossing(std::size_t b) {
  run(bands() + b, true, b);
}

IndexedDamage LatticeForcePass::workspace_damage() {
  return {damage_scale_,     damage_scale_before_, ws_.damage_h,  ws_.damage_coupling,
          ws_.damage_factor, ws_.damage_g,         ws_.damage_h0, ws_.damage_changed};
}

void LatticeForcePass::complete_received_region(std::size_t b, bool from_below) {
  if (!use_damage_) return;
  const IndexedSprings& S = layout_.indexed;
  const std::size_t k0 = from_below ? S.deferred_begin[b] : S.band_begin[b + 1];
  const std::size_t k1 = from_below ? S.crossing_begin[b] : S.inside_begin[b + 1];
  const std::vector<double>& region_h = ws_.indexed_regions.h;
  const double* h = region_h.data() + S.region_offset[b] + (k0 - S.deferred_begin[b]);
  for (std::size_t k = k0; k < k1; ++k) {
    // As the inside pass's damage stage (indexed_springs.cpp) finds them.
    const double a = tension_factor(h[k - k0], damage_scale_[k]);
    ws_.damage_factor[k] = a;
    ws_.damage_g[k] = a * h[k - k0];
  }
  // And the damaged ones' elongations one step back, for the crossing triangles' dissipation.
  if (rupture_ != nullptr) {
    IndexedDamage damage = workspace_damage();
    IndexedRupture state{ws_.broken_indexed,       rupture_->broken, nullptr,
                         rupture_->drift_velocity, rupture_->dt,     &damage};
    indexed_elongations_before(S, u_, state, k0, k1, h);
  }
}

void LatticeForcePass::crossing_i_ends(std::size_t b) {
  run(bands() + b, true, b, RunEnds::i);
}

void LatticeForcePass::crossing_j_ends(std::size_t b) {
  run(bands() + b, true, b, RunEnds::j);
}

void LatticeForcePass::run(std::size_t slot, bool crossing, std::size_t b, RunEnds ends) {
  // Each task writes only its own workspace slot.
  const BandSchedule& s = *schedule_;
  double e = 0.0;
  if (use_elements_) {
    // The band's scratch is the thread's: bands on one thread run one after the other.
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    if (t >= ws_.element_corner.size())
      throw std::logic_error("more OpenMP threads than the force pass was set up for");
    const std::size_t pass = 2 * b + (crossing ? 1 : 0);
    if (element_damage_) {
      ElementDamage damage{&ws_.element_damage.states()[pass],
                           rupture_->tension_scale,
                           rupture_->tension_scale_before,
                           rupture_->drift_velocity,
                           rupture_->dt,
                           &ws_.element_candidates[pass]};
      ws_.slots[slot].energy =
          add_triangle_element_forces(layout_.elements[pass], u_, f_, ws_.element_corner[t], want_energy_, damage);
      ws_.slots[slot].softening_dissipation = damage.dissipation;
      return;
    }
    ElementRupture state;
    if (rupture_ != nullptr) {
      state = {&ws_.element_breaks[pass], &m_.springs, rupture_->capacity, rupture_->broken, &ws_.slots[slot].breaks,
               rupture_->drift_velocity,  rupture_->dt};
    }
    ws_.slots[slot].energy = add_triangle_element_forces(layout_.elements[pass], u_, f_, ws_.element_corner[t],
                                                         want_energy_, rupture_ != nullptr ? &state : nullptr);
    return;
  }
  if (use_indexed_) {
    IndexedRupture state;
    IndexedDamage damage = workspace_damage();
    if (rupture_ != nullptr) {
      state = {ws_.broken_indexed,       rupture_->broken, &ws_.slots[slot].breaks,
               rupture_->drift_velocity, rupture_->dt,     use_damage_ ? &damage : nullptr};
    }
    IndexedRupture* r = rupture_ != nullptr ? &state : nullptr;
    if (crossing) {
      e = add_indexed_crossing(layout_.indexed, u_, f_, r, b, ws_.indexed_regions, want_energy_);
    } else {
      // The band's scratch is the thread's: bands on one thread run one after the other.
      const auto t = static_cast<std::size_t>(omp_get_thread_num());
      if (t >= ws_.indexed_local.size())
        throw std::logic_error("more OpenMP threads than the force pass was set up for");
      e = add_indexed_inside(layout_.indexed, u_, f_, r, b, ws_.indexed_local[t], ws_.indexed_regions, want_energy_);
    }
    ws_.slots[slot].energy = e;  // the couplings are in the indexed pass; no area terms
    ws_.slots[slot].softening_dissipation = damage.dissipation;
    return;
  }
  if (use_runs_) {
    RunRuptureState run_state;
    if (rupture_ != nullptr) {
      run_state = {layout_.runs.capacity,    ws_.broken_slot, rupture_->broken,  &ws_.slots[slot].breaks,
                   rupture_->drift_velocity, rupture_->dt,    ws_.run_has_broken};
    }
    const std::size_t run_begin = crossing ? layout_.runs.band_run_crossing[b] : layout_.runs.band_run_begin[b];
    const std::size_t run_end = crossing ? layout_.runs.band_run_begin[b + 1] : layout_.runs.band_run_crossing[b];
    e = add_spring_run_forces(layout_.runs, m_.kinematics, u_, f_, rupture_ != nullptr ? &run_state : nullptr,
                              run_begin, run_end, want_energy_, ends);
    if (ends == RunEnds::j) return;  // the i ends' half holds the energy and the area terms: split_ has none
  } else if (rupture_ != nullptr && !rupture_->tension_scale.empty()) {
    // Softening triangle springs: their springs and couplings, with the damage of this step.
    RuptureState local_state = *rupture_;
    local_state.breaks = &ws_.slots[slot].breaks;
    local_state.softening_dissipation = 0.0;
    const std::size_t spring_begin = crossing ? s.spring_last_row[b] : s.spring_begin[b];
    e = add_damaged_spring_forces_range(m_.springs, m_.kinematics, u_, f_, local_state, spring_begin,
                                        s.spring_begin[b + 1], s.node_begin[b + 1],
                                        crossing ? BandPart::crossing : BandPart::inside, want_energy_);
    const std::size_t triangle_begin = crossing ? s.triangle_last_row[b] : s.triangle_begin[b];
    const std::size_t triangle_end = crossing ? s.triangle_begin[b + 1] : s.triangle_last_row[b];
    e += add_damaged_coupling_forces_range(m_.couplings, m_.springs, m_.kinematics, u_, f_, local_state, triangle_begin,
                                           triangle_end, want_energy_);
    ws_.slots[slot].softening_dissipation = local_state.softening_dissipation;
    ws_.slots[slot].energy = e;
    return;
  } else {
    RuptureState local_state;
    if (rupture_ != nullptr) {
      local_state = *rupture_;
      local_state.breaks = &ws_.slots[slot].breaks;
      local_state.softening_dissipation = 0.0;
    }
    const std::size_t spring_begin = crossing ? s.spring_last_row[b] : s.spring_begin[b];
    e = add_spring_forces_range(m_.springs, m_.kinematics, u_, f_, rupture_ != nullptr ? &local_state : nullptr,
                                spring_begin, s.spring_begin[b + 1], s.node_begin[b + 1],
                                crossing ? BandPart::crossing : BandPart::inside, want_energy_);
    ws_.slots[slot].softening_dissipation = local_state.softening_dissipation;
  }
  const std::span<const std::uint8_t> broken =
      rupture_ ? std::span<const std::uint8_t>(rupture_->broken) : std::span<const std::uint8_t>();
  const std::size_t triangle_begin = crossing ? s.triangle_last_row[b] : s.triangle_begin[b];
  const std::size_t triangle_end = crossing ? s.triangle_begin[b + 1] : s.triangle_last_row[b];
  if (terms_.area) {
    e += add_area_forces_range(m_.area, m_.reference_position, m_.kinematics, u_, f_, broken, triangle_begin,
                               triangle_end, want_energy_);
  }
  if (terms_.couplings) {
    e += add_coupling_forces_range(m_.couplings, m_.springs, m_.kinematics, u_, f_, broken, triangle_begin,
                                   triangle_end, want_energy_);
  }
  ws_.slots[slot].energy = e;
}

double LatticeForcePass::finish() {
  ws_.damage_measured = use_damage_;
  ws_.damage_named = element_damage_;
  // Each band's and boundary's sums, added exactly (as every global sum):
  // the same total whatever the threads, or the processes, that made them.
  ExactSum energy, dissipation;
  for (const auto& slot : ws_.slots) {
    energy.add(slot.energy);
    dissipation.add(slot.softening_dissipation);
  }
  if (rupture_ != nullptr) rupture_->softening_dissipation += dissipation.rounded();
  if (rupture_ != nullptr && rupture_->breaks != nullptr) {
    const std::size_t before = rupture_->breaks->size();
    for (const auto& slot : ws_.slots)
      rupture_->breaks->insert(rupture_->breaks->end(), slot.breaks.begin(), slot.breaks.end());
    std::sort(rupture_->breaks->begin() + static_cast<std::ptrdiff_t>(before), rupture_->breaks->end(),
              [](const SpringBreak& x, const SpringBreak& y) { return x.spring < y.spring; });
  }
  return energy.rounded();
}

double compute_lattice_forces(const LatticeModel& m, std::span<const Vec2> u, std::span<Vec2> f, RuptureState* rupture,
                              bool want_energy, ForceWorkspace* workspace, const ForceLayout* layout) {
  ForceWorkspace scratch;
  LatticeForcePass pass(m, layout, u, f, rupture, want_energy, workspace != nullptr ? *workspace : scratch);
  // Vec2{} is all zero bits: memset is the fastest way to clear it.
  static_assert(std::is_trivially_copyable_v<Vec2>);
  std::memset(static_cast<void*>(f.data()), 0, f.size_bytes());
  // A parallel region costs microseconds (3 us on the 2-core machine of
  // docs/performance.md): worth it only for large lattices.
  const bool parallel = m.node_count() >= kThreadsPayFromParticles && omp_get_max_threads() > 1;
  const auto bands = static_cast<std::ptrdiff_t>(pass.bands());
  if (parallel) {
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::ptrdiff_t b = 0; b < bands; ++b) pass.inside(static_cast<std::size_t>(b));
#pragma omp for schedule(static)
      for (std::ptrdiff_t b = 0; b < bands - 1; ++b) pass.crossing(static_cast<std::size_t>(b));
    }
  } else {
    for (std::ptrdiff_t b = 0; b < bands; ++b) pass.inside(static_cast<std::size_t>(b));
    for (std::ptrdiff_t b = 0; b < bands - 1; ++b) pass.crossing(static_cast<std::size_t>(b));
  }
  return pass.finish();
}

void add_lattice_energy_terms(const LatticeModel& m, std::span<const Vec2> u, const EnergyState& state,
                              std::size_t first_band, std::size_t end_band, ExactSum& sum) {
  // A band's springs, then its triangles, each a running sum in order (the
  // range functions'); the bands' sums then exactly.
  const SpringModelTerms terms = m.terms();
  const std::size_t triangles = terms.area ? m.area.size() : terms.couplings ? m.couplings.size() : 0;
  const BandSchedule whole =
      m.schedule.empty() ? single_band(m.node_count(), m.springs.size(), triangles) : BandSchedule{};
  const BandSchedule& bands = m.schedule.empty() ? whole : m.schedule;
  std::vector<Vec2> scratch(u.size());
  RuptureState damaged;
  damaged.tension_scale = state.tension_scale;
  damaged.tension_scale_before = state.tension_scale;
  for (std::size_t b = first_band; b < end_band; ++b) {
    const std::size_t e0 = bands.spring_begin[b], e1 = bands.spring_begin[b + 1];
    const std::size_t t0 = triangles == 0 ? 0 : bands.triangle_begin[b];
    const std::size_t t1 = triangles == 0 ? 0 : bands.triangle_begin[b + 1];
    if (!state.tension_scale.empty()) {
      sum.add(add_damaged_spring_forces_range(m.springs, m.kinematics, u, scratch, damaged, e0, e1, 0, BandPart::all,
                                              true));
      if (t1 > t0)
        sum.add(
            add_damaged_coupling_forces_range(m.couplings, m.springs, m.kinematics, u, scratch, damaged, t0, t1, true));
      continue;
    }
    sum.add(elastic_energy_continued(m.springs, m.kinematics, u, state.broken, state.peak_elongation, e0, e1, 0.0));
    if (t1 > t0 && terms.area)
      sum.add(
          add_area_forces_range(m.area, m.reference_position, m.kinematics, u, scratch, state.broken, t0, t1, true));
    if (t1 > t0 && terms.couplings)
      sum.add(add_coupling_forces_range(m.couplings, m.springs, m.kinematics, u, scratch, state.broken, t0, t1, true));
  }
}

double lattice_elastic_energy(const LatticeModel& m, std::span<const Vec2> u, std::span<const std::uint8_t> broken,
                              std::span<const double> peak_elongation, std::span<const double> tension_scale) {
  ExactSum sum;
  add_lattice_energy_terms(m, u, {broken, peak_elongation, tension_scale}, 0,
                           m.schedule.empty() ? 1 : m.schedule.bands(), sum);
  return sum.rounded();
}

}  // namespace latdem
