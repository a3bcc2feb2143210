#include "latdem/dem/triangle_damage.hpp"

#include <omp.h>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/triangle_elements.hpp"
#include "latdem/springs/triangle_springs.hpp"

namespace latdem {

double strain_of_elongations(const SpringArrays& s, const TriangleCouplingTerms& c, std::size_t t, double* B_out) {
  std::array<Vec2, 3> n;
  std::array<double, 3> L;
  for (std::size_t k = 0; k < 3; ++k) {
    n[k] = s.rest_direction[c.springs[3 * t + k]];
    L[k] = s.rest_length[c.springs[3 * t + k]];
  }
  const std::array<double, 9> B = strain_of_edge_elongations(n, L);
  std::copy(B.begin(), B.end(), B_out);
  const SpringId e0 = c.springs[3 * t], e1 = c.springs[3 * t + 1];
  return 0.5 * std::abs(cross(s.rest_length[e0] * s.rest_direction[e0], s.rest_length[e1] * s.rest_direction[e1]));
}

namespace {

/// Per triangle slot 3 t + k, the force of edge k of triangle t under a
/// unit uniaxial stress along its spring, N/Pa: A t_h (B^T n n)_k.
std::vector<double> edge_force_per_stress(const LatticeModel& m) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  std::vector<double> force(3 * c.size(), 0.0);
  double B[9];
  for (std::size_t t = 0; t < c.size(); ++t) {
    const double area = strain_of_elongations(s, c, t, B);
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec2 n = s.rest_direction[c.springs[3 * t + k]];
      const double stress[3] = {n.x * n.x, n.y * n.y, n.x * n.y};
      force[3 * t + k] =
          area * m.triangle_damage->thickness * (B[k] * stress[0] + B[3 + k] * stress[1] + B[6 + k] * stress[2]);
    }
  }
  return force;
}

}  // namespace

std::vector<double> triangle_spring_onsets(const LatticeModel& m) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  if (!m.triangle_damage || s.capacity.size() != s.size())
    throw std::invalid_argument("triangle_spring_onsets needs a softening triangle law and capacities");
  // Per spring the edge force per unit of uniaxial stress along it.
  std::vector<double> force_per_stress(s.size(), 0.0);
  const std::vector<double> per_edge = edge_force_per_stress(m);
  for (std::size_t k = 0; k < per_edge.size(); ++k) force_per_stress[c.springs[k]] += per_edge[k];
  std::vector<double> onset(s.size(), 0.0);
  for (std::size_t e = 0; e < s.size(); ++e) {
    const double K = s.stiffness_normal[e], R = s.capacity[e];
    const double strength = R * m.triangle_damage->modulus / (K * s.rest_length[e]);  // f_t,e
    const double product = (R / K) * strength * force_per_stress[e] / K;
    onset[e] = product > 0.0 ? std::sqrt(product) : R / K;
  }
  return onset;
}

