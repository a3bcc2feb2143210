#include "latdem/dem/saw_tooth_damage.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/triangle_damage.hpp"
#include "latdem/fracture/damage_criterion.hpp"

namespace latdem {

SawToothDamage::SawToothDamage(const LatticeModel& m, std::span<const std::uint8_t> broken, int teeth) : teeth_(teeth) {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  const std::size_t n = s.size();
  if (!m.triangle_damage || c.empty() || s.capacity.size() != n || s.softening_energy.size() != n ||
      s.onset_elongation.size() != n)
    throw std::invalid_argument("a saw-tooth needs softening triangle springs with their capacities, energies, onsets");
  if (teeth < 2) throw std::invalid_argument("a saw-tooth needs 2 teeth at least");
  tooth_.assign(n, 0);
  broken_.assign(n, 0);
  for (std::size_t e = 0; e < n && e < broken.size(); ++e) broken_[e] = broken[e];
  released_.assign(n, 0.0);
  table_.resize(n);
  slots_of_spring_.assign(2 * n, kNoTriangle);
  strain_of_elongations_.assign(9 * c.size(), 0.0);
  area_.assign(c.size(), 0.0);
  for (std::size_t t = 0; t < c.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      std::uint32_t* slot = &slots_of_spring_[2 * c.springs[3 * t + k]];
      (slot[0] == kNoTriangle ? slot[0] : slot[1]) = static_cast<std::uint32_t>(3 * t + k);
    }
    area_[t] = strain_of_elongations(s, c, t, &strain_of_elongations_[9 * t]);
  }
  h_.assign(n, 0.0);
  coupling_sum_.assign(3 * c.size(), 0.0);
}

const std::vector<SawTooth>& SawToothDamage::teeth_of(const LatticeModel& m, SpringId e) const {
  if (table_[e].empty()) {
    const SpringArrays& s = m.springs;
    const SofteningEnvelope envelope = SofteningEnvelope::for_energy(m.triangle_damage->curve, s.stiffness_normal[e],
                                                                     s.onset_elongation[e], s.softening_energy[e]);
    table_[e] = saw_tooth(envelope, s.stiffness_normal[e], teeth_);
  }
  return table_[e];
}

double SawToothDamage::damage(SpringId e) const {
  if (broken_[e] != 0) return 1.0;
  return table_[e].empty() ? 0.0 : table_[e][tooth_[e]].damage;
}

double SawToothDamage::jump_energy(const LatticeModel& m, SpringId e) const {
  const std::vector<SawTooth>& teeth = teeth_of(m, e);
  const double K = m.springs.stiffness_normal[e];
  double rest = 0.0;  // the saw-tooth's jumps from this one on
  for (std::size_t i = tooth_[e]; i < teeth.size(); ++i) rest += saw_tooth_jump(teeth, i, K);
  const double left = saw_tooth_energy(teeth, K) - released_[e];
  return left > 0.0 ? saw_tooth_jump(teeth, tooth_[e], K) * (left / rest) : 0.0;
}

double SawToothDamage::advance(const LatticeModel& m, SpringId e, double released) {
  if (broken_[e] != 0) return 0.0;
  released_[e] += released;
  const std::vector<SawTooth>& teeth = teeth_of(m, e);
  const std::size_t next = tooth_[e] + 1;
  tooth_[e] = static_cast<std::uint32_t>(next);
  if (next >= teeth.size()) {
    broken_[e] = 1;
    return 0.0;
  }
  // As TriangleDamage's scale of the same peak: the dynamic law's bits.
  return std::sqrt(1.0 - teeth[next].damage);
}

