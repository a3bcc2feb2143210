#include "latdem/dem/spring_runs.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/springs/central_laws.hpp"

// Each pass below exists in vector versions (vector_versions.hpp); this file
// is built with -fno-math-errno too, so that sqrt vectorises. Every version
// computes each spring with the same IEEE operations as compute_spring_forces.

namespace latdem {

SpringRuns build_spring_runs(const SpringArrays& s, const BandSchedule& schedule) {
  const BandSchedule local = schedule.empty() ? single_band(0, s.size(), 0) : BandSchedule{};
  const BandSchedule& bands = schedule.empty() ? local : schedule;
  SpringRuns r;
  r.spring_of_slot.reserve(s.size());
  // Springs of one run share j - i, n0 and L bit for bit; within a part they
  // are sorted by that, then by i, so each run is a stretch of the order.
  const auto geometry = [&](SpringId e) {
    return std::tuple{s.node_j[e] - s.node_i[e], std::bit_cast<std::uint64_t>(s.rest_direction[e].x),
                      std::bit_cast<std::uint64_t>(s.rest_direction[e].y),
                      std::bit_cast<std::uint64_t>(s.rest_length[e])};
  };
  std::vector<SpringId> part;
  const auto add_part = [&](std::size_t begin, std::size_t end, NodeId limit, bool crossing) {
    part.clear();
    for (std::size_t e = begin; e < end; ++e) {
      const bool crosses = schedule.empty() ? false : s.node_j[e] >= limit;
      if (crosses == crossing) part.push_back(static_cast<SpringId>(e));
    }
    std::sort(part.begin(), part.end(), [&](SpringId a, SpringId b) {
      return std::pair{geometry(a), s.node_i[a]} < std::pair{geometry(b), s.node_i[b]};
    });
    for (std::size_t k = 0; k < part.size(); ++k) {
      const SpringId e = part[k];
      const bool extends =
          k > 0 && geometry(part[k - 1]) == geometry(e) && s.node_i[e] == r.runs.back().first_i + r.runs.back().count;
      if (extends) {
        ++r.runs.back().count;
      } else {
        r.runs.push_back({s.node_i[e], s.node_j[e] - s.node_i[e], 1,
                          static_cast<std::uint32_t>(r.spring_of_slot.size()), s.rest_direction[e], s.rest_length[e]});
      }
      r.spring_of_slot.push_back(e);
    }
  };
  for (std::size_t b = 0; b < bands.bands(); ++b) {
    r.band_run_begin.push_back(r.runs.size());
    add_part(bands.spring_begin[b], bands.spring_begin[b + 1], bands.node_begin[b + 1], false);
    r.band_run_crossing.push_back(r.runs.size());
    add_part(bands.spring_begin[b], bands.spring_begin[b + 1], bands.node_begin[b + 1], true);
  }
  r.band_run_begin.push_back(r.runs.size());
  if (r.slots() != s.size()) throw std::logic_error("the band schedule does not cover every spring");
  gather_law_parameters(s, r.spring_of_slot, r);
  return r;
}

void gather_slots(const SpringRuns& runs, std::span<const std::uint8_t> per_spring, std::vector<double>& per_slot) {
  per_slot.resize(runs.slots());
  for (std::size_t k = 0; k < runs.slots(); ++k) per_slot[k] = per_spring[runs.spring_of_slot[k]] != 0 ? 1.0 : 0.0;
}

void runs_with_broken(const SpringRuns& runs, std::span<const double> broken_slot, std::vector<std::uint8_t>& per_run) {
  per_run.assign(runs.runs.size(), 0);
  for (std::size_t r = 0; r < runs.runs.size(); ++r) {
    for (std::uint32_t k = 0; k < runs.runs[r].count; ++k)
      per_run[r] |= broken_slot[runs.runs[r].first_slot + k] != 0.0;
  }
}

namespace {

/// Springs computed together: their forces wait in these buffers (on the
/// stack, in L1) between the computing loop and the two adding loops.
constexpr std::ptrdiff_t kChunk = 128;

struct PassArgs {
  const SpringRuns* runs;
  const Vec2* u;
  Vec2* f;
  RunRuptureState* rupture;
  std::size_t run_begin, run_end;
  bool add_i = true, add_j = true;  ///< which ends take the forces (RunEnds)
};

/// A central spring's elongation h and the unit direction of its force on
/// its i end, from its end displacements du = u_j - u_i: the operations of
/// spring_forces.cpp, one spring at a time (outside the vector blocks).
struct CentralDeformation {
  double h;
  Vec2 direction;
};

template <Kinematics kKinematics>
inline CentralDeformation central_deformation(const SpringRun& run, double dux, double duy) {
  const Vec2 n0 = run.rest_direction;
  if constexpr (kKinematics == Kinematics::small) {
    return {n0.x * dux + n0.y * duy, n0};
  } else {
    const double L = run.rest_length;
    const Vec2 d0 = L * n0;
    const double dx = d0.x + dux, dy = d0.y + duy;
    const double len = std::sqrt(dx * dx + dy * dy);
    const double inv = 1.0 / len;
    return {len - L, {inv * dx, inv * dy}};
  }
}

/// The force on the i end of a spring with normal force K h.
inline Vec2 central_force(double normal_force, const CentralDeformation& d) {
  return {normal_force * d.direction.x, normal_force * d.direction.y};
}

/// The central laws of eight slots from `slot` on, as two vectors of four
/// springs (each value in both lanes of its spring's x and y).
template <template <class> class Law, bool kRupture>
[[gnu::always_inline]] inline void laws_at(const LawFieldPointers& P, std::size_t slot, Law<simd::v8>& a,
                                           Law<simd::v8>& b) {
  a = Law<simd::v8>::template load<kRupture>(
      P, [slot](const double* field) __attribute__((always_inline)) { return simd::pairs(simd::load4(field + slot)); });
  b = Law<simd::v8>::template load<kRupture>(
      P, [slot](const double* field)
             __attribute__((always_inline)) { return simd::pairs(simd::load4(field + slot + 4)); });
}

/// Records the break of slot `slot` (spring i = first_i + k of `run`).
template <template <class> class Law, Kinematics kKinematics, bool kShear>
void record_break(const SpringRuns& R, std::size_t run_index, const SpringRun& run, std::ptrdiff_t k, double h,
                  double g, const Vec2* u, RunRuptureState& rupture) {
  const std::size_t slot = run.first_slot + static_cast<std::size_t>(k);
  const Law<double> law = law_at<Law<double>, true>(pointers_of(R), slot);
  const NodeId i = run.first_i + static_cast<NodeId>(k), j = i + run.offset;
  double energy = 0.0;
  if (rupture.drift_velocity.empty()) {
    energy = law.energy(h);
    if constexpr (kShear) energy += LinearSpring{R.stiffness_shear[slot]}.energy(g);
  } else {
    const Vec2 du_before = end_difference_before_drift(u, rupture.drift_velocity, rupture.dt, i, j);
    energy = law.released_energy(central_deformation<kKinematics>(run, du_before.x, du_before.y).h, h);
    if constexpr (kShear) {
      energy += released_energy(R.stiffness_shear[slot], dot(perpendicular(run.rest_direction), du_before), g);
    }
  }
  rupture.broken_slot[slot] = 1.0;
  if (!rupture.run_has_broken.empty()) rupture.run_has_broken[run_index] = 1;
  rupture.broken_spring[R.spring_of_slot[slot]] = 1;
  rupture.breaks->push_back({0.0, R.spring_of_slot[slot], law.force(h), energy});
}

/// One spring of central_pass outside its blocks of eight: the same operations.
template <template <class> class Law, Kinematics kKinematics>
inline Vec2 scalar_force(const LawFieldPointers& P, const SpringRun& run, std::ptrdiff_t s, double dux, double duy,
                         double& energy, bool want_energy) {
  const CentralDeformation d = central_deformation<kKinematics>(run, dux, duy);
  const Law<double> law = law_at<Law<double>, false>(P, run.first_slot + static_cast<std::size_t>(s));
  if (want_energy) energy += law.energy(d.h);
  return central_force(law.force(d.h), d);
}

/// scalar_force for a spring that can break (slot `first_slot + s` of run).
template <template <class> class Law, Kinematics kKinematics>
inline Vec2 scalar_force_with_rupture(const SpringRuns& R, const LawFieldPointers& P, std::size_t run_index,
                                      const SpringRun& run, std::ptrdiff_t s, double dux, double duy, const PassArgs& a,
                                      double& energy, bool want_energy) {
  const std::size_t slot = run.first_slot + static_cast<std::size_t>(s);
  const Law<double> law = law_at<Law<double>, true>(P, slot);
  const CentralDeformation d = central_deformation<kKinematics>(run, dux, duy);
  if (a.rupture->broken_slot[slot] == 0.0 && law.breaks(d.h)) {
    record_break<Law, kKinematics, false>(R, run_index, run, s, d.h, 0.0, a.u, *a.rupture);
  }
  const double broken = a.rupture->broken_slot[slot];
  if (want_energy) energy += law.energy(d.h, broken);
  return central_force(law.force(d.h, broken), d);
}

/// The pass of central springs (no shear), eight
/// springs at a time on the interleaved x, y of u and f (simd.hpp): no
/// shuffle for the loads and stores, one to sum the components of n0 . du
/// (or d . d), one to give K to both components; finite kinematics gathers
/// the eight |d|^2 into one vector for the square root and the division.
/// Each spring's force takes the same operations as in compute_spring_forces.
template <template <class> class Law, Kinematics kKinematics, bool kEnergy, bool kRupture>
[[gnu::always_inline]] inline double central_pass(const PassArgs& a) {
  using simd::v8;
  const SpringRuns& R = *a.runs;
  const LawFieldPointers P = pointers_of(R);
  v8 energy8 = simd::splat(0.0);  // each spring's energy in both its lanes
  double energy = 0.0;
  double* f = &a.f->x;
  const double* u = &a.u->x;
  for (std::size_t r = a.run_begin; r < a.run_end; ++r) {
    const SpringRun run = R.runs[r];
    const Vec2 n0 = run.rest_direction;
    const double L = run.rest_length;
    const Vec2 d0 = L * n0;
    const v8 N = simd::splat2(n0.x, n0.y), D0 = simd::splat2(d0.x, d0.y), Lv = simd::splat(L);
    const std::ptrdiff_t count = run.count, off = 2 * static_cast<std::ptrdiff_t>(run.offset);
    const double* ui = u + 2 * static_cast<std::ptrdiff_t>(run.first_i);
    double* fi = f + 2 * static_cast<std::ptrdiff_t>(run.first_i);
    // Forces on the i ends of springs s .. s + 7, as two vectors of four.
    simd::m8 breaking = simd::m8{};  // lanes whose spring may break (kRupture)
    // Whether the run holds broken springs: without, no re-contact law.
    const bool run_has_broken = kRupture && (a.rupture->run_has_broken.empty() || a.rupture->run_has_broken[r] != 0);
    const auto forces = [&](std::ptrdiff_t s, v8 & Fa, v8 & Fb) __attribute__((always_inline)) {
      const v8 du_a = simd::load(ui + 2 * s + off) - simd::load(ui + 2 * s);
      const v8 du_b = simd::load(ui + 2 * s + 8 + off) - simd::load(ui + 2 * s + 8);
      Law<v8> law_a, law_b;  // springs s .. s + 3 and s + 4 .. s + 7
      laws_at<Law, kRupture>(P, run.first_slot + static_cast<std::size_t>(s), law_a, law_b);
      v8 ha, hb, Ea, Eb;  // elongations; unit directions (finite kinematics)
      if constexpr (kKinematics == Kinematics::small) {
        ha = simd::pair_sums(N * du_a);
        hb = simd::pair_sums(N * du_b);
        Fa = law_a.force(ha) * N;
        Fb = law_b.force(hb) * N;
      } else {
        const v8 da = D0 + du_a, db = D0 + du_b;
        const v8 len = simd::sqrt(simd::evens(simd::pair_sums(da * da), simd::pair_sums(db * db)));
        const v8 inv = 1.0 / len;
        ha = simd::low_pairs(len) - Lv;
        hb = simd::high_pairs(len) - Lv;
        Ea = simd::low_pairs(inv) * da;
        Eb = simd::high_pairs(inv) * db;
        Fa = law_a.force(ha) * Ea;
        Fb = law_b.force(hb) * Eb;
      }
      if constexpr (kRupture) {
        // Breaks are rare: the vector loop marks the springs that may break
        // and applies their intact forces; settle_breaks then breaks them
        // and takes those forces back. No vector comparisons: GCC lowers
        // those before it makes the vector versions, for the baseline ISA,
        // one lane at a time; sign bits and exact arithmetic do the same.
        const std::size_t slot = run.first_slot + static_cast<std::size_t>(s);
        if (!run_has_broken) {
          // All eight intact.
          breaking |= law_a.breaks(ha) | law_b.breaks(hb);
          if constexpr (kEnergy) energy8 += law_a.energy(ha) + law_b.energy(hb);
          return;
        }
        const v8 broken = simd::load(a.rupture->broken_slot.data() + slot);
        const v8 broken_a = simd::low_pairs(broken), broken_b = simd::high_pairs(broken);
        // An intact spring (0.0 in `broken`) breaks.
        breaking |= (law_a.breaks(ha) & simd::zero_lanes(broken_a)) | (law_b.breaks(hb) & simd::zero_lanes(broken_b));
        // A broken one (1.0) follows the law once broken (re-contact).
        const v8 force_a = law_a.force(ha, broken_a), force_b = law_b.force(hb, broken_b);
        if constexpr (kKinematics == Kinematics::small) {
          Fa = force_a * N;
          Fb = force_b * N;
        } else {
          Fa = force_a * Ea;
          Fb = force_b * Eb;
        }
        if constexpr (kEnergy) energy8 += law_a.energy(ha, broken_a) + law_b.energy(hb, broken_b);
      } else if constexpr (kEnergy) {
        energy8 += law_a.energy(ha) + law_b.energy(hb);
      }
    };
    // After the vector loop over springs [0, end): break the springs whose
    // tension reached their capacity and take back the forces it gave them
    // (a spring breaks in tension, so its broken force is zero); in run
    // order, so the result does not depend on the threads.
    const auto settle_breaks = [&](std::ptrdiff_t end) {
      if constexpr (kRupture) {
        if (!simd::any(breaking)) return;
        for (std::ptrdiff_t k = 0; k < end; ++k) {
          const std::size_t slot = run.first_slot + static_cast<std::size_t>(k);
          if (a.rupture->broken_slot[slot] != 0.0) continue;
          const CentralDeformation d =
              central_deformation<kKinematics>(run, ui[2 * k + off] - ui[2 * k], ui[2 * k + off + 1] - ui[2 * k + 1]);
          const double h = d.h;
          const Law<double> intact = law_at<Law<double>, true>(P, slot);
          if (!intact.breaks(h)) continue;
          const Vec2 F = central_force(intact.force(h), d);
          record_break<Law, kKinematics, false>(R, r, run, k, h, 0.0, a.u, *a.rupture);
          if (a.add_i) {
            fi[2 * k] -= F.x;
            fi[2 * k + 1] -= F.y;
          }
          if (a.add_j) {
            fi[2 * k + off] += F.x;
            fi[2 * k + off + 1] += F.y;
          }
          if constexpr (kEnergy) energy -= intact.energy(h);
        }
      }
    };
    const auto scalar = [&](std::ptrdiff_t s) __attribute__((always_inline)) {
      if constexpr (kRupture) {
        return scalar_force_with_rupture<Law, kKinematics>(R, P, r, run, s, ui[2 * s + off] - ui[2 * s],
                                                           ui[2 * s + off + 1] - ui[2 * s + 1], a, energy, kEnergy);
      } else {
        return scalar_force<Law, kKinematics>(P, run, s, ui[2 * s + off] - ui[2 * s],
                                              ui[2 * s + off + 1] - ui[2 * s + 1], energy, kEnergy);
      }
    };
    std::ptrdiff_t s = 0;
    if (run.offset == 1 && a.add_i && a.add_j) {
      // Along a row node k is the j end of spring k - 1 and the i end of
      // spring k: f_k += F_k - F_(k-1), one load and store per node.
      v8 previous = simd::splat(0.0);
      for (; s + 8 <= count; s += 8) {
        v8 Fa, Fb;
        forces(s, Fa, Fb);
        simd::store(fi + 2 * s, simd::load(fi + 2 * s) + (Fa - simd::shift_in(previous, Fa)));
        simd::store(fi + 2 * s + 8, simd::load(fi + 2 * s + 8) + (Fb - simd::shift_in(Fa, Fb)));
        previous = Fb;
      }
      Vec2 before = {previous[6], previous[7]};
      settle_breaks(s);
      for (; s < count; ++s) {
        const Vec2 F = scalar(s);
        fi[2 * s] += F.x - before.x;
        fi[2 * s + 1] += F.y - before.y;
        before = F;
      }
      fi[2 * count] -= before.x;
      fi[2 * count + 1] -= before.y;
    } else {
      double* fj = fi + off;
      for (; s + 8 <= count; s += 8) {
        v8 Fa, Fb;
        forces(s, Fa, Fb);
        if (a.add_i) {
          simd::store(fi + 2 * s, simd::load(fi + 2 * s) + Fa);
          simd::store(fi + 2 * s + 8, simd::load(fi + 2 * s + 8) + Fb);
        }
        if (a.add_j) {
          simd::store(fj + 2 * s, simd::load(fj + 2 * s) - Fa);
          simd::store(fj + 2 * s + 8, simd::load(fj + 2 * s + 8) - Fb);
        }
      }
      settle_breaks(s);
      for (; s < count; ++s) {
        const Vec2 F = scalar(s);
        if (a.add_i) {
          fi[2 * s] += F.x;
          fi[2 * s + 1] += F.y;
        }
        if (a.add_j) {
          fj[2 * s] -= F.x;
          fj[2 * s + 1] -= F.y;
        }
      }
    }
  }
  if constexpr (kEnergy) {
    // Both lanes of a spring hold its energy: the even lanes sum them once.
    energy += (energy8[0] + energy8[2]) + (energy8[4] + energy8[6]);
  }
  return energy;
}

/// The pass of normal + shear springs (small kinematics only: a shear spring
/// measured against fixed directions has no finite form), a chunk of springs
/// at a time: the deformation, the rupture test, the forces, each a loop the
/// compiler vectorises, through buffers in L1. Slower than central_pass (the
/// auto-vectoriser splits x and y), and the least used model.
template <template <class> class Law, bool kRupture, bool kEnergy>
[[gnu::always_inline]] inline double shear_run_pass(const PassArgs& a) {
  const SpringRuns& R = *a.runs;
  const LawFieldPointers P = pointers_of(R);
  double energy = 0.0;
  alignas(64) double Fx[kChunk], Fy[kChunk], H[kChunk], G[kChunk];
  for (std::size_t r = a.run_begin; r < a.run_end; ++r) {
    const SpringRun run = R.runs[r];
    const Vec2 n0 = run.rest_direction;
    const Vec2 t0 = perpendicular(n0);
    for (std::ptrdiff_t c0 = 0; c0 < static_cast<std::ptrdiff_t>(run.count); c0 += kChunk) {
      const std::ptrdiff_t n = std::min<std::ptrdiff_t>(kChunk, static_cast<std::ptrdiff_t>(run.count) - c0);
      const std::size_t slot0 = run.first_slot + static_cast<std::size_t>(c0);
      const Vec2* __restrict ui = a.u + run.first_i + c0;
      const Vec2* __restrict uj = ui + run.offset;
      const double* __restrict Ks = R.stiffness_shear.data() + slot0;
      // 1. Deformation: elongation h and slip g.
      for (std::ptrdiff_t s = 0; s < n; ++s) {
        const double dux = uj[s].x - ui[s].x, duy = uj[s].y - ui[s].y;
        H[s] = n0.x * dux + n0.y * duy;
        G[s] = t0.x * dux + t0.y * duy;
      }
      // 2. Rupture, decided before the force is applied; breaks are rare, so
      // a vectorised test first and the bookkeeping only when one breaks.
      const double* broken = nullptr;
      if constexpr (kRupture) {
        const double* __restrict b = a.rupture->broken_slot.data() + slot0;
        int any = 0;
        for (std::ptrdiff_t s = 0; s < n; ++s)
          any |= static_cast<int>(b[s] == 0) & static_cast<int>(law_at<Law<double>, true>(P, slot0 + s).breaks(H[s]));
        if (any != 0) {
          for (std::ptrdiff_t s = 0; s < n; ++s) {
            if (b[s] == 0 && law_at<Law<double>, true>(P, slot0 + s).breaks(H[s])) {
              record_break<Law, Kinematics::small, true>(R, r, run, c0 + s, H[s], G[s], a.u, *a.rupture);
            }
          }
        }
        broken = b;
      }
      // 3. Forces (a broken spring pushes back in compression only, without
      // shear: re-contact); the i ends take +F here. The j ends take -F in a
      // loop of their own: along a row j = i + 1, and one loop would carry a
      // dependence from each spring to the next.
      Vec2* __restrict fi = a.f + run.first_i + c0;
      for (std::ptrdiff_t s = 0; s < n; ++s) {
        const Law<double> law = law_at<Law<double>, false>(P, slot0 + s);
        double normal_force, shear_force;
        if constexpr (kRupture) {
          normal_force = law.force(H[s], broken[s]);
          shear_force = RupturedShear{Ks[s], broken[s]}.force(G[s]);
        } else {
          normal_force = law.force(H[s]);
          shear_force = LinearSpring{Ks[s]}.force(G[s]);
        }
        Fx[s] = normal_force * n0.x + shear_force * t0.x;
        Fy[s] = normal_force * n0.y + shear_force * t0.y;
        fi[s].x += Fx[s];
        fi[s].y += Fy[s];
      }
      if constexpr (kEnergy) {
        for (std::ptrdiff_t s = 0; s < n; ++s) {
          const Law<double> law = law_at<Law<double>, false>(P, slot0 + s);
          if constexpr (kRupture) {
            energy += law.energy(H[s], broken[s]) + RupturedShear{Ks[s], broken[s]}.energy(G[s]);
          } else {
            energy += law.energy(H[s]) + LinearSpring{Ks[s]}.energy(G[s]);
          }
        }
      }
      // 4. Equal and opposite: -F on the j ends.
      Vec2* __restrict fj = a.f + run.first_i + run.offset + c0;
      for (std::ptrdiff_t s = 0; s < n; ++s) {
        fj[s].x -= Fx[s];
        fj[s].y -= Fy[s];
      }
    }
  }
  return energy;
}

// One entry point per law and variant, each compiled in the vector versions
// above, and their table, indexed by [law][model][rupture][energy]
// (CentralLaw's order is LATDEM_CENTRAL_LAWS').
using Pass = double (*)(const PassArgs&);
using PassTable = Pass[3][2][2];
#define LATDEM_SHEAR_PASS(NAME, LAW, RUPTURE, ENERGY)     \
  LATDEM_VECTOR_VERSIONS double NAME(const PassArgs& a) { \
    return shear_run_pass<LAW, RUPTURE, ENERGY>(a);       \
  }
#define LATDEM_CENTRAL_PASS(NAME, LAW, KIN, ENERGY, RUPTURE) \
  LATDEM_VECTOR_VERSIONS double NAME(const PassArgs& a) {    \
    return central_pass<LAW, KIN, ENERGY, RUPTURE>(a);       \
  }
#define LATDEM_RUN_PASSES(LAW, NAME)                                                              \
  LATDEM_CENTRAL_PASS(NAME##_small, LAW, Kinematics::small, false, false)                         \
  LATDEM_CENTRAL_PASS(NAME##_small_energy, LAW, Kinematics::small, true, false)                   \
  LATDEM_CENTRAL_PASS(NAME##_small_rupture, LAW, Kinematics::small, false, true)                  \
  LATDEM_CENTRAL_PASS(NAME##_small_rupture_energy, LAW, Kinematics::small, true, true)            \
  LATDEM_SHEAR_PASS(NAME##_shear, LAW, false, false)                                              \
  LATDEM_SHEAR_PASS(NAME##_shear_energy, LAW, false, true)                                        \
  LATDEM_SHEAR_PASS(NAME##_shear_rupture, LAW, true, false)                                       \
  LATDEM_SHEAR_PASS(NAME##_shear_rupture_energy, LAW, true, true)                                 \
  LATDEM_CENTRAL_PASS(NAME##_finite, LAW, Kinematics::finite, false, false)                       \
  LATDEM_CENTRAL_PASS(NAME##_finite_energy, LAW, Kinematics::finite, true, false)                 \
  LATDEM_CENTRAL_PASS(NAME##_finite_rupture, LAW, Kinematics::finite, false, true)                \
  LATDEM_CENTRAL_PASS(NAME##_finite_rupture_energy, LAW, Kinematics::finite, true, true)          \
  constexpr PassTable NAME##_passes = {                                                           \
      {{NAME##_small, NAME##_small_energy}, {NAME##_small_rupture, NAME##_small_rupture_energy}}, \
      {{NAME##_shear, NAME##_shear_energy}, {NAME##_shear_rupture, NAME##_shear_rupture_energy}}, \
      {{NAME##_finite, NAME##_finite_energy}, {NAME##_finite_rupture, NAME##_finite_rupture_energy}}};
LATDEM_CENTRAL_LAWS(LATDEM_RUN_PASSES)
#define LATDEM_RUN_PASS_TABLE(LAW, NAME) &NAME##_passes,
constexpr const PassTable* kPasses[] = {LATDEM_CENTRAL_LAWS(LATDEM_RUN_PASS_TABLE)};
#undef LATDEM_RUN_PASS_TABLE
#undef LATDEM_RUN_PASSES
#undef LATDEM_CENTRAL_PASS
#undef LATDEM_SHEAR_PASS

}  // namespace

double add_spring_run_forces(const SpringRuns& runs, Kinematics kinematics, std::span<const Vec2> u, std::span<Vec2> f,
                             RunRuptureState* rupture, std::size_t run_begin, std::size_t run_end, bool want_energy,
                             RunEnds ends) {
  if (rupture != nullptr && (rupture->capacity.size() != runs.slots() || rupture->broken_slot.size() != runs.slots())) {
    throw std::invalid_argument("rupture state does not fit the spring runs");
  }
  if (ends != RunEnds::both && (rupture != nullptr || runs.has_shear())) {
    throw std::invalid_argument("only elastic central springs can give their forces to one end at a time");
  }
  // The j ends alone: the energy was counted with the i ends.
  if (ends == RunEnds::j) want_energy = false;
  const PassArgs a{&runs, u.data(), f.data(), rupture, run_begin, run_end, ends != RunEnds::j, ends != RunEnds::i};
  // build_lattice_model refuses shear springs with finite kinematics.
  const int model = kinematics == Kinematics::finite ? 2 : runs.has_shear() ? 1 : 0;
  const PassTable& passes = *kPasses[static_cast<int>(runs.central_law)];
  return passes[model][rupture != nullptr ? 1 : 0][want_energy ? 1 : 0](a);
}

}  // namespace latdem