TriangleDamage::TriangleDamage(const LatticeModel& m, std::span<const std::uint8_t> broken) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  const std::size_t n = s.size();
  if (!m.triangle_damage || !m.terms().couplings || s.capacity.size() != n || s.softening_energy.size() != n ||
      s.onset_elongation.size() != n)
    throw std::invalid_argument(
        "softening triangle springs need triangle couplings, their law, and a capacity, a softening energy and an "
        "onset per spring");
  peak_.assign(n, 0.0);
  onset_.assign(n, 0.0);
  scale_.assign(n, 1.0);
  for (std::size_t e = 0; e < n && e < broken.size(); ++e)
    if (broken[e] != 0) scale_[e] = 0.0;
  scale_before_ = scale_;
  slots_of_spring_.assign(2 * n, kNone);
  const std::size_t triangles = c.size();
  strain_of_elongations_.assign(9 * triangles, 0.0);
  area_.assign(triangles, 0.0);
  coupling_sum_.assign(3 * triangles, 0.0);
  h_.assign(n, 0.0);
  coupling_of_spring_.assign(n, 0.0);
  for (std::size_t t = 0; t < triangles; ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      std::uint32_t* slot = &slots_of_spring_[2 * c.springs[3 * t + k]];
      (slot[0] == kNone ? slot[0] : slot[1]) = static_cast<std::uint32_t>(3 * t + k);
    }
    area_[t] = strain_of_elongations(s, c, t, &strain_of_elongations_[9 * t]);
  }
  // Each edge's share of its spring's force under uniaxial stress along
  // it; evenly where that is not a split into positive parts.
  const std::vector<double> per_edge = edge_force_per_stress(m);
  release_share_.assign(3 * triangles, 1.0);
  for (std::size_t e = 0; e < n; ++e) {
    const std::uint32_t a = slots_of_spring_[2 * e], b = slots_of_spring_[2 * e + 1];
    if (a == kNone || b == kNone) continue;
    const double fa = per_edge[a], fb = per_edge[b];
    const bool split = fa > 0.0 && fb > 0.0;
    release_share_[a] = split ? fa / (fa + fb) : 0.5;
    release_share_[b] = split ? fb / (fa + fb) : 0.5;
  }
  own_last_ = edge_last_ = n;
  triangle_last_ = triangles;
}

void TriangleDamage::set_own_springs(const LatticeModel& m, std::size_t first, std::size_t last) {
  if (first > last || last > scale_.size()) throw std::invalid_argument("own springs outside the lattice's");
  own_range_ = true;
  own_first_ = first;
  own_last_ = last;
  // The edges and triangles the update of [first, last) reads: those of their triangles.
  edge_first_ = triangle_first_ = std::numeric_limits<std::size_t>::max();
  edge_last_ = triangle_last_ = 0;
  for (std::size_t e = first; e < last; ++e) {
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t slot = slots_of_spring_[2 * e + static_cast<std::size_t>(side)];
      if (slot == kNone) continue;
      const std::size_t t = slot / 3;
      triangle_first_ = std::min(triangle_first_, t);
      triangle_last_ = std::max(triangle_last_, t + 1);
    }
    edge_first_ = std::min(edge_first_, e);
    edge_last_ = std::max(edge_last_, e + 1);
  }
  const std::vector<SpringId>& springs_of = m.couplings.springs;
  for (std::size_t t = triangle_first_; t < triangle_last_; ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      edge_first_ = std::min<std::size_t>(edge_first_, springs_of[3 * t + k]);
      edge_last_ = std::max<std::size_t>(edge_last_, springs_of[3 * t + k] + std::size_t{1});
    }
  if (edge_first_ > edge_last_) edge_first_ = edge_last_ = 0;
  if (triangle_first_ > triangle_last_) triangle_first_ = triangle_last_ = 0;
}

namespace {

/// K max(h_p, peak)^2, a hair below: the twice-released energy K eta^2
/// below which a spring's damage does not change (short of its onset and
/// its peak by more than rounding can move them).
double release_threshold(double stiffness, double onset, double peak) {
  const double threshold = std::max(onset, peak);
  return stiffness * threshold * threshold * (1.0 - 1e-9);
}

}  // namespace

double TriangleDamage::scale_of(const LatticeModel& m, SpringId e, bool broken) const {
  if (broken) return 0.0;
  if (onset_[e] <= 0.0) return 1.0;
  const SpringArrays& s = m.springs;
  const SofteningEnvelope envelope =
      SofteningEnvelope::for_energy(m.triangle_damage->curve, s.stiffness_normal[e], onset_[e], s.softening_energy[e]);
  return std::sqrt(1.0 - envelope.damage(peak_[e]));
}