double SawToothDamage::stress_load_factor(const LatticeModel& m, SpringId e, std::span<const double> h,
                                          std::span<const double> scale) const {
  // The mean strain of its triangles (the spring intact, the other edges at
  // their scales), weighted by their areas, as TriangleDamage's criterion.
  const TriangleCouplingTerms& c = m.couplings;
  double strain[3] = {0.0, 0.0, 0.0}, area = 0.0;
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t slot = slots_of_spring_[2 * e + static_cast<std::size_t>(side)];
    if (slot == kNoTriangle) continue;
    const std::size_t t = slot / 3;
    double g[3];
    for (std::size_t l = 0; l < 3; ++l) {
      const SpringId edge = c.springs[3 * t + l];
      g[l] = (edge == e ? 1.0 : scale[edge]) * h[edge];
    }
    const double* B = &strain_of_elongations_[9 * t];
    for (std::size_t r = 0; r < 3; ++r)
      strain[r] += area_[t] * (B[3 * r] * g[0] + B[3 * r + 1] * g[1] + B[3 * r + 2] * g[2]);
    area += area_[t];
  }
  const TriangleDamageLaw& law = *m.triangle_damage;
  for (double& x : strain) x /= area;
  const SpringArrays& s = m.springs;
  const SpringStrengths strength = spring_strengths(law, s.capacity[e], s.stiffness_normal[e], s.rest_length[e]);
  // Both sides of each criterion grow in proportion with the load.
  const PrincipalStresses p = principal_stresses(stress_of_strain(law, strain));
  double factor = std::numeric_limits<double>::infinity();
  if (p.first > 0.0) factor = strength.tensile / p.first;
  const double crushing = law.friction_slope * p.first - p.second;
  if (strength.compressive > 0.0 && crushing > 0.0) factor = std::min(factor, strength.compressive / crushing);
  return factor;
}

std::optional<SawToothDamage::Event> SawToothDamage::next_event(const LatticeModel& m, std::span<const Vec2> u,
                                                                std::span<const double> scale) const {
  const SpringArrays& s = m.springs;
  const TriangleCouplingTerms& c = m.couplings;
  const std::size_t n = s.size();
  const bool rankine = m.triangle_damage->criterion == DamageCriterion::rankine;
  for (std::size_t e = 0; e < n; ++e) h_[e] = spring_elongation(s, Kinematics::small, u, e);
  for (std::size_t t = 0; t < c.size(); ++t) {
    double g[3];
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId e = c.springs[3 * t + k];
      g[k] = scale[e] * h_[e];
    }
    const double m01 = c.coupling[3 * t], m12 = c.coupling[3 * t + 1], m20 = c.coupling[3 * t + 2];
    coupling_sum_[3 * t] = m01 * g[1] + m20 * g[2];
    coupling_sum_[3 * t + 1] = m01 * g[0] + m12 * g[2];
    coupling_sum_[3 * t + 2] = m12 * g[1] + m20 * g[0];
  }
  std::optional<Event> best;
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t e = 0; e < n; ++e) {
    const auto spring = static_cast<SpringId>(e);
    const double h = h_[e];
    if (broken_[e] != 0 || !(h > 0.0)) continue;
    double factor = 0.0;
    if (tooth_[e] == 0) {
      // 2 Y = K h^2 + h sum_l M_kl g_l / s: what a unit of damage releases, twice.
      // Its onset: a spring of infinite capacity (only a slit breaks springs) never starts.
      const double onset = s.onset_elongation[e];
      if (!(onset < std::numeric_limits<double>::infinity())) continue;
      const double K = s.stiffness_normal[e];
      const double twice_release = K * h * h + h * coupling_of(spring) / scale[e];
      if (!(twice_release > 0.0)) continue;
      factor = onset / std::sqrt(twice_release / K);
      if (!(factor < least)) continue;
      if (rankine) factor = std::max(factor, stress_load_factor(m, spring, h_, scale));
    } else {
      const double release = jump_release(m, spring, scale[e]);
      if (!(release > 0.0)) continue;
      factor = std::sqrt(jump_energy(m, spring) / release);
    }
    if (factor < least) {
      least = factor;
      best = Event{spring, factor, h, 0.0};
    }
  }
  // Its jump's release at lambda u.
  if (best) best->released = best->load_factor * best->load_factor * jump_release(m, best->spring, scale[best->spring]);
  return best;
}

double SawToothDamage::coupling_of(SpringId e) const {
  double sum = 0.0;
  for (int side = 0; side < 2; ++side) {
    const std::uint32_t slot = slots_of_spring_[2 * e + static_cast<std::size_t>(side)];
    if (slot != kNoTriangle) sum += coupling_sum_[slot];
  }
  return sum;
}

double SawToothDamage::jump_release(const LatticeModel& m, SpringId e, double now) const {
  // W(s) - W(s') of the spring's s^2 K h^2 / 2 and its pairs' s h c.
  const std::vector<SawTooth>& teeth = teeth_of(m, e);
  const std::size_t next = tooth_[e] + 1;
  const double after = next < teeth.size() ? std::sqrt(1.0 - teeth[next].damage) : 0.0;
  const double K = m.springs.stiffness_normal[e], h = h_[e];
  return 0.5 * K * h * h * (now * now - after * after) + h * coupling_of(e) * (now - after);
}

}  // namespace latdem
