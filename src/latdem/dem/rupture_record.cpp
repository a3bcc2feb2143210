#include "latdem/dem/rupture_record.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "latdem/dem/spring_forces.hpp"
#include "latdem/fracture/linear_softening.hpp"

namespace latdem {

RuptureRecord::RuptureRecord(const LatticeModel& model, std::span<const SpringId> initially_broken) {
  const SpringArrays& springs = model.springs;
  const std::size_t n_springs = springs.size();
  if (springs.capacity.empty() && initially_broken.empty()) return;
  broken_.assign(n_springs, 0);
  if (springs.capacity.empty()) unbreakable_.assign(n_springs, std::numeric_limits<double>::infinity());
  for (SpringId e : initially_broken) {
    if (e >= n_springs) throw std::invalid_argument(fmt::format("spring {} does not exist", e));
    broken_count_ += broken_[e] == 0;
    broken_[e] = 1;
  }
  if (model.triangle_damage && !springs.capacity.empty()) {
    // The damage takes the couplings with it, edge by edge: none to release.
    triangle_damage_ = TriangleDamage(model, broken_);
    return;
  }
  if (!springs.critical_elongation.empty()) {
    if (springs.critical_elongation.size() != n_springs || springs.capacity.size() != n_springs)
      throw std::invalid_argument("softening springs need a capacity and a critical elongation each");
    if (!model.terms().softening())
      throw std::invalid_argument("softening is for central springs alone (no shear, area or coupling terms)");
    peak_elongation_.assign(n_springs, 0.0);
  }
  if (model.terms().couplings) {
    const TriangleCouplingTerms& c = model.couplings;
    coupling_triangles_of_spring_ = triangles_bordering_springs(c.springs, n_springs);
    couplings_released_.assign(c.size(), 0);
    for (std::size_t k = 0; k < c.springs.size(); ++k)
      if (broken_[c.springs[k]] != 0) couplings_released_[k / 3] = 1;  // never had them
  }
}

double RuptureRecord::damage(const SpringArrays& springs, SpringId e) const {
  if (!broken_.empty() && broken_[e] != 0) return 1.0;
  if (!triangle_damage_.empty()) return triangle_damage_.damage(e);
  if (peak_elongation_.empty()) return 0.0;
  return softening_of(springs, e).damage(peak_elongation_[e]);
}

RuptureState RuptureRecord::state(const LatticeModel& model, std::span<const Vec2> drift_velocity, double dt) {
  RuptureState state{model.springs.capacity.empty() ? std::span<const double>(unbreakable_)
                                                    : std::span<const double>(model.springs.capacity),
                     broken_,
                     &breaks_,
                     drift_velocity,
                     dt,
                     peak_elongation_,
                     0.0,
                     triangle_damage_.scale(),
                     triangle_damage_.scale_before(),
                     triangle_damage_.scale_in_slots(),
                     triangle_damage_.scale_before_in_slots(),
                     triangle_damage_.empty() ? nullptr : &triangle_damage_};
  return state;
}

NodeId RuptureRecord::lowest_particle(const LatticeModel& model, std::uint32_t t) {
  const TriangleCouplingTerms& c = model.couplings;
  const SpringArrays& s = model.springs;
  NodeId lowest = s.node_i[c.springs[3 * t]];
  for (std::size_t edge = 0; edge < 3; ++edge)
    lowest = std::min({lowest, s.node_i[c.springs[3 * t + edge]], s.node_j[c.springs[3 * t + edge]]});
  return lowest;
}

std::size_t RuptureRecord::release_slot(const LatticeModel& model, SpringId e, NodeId lowest, int side) const {
  const bool alone = coupling_triangles_of_spring_[2 * e + static_cast<std::size_t>(1 - side)] == kNoTriangle;
  if (!alone) return static_cast<std::size_t>(side);
  // Held alone, a spring along a row's triangle above it is its second.
  const std::vector<Vec2>& x = model.reference_position;
  const double row_y = x[model.springs.node_i[e]].y;
  return x[model.springs.node_j[e]].y == row_y && x[lowest].y == row_y ? 1 : 0;
}

void RuptureRecord::mark_broken(std::size_t breaks_before, const StepDomain& domain) {
  for (std::size_t b = breaks_before; b < breaks_.size(); ++b)
    if (const std::optional<std::size_t> e = domain.local_spring(breaks_[b].spring)) broken_[*e] = 1;
}

void RuptureRecord::account(std::size_t breaks_before, double time, EnergyAccounts& energy) {
  for (std::size_t b = breaks_before; b < breaks_.size(); ++b) {
    breaks_[b].time = time;
    energy.fracture_energy += breaks_[b].energy;
  }
  broken_count_ += breaks_.size() - breaks_before;
}

void RuptureRecord::share_damage(StepDomain& domain, std::size_t breaks_before) {
  // Per process: its changed springs (whole ids) and scales, then its new breaks.
  const auto offset = static_cast<double>(domain.spring_offset());
  const auto changes = triangle_damage_.changes();
  damage_mine_.clear();
  damage_mine_.push_back(static_cast<double>(changes.size()));
  for (const auto& [e, scale] : changes)
    damage_mine_.insert(damage_mine_.end(), {static_cast<double>(e) + offset, scale});
  damage_mine_.push_back(static_cast<double>(breaks_.size() - breaks_before));
  for (std::size_t b = breaks_before; b < breaks_.size(); ++b) {
    const SpringBreak& k = breaks_[b];
    damage_mine_.insert(damage_mine_.end(), {k.time, static_cast<double>(k.spring) + offset, k.force, k.energy});
  }
  domain.gather_all(damage_mine_, damage_all_);
  breaks_.resize(breaks_before);
  const double* p = damage_all_.data();
  for (int r = 0; r < domain.ranks(); ++r) {
    const auto changed = static_cast<std::size_t>(*p++);
    for (std::size_t k = 0; k < changed; ++k, p += 2) {
      if (r == domain.rank()) continue;
      const std::optional<std::size_t> e = domain.local_spring(static_cast<std::uint64_t>(p[0]));
      if (!e) continue;
      triangle_damage_.adopt_scale(static_cast<SpringId>(*e), p[1]);
      if (p[1] == 0.0) broken_[*e] = 1;
    }
    const auto breaks = static_cast<std::size_t>(*p++);
    for (std::size_t k = 0; k < breaks; ++k, p += 4) breaks_.push_back({p[0], static_cast<SpringId>(p[1]), p[2], p[3]});
  }
}

void RuptureRecord::count(StepDomain& domain, std::size_t e0, std::size_t e1) {
  broken_count_ = 0;
  if (broken_.empty()) return;
  // Over processes, each counts its own springs (on a window it holds no
  // other's flags, and its halo's may be another's too): a count below 2^53,
  // exact in a double.
  std::size_t own = 0;
  for (std::size_t e = e0; e < e1; ++e) own += broken_[e];
  ExactSum count;
  count.add(static_cast<double>(own));
  broken_count_ = static_cast<std::size_t>(domain.exact_sum(count));
}

void RuptureRecord::restore(const LatticeModel& model, const std::vector<std::uint8_t>& broken,
                            const std::vector<SpringBreak>& breaks, const std::vector<double>& peak_elongation,
                            const std::vector<double>& softening_onset) {
  broken_ = broken;
  breaks_ = breaks;
  if (!triangle_damage_.empty()) {
    triangle_damage_.restore(model, peak_elongation, softening_onset, broken_);
    return;
  }
  peak_elongation_ = peak_elongation;
  for (std::size_t t = 0; t < couplings_released_.size(); ++t) {
    couplings_released_[t] = 0;
    for (int k = 0; k < 3; ++k)
      couplings_released_[t] |= broken_[model.couplings.springs[3 * t + static_cast<std::size_t>(k)]];
  }
}

}  // namespace latdem