bool TriangleDamage::stress_criterion_met(const LatticeModel& m, SpringId e, double h, double s) const {
  // The mean strain of its triangles with this edge intact (h, not s h),
  // the other edges as damaged as they were in the step's forces (their g
  // at the last scales), weighted by the triangles' areas.
  const TriangleCouplingTerms& c = m.couplings;
  double strain[3] = {0.0, 0.0, 0.0};
  double area = 0.0;
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t slot = slots_of_spring_[2 * e + static_cast<std::size_t>(side)];
    if (slot == kNone) continue;
    const std::size_t t = slot / 3, k = slot % 3;
    double g[3];
    for (std::size_t l = 0; l < 3; ++l) {
      const SpringId edge = c.springs[3 * t + l];
      const double he = measured_h_ != nullptr ? measured_h_[slot_of_spring_[edge]] : h_[edge];
      g[l] = he > 0.0 ? scale_before_[edge] * he : he;
    }
    const double* B = &strain_of_elongations_[9 * t];
    const double intact = h - s * h;  // what the edge's own g lacks of h
    for (std::size_t r = 0; r < 3; ++r) {
      const double triangle = B[3 * r] * g[0] + B[3 * r + 1] * g[1] + B[3 * r + 2] * g[2];
      strain[r] += area_[t] * (triangle + B[3 * r + k] * intact);
    }
    area += area_[t];
  }
  const TriangleDamageLaw& law = *m.triangle_damage;
  for (double& x : strain) x /= area;
  const SpringArrays& springs = m.springs;
  const SpringStrengths strength =
      spring_strengths(law, springs.capacity[e], springs.stiffness_normal[e], springs.rest_length[e]);
  return rankine_mohr_coulomb_reached(stress_of_strain(law, strain), strength.tensile, strength.compressive,
                                      law.friction_slope);
}

void TriangleDamage::start_update() {
  // The last step's scales become the step before's: only those that
  // changed since (its update's and those adopted) differ.
  const auto sync = [&](SpringId e) {
    scale_before_[e] = scale_[e];
    if (!slot_of_spring_.empty()) scale_before_slot_[slot_of_spring_[e]] = scale_slot_[slot_of_spring_[e]];
  };
  for (const auto& change : changes_) sync(change.first);
  for (const SpringId e : adopted_) sync(e);
  adopted_.clear();
  update_start_version_ = version_;
}

void TriangleDamage::decide(const LatticeModel& m, SpringId e, double h, double K, double scale, double couplings,
                            double threshold, std::span<std::uint8_t> broken, std::vector<SpringBreak>& found,
                            std::vector<std::pair<SpringId, double>>& changes, double* slot_threshold) {
  const SpringArrays& s = m.springs;
  const TriangleDamageLaw& law = *m.triangle_damage;
  const auto change = [&](double new_scale) {
    set_scale(e, new_scale);
    changes.emplace_back(e, new_scale);
  };
  const double twice_release = K * h * h + h * couplings / scale;
  // Nothing changes below its onset and its peak: most springs, most
  // steps, leave here (short of both by more than rounding can move them).
  if (!(twice_release > 0.0) || twice_release < threshold) return;
  if (broken[e] != 0) return;
  const double h_p = s.onset_elongation[e];
  const double eta = std::sqrt(twice_release / K);
  if (eta <= 0.0) return;
  if (!(h_p > 0.0)) {  // no strength (a weak zone of factor 0): broken at the first tension
    broken[e] = 1;
    change(0.0);
    found.push_back({0.0, e, scale * scale * K * h, 0.0});
    return;
  }
  if (onset_[e] <= 0.0) {
    // It starts where its energy reaches its onset, and (rankine) its triangles' stress its strength.
    if (eta < h_p || (law.criterion == DamageCriterion::rankine && !stress_criterion_met(m, e, h, scale))) return;
    onset_[e] = h_p;
  }
  if (eta <= peak_[e]) return;
  peak_[e] = eta;
  if (slot_threshold != nullptr) *slot_threshold = release_threshold(K, h_p, eta);
  const SofteningEnvelope envelope = SofteningEnvelope::for_energy(law.curve, K, onset_[e], s.softening_energy[e]);
  if (envelope.breaks(eta)) {
    broken[e] = 1;
    change(0.0);
    found.push_back({0.0, e, scale * scale * K * h, 0.0});
  } else {
    change(std::sqrt(1.0 - envelope.damage(eta)));
  }
}

