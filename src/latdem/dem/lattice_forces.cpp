#include "latdem/dem/lattice_forces.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <omp.h>

#include "latdem/dem/area_forces.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/spring_runs.hpp"

namespace latdem {

double compute_lattice_forces(const LatticeModel& m, std::span<const Vec2> u, std::span<Vec2> f, RuptureState* rupture,
                              bool want_energy, ForceWorkspace* workspace) {
  const BandSchedule local = m.schedule.empty() ? single_band(m.node_count(), m.springs.size(), m.area.size()) : BandSchedule{};
  const BandSchedule& s = m.schedule.empty() ? local : m.schedule;
  const std::size_t bands = s.bands();
  ForceWorkspace scratch;
  ForceWorkspace& ws = workspace != nullptr ? *workspace : scratch;
  ws.energy.assign(2 * bands, 0.0);
  if (ws.breaks.size() < 2 * bands) ws.breaks.resize(2 * bands);
  for (auto& b : ws.breaks) b.clear();
  const std::span<const std::uint8_t> broken =
      rupture ? std::span<const std::uint8_t>(rupture->broken) : std::span<const std::uint8_t>();
  // A parallel region costs microseconds a step: measured on this 2-core
  // machine, two threads lose on the Section 4 plate (13716 springs: 1.57 s
  // against 1.88 s) and win 1.4x at 220000 springs.
  // The run pass needs runs over the same bands, and with rupture the
  // springs' capacities in run order.
  const bool use_runs = !m.runs.empty() && m.runs.band_run_crossing.size() == bands &&
                        (rupture == nullptr || m.runs.capacity.size() == m.runs.slots() ||
                         rupture->capacity.size() == m.springs.size());
  std::span<const double> rupture_capacity_slots;
  if (use_runs && rupture != nullptr) {
    if (!ws.broken_slot_current || ws.broken_slot.size() != m.runs.slots()) {
      gather_slots(m.runs, rupture->broken, ws.broken_slot);
      ws.broken_slot_current = true;
    }
    if (m.runs.capacity.empty()) {
      // Capacities not in the model (a slit alone breaks springs): all the same.
      if (ws.capacity_slot.size() != m.runs.slots()) ws.capacity_slot.resize(m.runs.slots());
      for (std::size_t k = 0; k < m.runs.slots(); ++k) ws.capacity_slot[k] = rupture->capacity[m.runs.spring_of_slot[k]];
      rupture_capacity_slots = ws.capacity_slot;
    }
  }
  const bool parallel = m.springs.size() > 50000 && omp_get_max_threads() > 1;
  // Vec2{} is all zero bits: memset is the fastest way to clear it.
  static_assert(std::is_trivially_copyable_v<Vec2>);
  std::memset(static_cast<void*>(f.data()), 0, f.size_bytes());

  // One task per band, then one per boundary; each writes only its own
  // workspace slot, and every particle gets its forces in the same order.
  const auto run = [&](std::size_t slot, std::size_t spring_begin, std::size_t spring_end, NodeId limit, BandPart part,
                       std::size_t triangle_begin, std::size_t triangle_end) {
    RuptureState* state = nullptr;
    RuptureState local_state;
    if (rupture != nullptr) {
      local_state = *rupture;
      local_state.breaks = &ws.breaks[slot];
      state = &local_state;
    }
    double e = 0.0;
    if (use_runs) {
      RunRuptureState run_state;
      if (rupture != nullptr) {
        run_state = {m.runs.capacity.empty() ? rupture_capacity_slots : std::span<const double>(m.runs.capacity),
                     ws.broken_slot, rupture->broken, &ws.breaks[slot], rupture->drift_velocity, rupture->dt};
      }
      const bool crossing = part == BandPart::crossing;
      const std::size_t b = crossing ? slot - bands : slot;
      const std::size_t run_begin = crossing ? m.runs.band_run_crossing[b] : m.runs.band_run_begin[b];
      const std::size_t run_end = crossing ? m.runs.band_run_begin[b + 1] : m.runs.band_run_crossing[b];
      e = add_spring_run_forces(m.runs, m.kinematics, u, f, rupture != nullptr ? &run_state : nullptr, run_begin, run_end,
                                want_energy);
    } else {
      e = add_spring_forces_range(m.springs, m.kinematics, u, f, state, spring_begin, spring_end, limit, part, want_energy);
    }
    e += add_area_forces_range(m.area, m.reference_position, m.kinematics, u, f, broken, triangle_begin, triangle_end, want_energy);
    ws.energy[slot] = e;
  };
  const auto n_bands = static_cast<std::ptrdiff_t>(bands);
  const auto inside = [&](std::ptrdiff_t b) {
    run(static_cast<std::size_t>(b), s.spring_begin[b], s.spring_begin[b + 1], s.node_begin[b + 1], BandPart::inside,
        s.triangle_begin[b], s.triangle_last_row[b]);
  };
  const auto crossing = [&](std::ptrdiff_t b) {
    run(bands + static_cast<std::size_t>(b), s.spring_last_row[b], s.spring_begin[b + 1], s.node_begin[b + 1],
        BandPart::crossing, s.triangle_last_row[b], s.triangle_begin[b + 1]);
  };
  if (parallel) {
#pragma omp parallel
    {
#pragma omp for schedule(static)
      for (std::ptrdiff_t b = 0; b < n_bands; ++b) inside(b);
#pragma omp for schedule(static)
      for (std::ptrdiff_t b = 0; b < n_bands - 1; ++b) crossing(b);
    }
  } else {
    for (std::ptrdiff_t b = 0; b < n_bands; ++b) inside(b);
    for (std::ptrdiff_t b = 0; b < n_bands - 1; ++b) crossing(b);
  }

  double energy = 0.0;
  for (double e : ws.energy) energy += e;
  if (rupture != nullptr && rupture->breaks != nullptr) {
    const std::size_t before = rupture->breaks->size();
    for (const auto& b : ws.breaks) rupture->breaks->insert(rupture->breaks->end(), b.begin(), b.end());
    std::sort(rupture->breaks->begin() + static_cast<std::ptrdiff_t>(before), rupture->breaks->end(),
              [](const SpringBreak& x, const SpringBreak& y) { return x.spring < y.spring; });
  }
  return energy;
}

double lattice_elastic_energy(const LatticeModel& m, std::span<const Vec2> u, std::span<const std::uint8_t> broken) {
  double energy = elastic_energy(m.springs, m.kinematics, u, broken);
  if (!m.area.empty()) {
    std::vector<Vec2> scratch(u.size());
    energy += add_area_forces(m.area, m.reference_position, m.kinematics, u, scratch, broken, true);
  }
  return energy;
}

}  // namespace latdem
