#include "latdem/dem/spring_forces.hpp"

#include <algorithm>
#include <vector>

#include "latdem/fracture/linear_softening.hpp"
#include "latdem/springs/central_laws.hpp"

namespace latdem {
namespace {

/// How spring e is deformed. Small kinematics: elongation h = n0.(u_j - u_i)
/// (Eq. 5) and shear slip g = t0.(u_j - u_i), forces along the fixed n0, t0.
/// Finite: h = |L n0 + u_j - u_i| - L along the current line.
struct SpringDeformation {
  double h;
  double g;
  Vec2 normal;  ///< unit direction of the normal force on node i (from i toward j)
  Vec2 tangent;
};

template <Kinematics kKinematics, bool kShear>
inline SpringDeformation deformation(const SpringArrays& s, std::size_t e, Vec2 du) {
  const Vec2 n0 = s.rest_direction[e];
  if constexpr (kKinematics == Kinematics::small) {
    if constexpr (kShear) {
      const Vec2 t0 = perpendicular(n0);
      return {dot(n0, du), dot(t0, du), n0, t0};
    } else {
      return {dot(n0, du), 0.0, n0, {}};
    }
  } else {
    const double L = s.rest_length[e];
    const Vec2 d = L * n0 + du;
    const double len = norm(d);
    return {len - L, 0.0, (1.0 / len) * d, {}};
  }
}

struct SpringEvaluation {
  Vec2 force_on_i;
  double energy;
};

/// The spring's laws in its state: the central law across rupture, and
/// the shear spring's (tensile_rupture.hpp), nothing once broken.
template <class Law, bool kShear>
inline SpringEvaluation evaluate(const LawFieldPointers& laws, std::size_t e, const SpringDeformation& d, bool broken) {
  const double b = broken ? 1.0 : 0.0;
  const Law normal = law_at<Law, false>(laws, e);
  if constexpr (kShear) {
    const RupturedShear shear{laws.stiffness_shear[e], b};
    return {normal.force(d.h, b) * d.normal + shear.force(d.g) * d.tangent, normal.energy(d.h, b) + shear.energy(d.g)};
  } else {
    return {normal.force(d.h, b) * d.normal, normal.energy(d.h, b)};
  }
}

/// Spring e's deformation one step back, from undoing the last drift,
/// u - dt v; its present one when the pass follows no drift.
template <Kinematics kKinematics, bool kShear>
SpringDeformation deformation_before(const SpringArrays& s, std::size_t e, const SpringDeformation& now,
                                     std::span<const Vec2> u, const RuptureState& r) {
  if (r.drift_velocity.empty()) return now;
  return deformation<kKinematics, kShear>(
      s, e, end_difference_before_drift(u.data(), r.drift_velocity, r.dt, s.node_i[e], s.node_j[e]));
}

/// Energy spring e takes with it as it breaks (see released_energy).
template <class Law, Kinematics kKinematics, bool kShear>
double released(const SpringArrays& s, const LawFieldPointers& laws, std::size_t e, const SpringDeformation& now,
                std::span<const Vec2> u, const RuptureState& r) {
  if (r.drift_velocity.empty()) return evaluate<Law, kShear>(laws, e, now, false).energy;
  const SpringDeformation before = deformation_before<kKinematics, kShear>(s, e, now, u, r);
  double energy = law_at<Law, false>(laws, e).released_energy(before.h, now.h);
  if constexpr (kShear) energy += released_energy(s.stiffness_shear[e], before.g, now.g);
  return energy;
}

/// An intact softening spring (linear_softening.hpp) at deformation d:
/// raises its peak elongation, adds what its new damage dissipates, and
/// breaks it at h_c (then returns nothing: the caller applies contact).
template <Kinematics kKinematics>
SpringEvaluation soften(const SpringArrays& s, std::size_t e, const SpringDeformation& d, std::span<const Vec2> u,
                        RuptureState& r, bool& broken) {
  const double K = s.stiffness_normal[e];
  const LinearSoftening law = softening_of(s, e);
  const double kappa_before = r.peak_elongation[e];
  const double damage_before = law.damage(kappa_before);
  if (d.h <= kappa_before)
    return {softened_force(K, damage_before, d.h) * d.normal, softened_energy(K, damage_before, d.h)};
  r.peak_elongation[e] = d.h;
  const double h_before = deformation_before<kKinematics, false>(s, e, d, u, r).h;
  if (law.breaks(d.h)) {
    r.broken[e] = 1;
    r.breaks->push_back({0.0, static_cast<std::uint32_t>(e), softened_force(K, damage_before, d.h),
                         softening_dissipation(K, h_before, d.h, damage_before, 1.0)});
    broken = true;
    return {};
  }
  const double damage = law.damage(d.h);
  r.softening_dissipation += softening_dissipation(K, h_before, d.h, damage_before, damage);
  return {softened_force(K, damage, d.h) * d.normal, softened_energy(K, damage, d.h)};
}

template <class Law, Kinematics kKinematics, bool kShear, bool kEnergy, bool kRupture, bool kSoftening, BandPart kPart>
double force_pass(const SpringArrays& s, const LawFieldPointers& laws, std::span<const Vec2> u, std::span<Vec2> f,
                  RuptureState* rupture, std::size_t begin, std::size_t end, NodeId node_limit) {
  double energy = 0.0;
  const NodeId* node_i = s.node_i.data();
  const NodeId* node_j = s.node_j.data();
  for (std::size_t e = begin; e < end; ++e) {
    const NodeId i = node_i[e];
    const NodeId j = node_j[e];
    if constexpr (kPart == BandPart::inside) {
      if (j >= node_limit) continue;
    } else if constexpr (kPart == BandPart::crossing) {
      if (j < node_limit) continue;
    }
    const SpringDeformation d = deformation<kKinematics, kShear>(s, e, u[j] - u[i]);
    bool broken = false;
    if constexpr (kSoftening) {
      if (rupture->broken[e] == 0) {
        const SpringEvaluation r = soften<kKinematics>(s, e, d, u, *rupture, broken);
        if (!broken) {
          f[i] += r.force_on_i;
          f[j] -= r.force_on_i;
          if constexpr (kEnergy) energy += r.energy;
          continue;
        }
      }
      broken = true;
    } else if constexpr (kRupture) {
      broken = rupture->broken[e] != 0;
      if (!broken) {
        const Law law = law_at<Law, true>(laws, e);
        if (law.breaks(d.h)) {
          // Decided on the positions of this step, before the force is applied.
          rupture->broken[e] = 1;
          rupture->breaks->push_back({0.0, static_cast<std::uint32_t>(e), law.force(d.h),
                                      released<Law, kKinematics, kShear>(s, laws, e, d, u, *rupture)});
          broken = true;
        }
      }
    }
    const SpringEvaluation r = evaluate<Law, kShear>(laws, e, d, broken);
    f[i] += r.force_on_i;
    f[j] -= r.force_on_i;
    if constexpr (kEnergy) energy += r.energy;
  }
  return energy;
}

/// The pass's arguments beside its template parameters.
struct PassArgs {
  const SpringArrays& s;
  LawFieldPointers laws;  ///< the springs', with the rupture state's capacities
  std::span<const Vec2> u;
  std::span<Vec2> f;
  RuptureState* rupture;
  std::size_t begin, end;
  NodeId limit;
};

template <class Law, Kinematics kKinematics, bool kShear, bool kEnergy, bool kRupture, bool kSoftening, BandPart kPart>
double run_pass(const PassArgs& a) {
  return force_pass<Law, kKinematics, kShear, kEnergy, kRupture, kSoftening, kPart>(a.s, a.laws, a.u, a.f, a.rupture,
                                                                                    a.begin, a.end, a.limit);
}

template <class Law, bool kEnergy, bool kRupture, BandPart kPart>
double dispatch_kinematics(const PassArgs& a, Kinematics kin) {
  if constexpr (kRupture) {
    // build_lattice_model and the case refuse softening with shear springs.
    if (!a.rupture->peak_elongation.empty()) {
      return kin == Kinematics::small ? run_pass<Law, Kinematics::small, false, kEnergy, true, true, kPart>(a)
                                      : run_pass<Law, Kinematics::finite, false, kEnergy, true, true, kPart>(a);
    }
  }
  if (kin == Kinematics::small) {
    return a.s.has_shear() ? run_pass<Law, Kinematics::small, true, kEnergy, kRupture, false, kPart>(a)
                           : run_pass<Law, Kinematics::small, false, kEnergy, kRupture, false, kPart>(a);
  }
  // build_lattice_model refuses shear springs with finite kinematics.
  return run_pass<Law, Kinematics::finite, false, kEnergy, kRupture, false, kPart>(a);
}

template <class Law, bool kEnergy, bool kRupture>
double dispatch_part(const PassArgs& a, Kinematics kin, BandPart part) {
  switch (part) {
    case BandPart::all:
      return dispatch_kinematics<Law, kEnergy, kRupture, BandPart::all>(a, kin);
    case BandPart::inside:
      return dispatch_kinematics<Law, kEnergy, kRupture, BandPart::inside>(a, kin);
    case BandPart::crossing:
      return dispatch_kinematics<Law, kEnergy, kRupture, BandPart::crossing>(a, kin);
  }
  return 0.0;
}

double dispatch(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::span<Vec2> f,
                RuptureState* rupture, std::size_t begin, std::size_t end, NodeId limit, BandPart part, bool energy) {
  PassArgs a{s, pointers_of(s), u, f, rupture, begin, end, limit};
  if (rupture != nullptr) a.laws.capacity = rupture->capacity.data();
  return with_central_law<double>(s.central_law, [&]<class Law>(std::type_identity<Law>) {
    if (rupture != nullptr)
      return energy ? dispatch_part<Law, true, true>(a, kin, part) : dispatch_part<Law, false, true>(a, kin, part);
    return energy ? dispatch_part<Law, true, false>(a, kin, part) : dispatch_part<Law, false, false>(a, kin, part);
  });
}

}  // namespace

double add_spring_forces_range(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::span<Vec2> f,
                               RuptureState* rupture, std::size_t begin, std::size_t end, NodeId node_limit,
                               BandPart part, bool want_energy) {
  return dispatch(s, kin, u, f, rupture, begin, end, node_limit, part, want_energy);
}

void compute_spring_forces(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::span<Vec2> f,
                           RuptureState* rupture) {
  for (Vec2& fi : f) fi = {};
  dispatch(s, kin, u, f, rupture, 0, s.size(), 0, BandPart::all, false);
}

double compute_spring_forces_and_energy(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                                        std::span<Vec2> f, RuptureState* rupture) {
  for (Vec2& fi : f) fi = {};
  return dispatch(s, kin, u, f, rupture, 0, s.size(), 0, BandPart::all, true);
}

double elastic_energy(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                      std::span<const std::uint8_t> broken, std::span<const double> peak_elongation) {
  return elastic_energy_continued(s, kin, u, broken, peak_elongation, 0, s.size(), 0.0);
}

double elastic_energy_continued(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                                std::span<const std::uint8_t> broken, std::span<const double> peak_elongation,
                                std::size_t begin, std::size_t end, double energy) {
  for (std::size_t e = begin; e < end; ++e) {
    const bool is_broken = !broken.empty() && broken[e] != 0;
    if (!peak_elongation.empty() && !is_broken) {
      const double K = s.stiffness_normal[e];
      energy += softened_energy(K, softening_of(s, e).damage(peak_elongation[e]), spring_elongation(s, kin, u, e));
    } else {
      energy += spring_energy(s, kin, u, e, is_broken);
    }
  }
  return energy;
}

namespace {

SpringEvaluation evaluate_one(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::size_t e,
                              bool broken) {
  const Vec2 du = u[s.node_j[e]] - u[s.node_i[e]];
  const LawFieldPointers laws = pointers_of(s);
  return with_central_law<double>(s.central_law, [&]<class Law>(std::type_identity<Law>) {
    if (kin == Kinematics::small) {
      return s.has_shear() ? evaluate<Law, true>(laws, e, deformation<Kinematics::small, true>(s, e, du), broken)
                           : evaluate<Law, false>(laws, e, deformation<Kinematics::small, false>(s, e, du), broken);
    }
    return evaluate<Law, false>(laws, e, deformation<Kinematics::finite, false>(s, e, du), broken);
  });
}

}  // namespace

double spring_elongation_for(const SpringArrays& s, Kinematics kin, std::size_t e, Vec2 du) {
  return kin == Kinematics::small ? deformation<Kinematics::small, false>(s, e, du).h
                                  : deformation<Kinematics::finite, false>(s, e, du).h;
}

double spring_elongation(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::size_t e) {
  return spring_elongation_for(s, kin, e, u[s.node_j[e]] - u[s.node_i[e]]);
}

double spring_tension(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::size_t e) {
  const double h = spring_elongation(s, kin, u, e);
  return with_central_law<double>(s.central_law, [&]<class Law>(std::type_identity<Law>) {
    return law_at<Law, false>(pointers_of(s), e).force(h);
  });
}

namespace {

template <class Law, Kinematics kKinematics>
PeakSpringTension peak_tension_of(const SpringArrays& s, std::span<const Vec2> u, std::span<const std::uint8_t> broken,
                                  std::size_t first, std::size_t end) {
  // spring_tension's operations spring by spring, inlined.
  const LawFieldPointers laws = pointers_of(s);
  const double* capacity = s.capacity.empty() ? nullptr : s.capacity.data();
  PeakSpringTension peak{0.0, 0.0, first};
  for (std::size_t e = first; e < end; ++e) {
    if (broken[e] != 0) continue;
    const double h = deformation<kKinematics, false>(s, e, u[s.node_j[e]] - u[s.node_i[e]]).h;
    const double force = law_at<Law, false>(laws, e).force(h);
    if (force <= 0.0) continue;
    peak.force = std::max(peak.force, force);
    if (capacity != nullptr && force / capacity[e] > peak.ratio) {
      peak.ratio = force / capacity[e];
      peak.spring = e;
    }
  }
  return peak;
}

}  // namespace

PeakSpringTension peak_spring_tension(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u,
                                      std::span<const std::uint8_t> broken, std::size_t first, std::size_t end) {
  return with_central_law<double>(s.central_law, [&]<class Law>(std::type_identity<Law>) {
    return kin == Kinematics::small ? peak_tension_of<Law, Kinematics::small>(s, u, broken, first, end)
                                    : peak_tension_of<Law, Kinematics::finite>(s, u, broken, first, end);
  });
}

double spring_energy(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::size_t e, bool broken) {
  return evaluate_one(s, kin, u, e, broken).energy;
}

Vec2 spring_force_on_i(const SpringArrays& s, Kinematics kin, std::span<const Vec2> u, std::size_t e, bool broken) {
  return evaluate_one(s, kin, u, e, broken).force_on_i;
}

}  // namespace latdem