void TriangleDamage::update(const LatticeModel& m, std::span<const Vec2> u, std::span<std::uint8_t> broken,
                            std::vector<SpringBreak>& breaks, int thread_count, const EdgeMeasures* measured) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  start_update();
  const bool parallel = thread_count > 1;
  const auto threads = static_cast<std::size_t>(std::max(thread_count, 1));
  if (thread_breaks_.size() < threads) thread_breaks_.resize(threads);
  for (auto& b : thread_breaks_) b.clear();
  if (measured != nullptr && own_range_)
    throw std::invalid_argument("an update of some springs measures them itself, not from a pass");
  if (thread_changes_.size() < threads) thread_changes_.resize(threads);
  for (auto& list : thread_changes_) list.clear();
  const auto edge_first = static_cast<std::ptrdiff_t>(edge_first_), edge_last = static_cast<std::ptrdiff_t>(edge_last_);
  const auto own_first = static_cast<std::ptrdiff_t>(own_first_), own_last = static_cast<std::ptrdiff_t>(own_last_);
  const auto triangle_first = static_cast<std::ptrdiff_t>(triangle_first_);
  const auto triangle_last = static_cast<std::ptrdiff_t>(triangle_last_);
  if (measured != nullptr && (measured->h.size() != measured->spring_of_slot.size() ||
                              measured->coupling.size() != measured->spring_of_slot.size() ||
                              measured->stiffness.size() != measured->spring_of_slot.size() ||
                              measured->h.size() != s.size() || slot_of_spring_.size() != s.size()))
    throw std::invalid_argument("the force pass's edge measures do not fit the springs or their slot order");
  // The criterion reads the other edges' h where the pass left them.
  measured_h_ = measured != nullptr ? measured->h.data() : nullptr;
  if (measured == nullptr) {
    slot_thresholds_current_ = false;  // peaks may change in spring order
  } else if (!slot_thresholds_current_) {
    // Per slot: the twice-released energy below which nothing changes.
    const std::size_t n = measured->spring_of_slot.size();
    release_threshold_slot_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const SpringId e = measured->spring_of_slot[k];
      release_threshold_slot_[k] = release_threshold(s.stiffness_normal[e], s.onset_elongation[e], peak_[e]);
    }
    slot_thresholds_current_ = true;
  }

#pragma omp parallel num_threads(static_cast <int>(threads)) if (parallel)
  {
    // Each edge's elongation h and its couplings' sum over its triangles of
    // sum_{l != k} M_kl g_l, g = a h at the scales of the step's forces:
    // the force pass's (the same operations), or measured here.
    if (measured == nullptr) {
#pragma omp for schedule(static)
      for (std::ptrdiff_t ei = edge_first; ei < edge_last; ++ei)
        h_[static_cast<std::size_t>(ei)] = spring_elongation(s, m.kinematics, u, static_cast<std::size_t>(ei));
#pragma omp for schedule(static)
      for (std::ptrdiff_t ti = triangle_first; ti < triangle_last; ++ti)
        measure_couplings(c, static_cast<std::size_t>(ti));
#pragma omp for schedule(static)
      for (std::ptrdiff_t ei = own_first; ei < own_last; ++ei) {
        const auto e = static_cast<std::size_t>(ei);
        coupling_of_spring_[e] = couplings_of_spring(e);
      }
    }
    // Each intact spring in tension: its equivalent elongation from the
    // energy its damage would release, Y = h (M g)_k / (2 s), its onset and
    // its damage. Each spring's alone: in the pass's slot order where it
    // measured them (then sorted: the breaks in spring order), else in
    // spring order, static chunks in thread order.
    std::vector<SpringBreak>& local = thread_breaks_[static_cast<std::size_t>(omp_get_thread_num())];
    std::vector<std::pair<SpringId, double>>& changes = thread_changes_[static_cast<std::size_t>(omp_get_thread_num())];
    const auto slot_order = measured != nullptr;
    const std::ptrdiff_t first = slot_order ? 0 : own_first;
    const std::ptrdiff_t last = slot_order ? static_cast<std::ptrdiff_t>(measured->h.size()) : own_last;
#pragma omp for schedule(static)
    for (std::ptrdiff_t ki = first; ki < last; ++ki) {
      const auto k = static_cast<std::size_t>(ki);
      // In slot order every number of the common case below is read in
      // that order (the same numbers as in spring order), contiguous.
      const SpringId e = slot_order ? measured->spring_of_slot[k] : static_cast<SpringId>(k);
      const double h = slot_order ? measured->h[k] : h_[e];
      if (h <= 0.0) continue;  // damage grows in tension alone
      const double K = slot_order ? measured->stiffness[k] : s.stiffness_normal[e];
      const double scale = slot_order ? scale_before_slot_[k] : scale_before_[e];
      const double couplings = slot_order ? measured->coupling[k] : coupling_of_spring_[e];
      const double threshold =
          slot_order ? release_threshold_slot_[k] : release_threshold(K, s.onset_elongation[e], peak_[e]);
      decide(m, e, h, K, scale, couplings, threshold, broken, local, changes,
             slot_order ? &release_threshold_slot_[k] : nullptr);
    }
  }
  measured_h_ = nullptr;
  const std::size_t breaks_before = breaks.size();
  changes_.clear();
  for (std::size_t t = 0; t < threads; ++t) {
    breaks.insert(breaks.end(), thread_breaks_[t].begin(), thread_breaks_[t].end());
    changes_.insert(changes_.end(), thread_changes_[t].begin(), thread_changes_[t].end());
  }
  if (measured != nullptr) {
    // Slot order: each spring once, so sorting by spring gives the spring order.
    std::sort(breaks.begin() + static_cast<std::ptrdiff_t>(breaks_before), breaks.end(),
              [](const SpringBreak& a, const SpringBreak& b) { return a.spring < b.spring; });
    std::sort(changes_.begin(), changes_.end());
  }
  ++version_;
}

template <class Measure>
void TriangleDamage::update_named_spring(const LatticeModel& m, SpringId e, std::span<std::uint8_t> broken,
                                         std::vector<SpringBreak>& found, Measure& measure) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  // What update() measures of e, the same operations: its h, and those of
  // its triangles' edges (the criterion reads them) for their couplings.
  const double h = measure(e);
  if (h <= 0.0) return;
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t slot = slots_of_spring_[2 * e + static_cast<std::size_t>(side)];
    if (slot == kNone) continue;
    const std::size_t t = slot / 3;
    if (triangle_stamp_[t] == stamp_) continue;
    triangle_stamp_[t] = stamp_;
    for (std::size_t k = 0; k < 3; ++k) measure(c.springs[3 * t + k]);
    measure_couplings(c, t);
  }
  const double K = s.stiffness_normal[e];
  decide(m, e, h, K, scale_before_[e], couplings_of_spring(e), release_threshold(K, s.onset_elongation[e], peak_[e]),
         broken, found, changes_, nullptr);
}

void TriangleDamage::update_named(const LatticeModel& m, std::span<const Vec2> u, std::span<std::uint8_t> broken,
                                  std::vector<SpringBreak>& breaks, std::span<const std::vector<SpringId>> named) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  start_update();
  slot_thresholds_current_ = false;  // peaks change in spring order
  changes_.clear();
  if (thread_breaks_.empty()) thread_breaks_.resize(1);
  std::vector<SpringBreak>& found = thread_breaks_.front();
  found.clear();
  // This update's stamp: what it measured (each spring's h, each
  // triangle's coupling sums), once, whichever name asks first.
  if (++stamp_ == 0) {
    std::fill(spring_stamp_.begin(), spring_stamp_.end(), 0);
    std::fill(triangle_stamp_.begin(), triangle_stamp_.end(), 0);
    stamp_ = 1;
  }
  spring_stamp_.resize(s.size(), 0);
  triangle_stamp_.resize(c.size(), 0);
  const auto measure = [&](SpringId e) {
    if (spring_stamp_[e] == stamp_) return h_[e];
    spring_stamp_[e] = stamp_;
    return h_[e] = spring_elongation(s, m.kinematics, u, e);
  };
  // The names as bits (a bit a spring: in cache), then read in spring
  // order: each spring once, the springs' arrays walked forwards, the
  // changes and breaks in spring order.
  named_bits_.resize((s.size() + 63) / 64, 0);
  for (const std::vector<SpringId>& list : named) {
    for (const SpringId e : list) {
      if (e >= s.size()) throw std::out_of_range("a named spring the lattice does not have");
      named_bits_[e / 64] |= std::uint64_t{1} << (e % 64);
    }
  }
  for (std::size_t word = 0; word < named_bits_.size(); ++word) {
    for (std::uint64_t bits = named_bits_[word]; bits != 0; bits &= bits - 1) {
      const auto e = static_cast<SpringId>(64 * word + static_cast<std::size_t>(std::countr_zero(bits)));
      // Over processes, this one's own springs alone (another's passes name
      // them too: its passes hold every triangle of its own springs).
      if (e >= own_first_ && e < own_last_) update_named_spring(m, e, broken, found, measure);
    }
    named_bits_[word] = 0;
  }
  breaks.insert(breaks.end(), found.begin(), found.end());
  ++version_;
}

float TriangleDamage::element_threshold(const LatticeModel& m, std::size_t slot) const {
  const SpringId e = m.couplings.springs[slot];
  if (scale_[e] == 0.0) return std::numeric_limits<float>::infinity();
  const SpringArrays& s = m.springs;
  // Below it by more than the parts' rounding can move them.
  const double threshold = release_threshold(s.stiffness_normal[e], s.onset_elongation[e], peak_[e]);
  return float_below(threshold * release_share_[slot] * (1.0 - 1e-6));
}

void TriangleDamage::set_slot_order(std::span<const SpringId> spring_of_slot) {
  slot_thresholds_current_ = false;
  if (spring_of_slot.size() != scale_.size()) throw std::invalid_argument("a slot order of other springs");
  slot_of_spring_.assign(scale_.size(), 0);
  scale_slot_.resize(scale_.size());
  for (std::size_t k = 0; k < spring_of_slot.size(); ++k) {
    slot_of_spring_[spring_of_slot[k]] = static_cast<std::uint32_t>(k);
    scale_slot_[k] = scale_[spring_of_slot[k]];
  }
  scale_before_slot_.resize(scale_.size());
  for (std::size_t k = 0; k < spring_of_slot.size(); ++k) scale_before_slot_[k] = scale_before_[spring_of_slot[k]];
}

void TriangleDamage::restore(const LatticeModel& m, std::span<const double> peak, std::span<const double> onset,
                             std::span<const std::uint8_t> broken) {
  const std::size_t n = scale_.size();
  if ((!peak.empty() && peak.size() != n) || onset.size() != peak.size())
    throw std::invalid_argument("the saved softening state does not fit this model");
  std::fill(peak_.begin(), peak_.end(), 0.0);
  std::fill(onset_.begin(), onset_.end(), 0.0);
  std::copy(peak.begin(), peak.end(), peak_.begin());
  std::copy(onset.begin(), onset.end(), onset_.begin());
  slot_thresholds_current_ = false;
  ++version_;
  update_start_version_ = version_;  // every spring may differ from a copy made before
  for (std::size_t e = 0; e < n; ++e)
    set_scale(static_cast<SpringId>(e), scale_of(m, static_cast<SpringId>(e), broken[e] != 0));
  scale_before_ = scale_;
  scale_before_slot_ = scale_slot_;
  changes_.clear();
  adopted_.clear();
}

}  // namespace latdem
