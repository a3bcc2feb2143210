#include "latdem/dem/indexed_springs.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/springs/central_laws.hpp"

// The loops below exist in vector versions (vector_versions.hpp); this file
// is built with -fno-math-errno (so that sqrt vectorises) and, as the whole
// engine, -ffp-contract=off. Each loop computes one spring (or one
// triangle) per iteration with the operations of spring_forces.cpp and
// coupling_forces.cpp, so every version gives the same bits.

namespace latdem {

void IndexedScratch::reserve(std::size_t slots) {
  if (h.size() < slots) {
    h.resize(slots);
    axial.resize(slots);
    dir.resize(2 * slots);
  }
  // The pad sits after the slots asked for; the passes never write there.
  if (force.size() < 4 * slots + 4) force.resize(4 * slots + 4);
  force[4 * slots] = force[4 * slots + 1] = -0.0;
}

namespace {

/// Scatter rows (IndexedSprings::scatter_node) for slots [s0, s1) whose
/// force scratch starts at v2 index `first` for slot s0; `pad` is the -0.0
/// pair's v2 index.
void add_scatter_rows(IndexedSprings& r, std::size_t s0, std::size_t s1, std::size_t first, std::size_t pad) {
  struct Entry {
    NodeId node;
    std::uint32_t v2;
  };
  std::vector<Entry> entries;
  entries.reserve(2 * (s1 - s0));
  const auto index = [](std::size_t v) {
    if (v > UINT32_MAX) throw std::length_error("indexed springs: a band's scratch exceeds 2^32 forces");
    return static_cast<std::uint32_t>(v);
  };
  for (std::size_t k = s0; k < s1; ++k) {
    entries.push_back({r.node_i[k], index(first + 2 * (k - s0))});
    entries.push_back({r.node_j[k], index(first + 2 * (k - s0) + 1)});
  }
  // By node; each node's entries stay in slot order.
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.node < b.node; });
  for (std::size_t e = 0; e < entries.size();) {
    const NodeId node = entries[e].node;
    r.scatter_node.push_back(node);
    for (std::size_t w = 0; w < kScatterWidth; ++w) {
      const bool own = e < entries.size() && entries[e].node == node;
      r.scatter_entry.push_back(own ? entries[e++].v2 : index(pad));
    }
  }
  r.row_begin.push_back(r.scatter_node.size());
}

}  // namespace

IndexedSprings build_indexed_springs(const SpringArrays& s, const TriangleCouplingTerms& c,
                                     const BandSchedule& schedule, Kinematics kinematics) {
  const std::size_t n_springs = s.size();
  NodeId nodes = 0;
  for (std::size_t e = 0; e < n_springs; ++e) nodes = std::max({nodes, s.node_i[e] + 1, s.node_j[e] + 1});
  const BandSchedule one_band = schedule.empty() ? single_band(nodes, n_springs, c.size()) : BandSchedule{};
  const BandSchedule& bs = schedule.empty() ? one_band : schedule;
  const std::size_t bands = bs.bands();
  if (bs.spring_begin.back() != n_springs) throw std::logic_error("the band schedule does not cover every spring");
  if (!c.empty() && bs.triangle_begin.back() != c.size())
    throw std::logic_error("the band schedule does not cover every coupling triangle");

  // Each spring's band (that of node i) and group: 0 D_lo, 1 A, 2 D_hi, 3 C.
  enum : std::uint8_t { kLow = 0, kInside = 1, kHigh = 2, kCrossing = 3 };
  std::vector<std::uint32_t> band(n_springs);
  std::vector<std::uint8_t> group(n_springs, kInside);
  for (std::size_t b = 0; b < bands; ++b) {
    for (std::size_t e = bs.spring_begin[b]; e < bs.spring_begin[b + 1]; ++e) {
      band[e] = static_cast<std::uint32_t>(b);
      if (s.node_i[e] < bs.node_begin[b] || s.node_i[e] >= bs.node_begin[b + 1] || s.node_j[e] < s.node_i[e])
        throw std::logic_error("a spring outside its band");
      if (s.node_j[e] >= bs.node_begin[b + 1]) {
        if (b + 2 > bands || s.node_j[e] >= bs.node_begin[b + 2])
          throw std::logic_error("a spring reaches beyond the next band");
        group[e] = kCrossing;
      }
    }
  }
  // A triangle crosses boundary b when one of its edges does (it then has a
  // node in band b + 1); its other edges wait for crossing(b).
  std::vector<std::uint8_t> crosses(c.size(), 0);
  for (std::size_t b = 0; b < bands && !c.empty(); ++b) {
    for (std::size_t t = bs.triangle_begin[b]; t < bs.triangle_begin[b + 1]; ++t) {
      for (int k = 0; k < 3; ++k) crosses[t] = crosses[t] != 0 || group[c.springs[3 * t + k]] == kCrossing ? 1 : 0;
      if (crosses[t] == 0) continue;
      for (int k = 0; k < 3; ++k) {
        const SpringId e = c.springs[3 * t + k];
        if (group[e] == kCrossing) continue;
        const std::uint8_t g = band[e] == b ? kHigh : band[e] == b + 1 ? kLow : kInside;
        if (g == kInside || (group[e] != kInside && group[e] != g))
          throw std::logic_error("a crossing triangle's edge outside its boundary");
        group[e] = g;
      }
    }
  }

  IndexedSprings r;
  r.kinematics = kinematics;
  std::vector<std::size_t> slot_of(n_springs);
  for (std::size_t b = 0; b < bands; ++b) {
    r.band_begin.push_back(r.spring_of_slot.size());
    for (std::uint8_t g : {kLow, kInside, kHigh, kCrossing}) {
      if (g == kInside) r.inside_begin.push_back(r.spring_of_slot.size());
      if (g == kHigh) r.deferred_begin.push_back(r.spring_of_slot.size());
      if (g == kCrossing) r.crossing_begin.push_back(r.spring_of_slot.size());
      for (std::size_t e = bs.spring_begin[b]; e < bs.spring_begin[b + 1]; ++e) {
        if (group[e] != g) continue;
        slot_of[e] = r.spring_of_slot.size();
        r.spring_of_slot.push_back(static_cast<SpringId>(e));
      }
    }
  }
  r.band_begin.push_back(r.spring_of_slot.size());
  const std::size_t slots = r.slots();
  r.node_i.resize(slots);
  r.node_j.resize(slots);
  r.rest.resize(2 * slots);
  if (kinematics == Kinematics::finite) r.rest_length.resize(slots);
  for (std::size_t k = 0; k < slots; ++k) {
    const SpringId e = r.spring_of_slot[k];
    r.node_i[k] = s.node_i[e];
    r.node_j[k] = s.node_j[e];
    const Vec2 n0 = s.rest_direction[e];
    const double L = s.rest_length[e];
    if (kinematics == Kinematics::finite) {
      // L n0, as spring_forces.cpp computes it each time (the same product).
      r.rest[2 * k] = L * n0.x;
      r.rest[2 * k + 1] = L * n0.y;
      r.rest_length[k] = L;
    } else {
      r.rest[2 * k] = n0.x;
      r.rest[2 * k + 1] = n0.y;
    }
  }
  gather_law_parameters(s, r.spring_of_slot, r);
  for (std::size_t b = 0; b < bands; ++b) {
    r.region_offset.push_back(r.region_slots);
    if (b + 1 < bands) r.region_slots += r.inside_begin[b + 1] - r.deferred_begin[b];
    r.max_inside_slots = std::max(r.max_inside_slots, r.crossing_begin[b] - r.band_begin[b]);
  }

  // The coupling triangles, their edges as scratch indices.
  const auto add_triangle = [&](std::size_t t, std::size_t first, std::size_t end) {
    for (int k = 0; k < 3; ++k) {
      const std::size_t slot = slot_of[c.springs[3 * t + k]];
      if (slot < first || slot >= end) throw std::logic_error("a coupling triangle's edge outside its pass");
      r.triangle_edges.push_back(static_cast<std::uint32_t>(slot - first));
      r.coupling.push_back(c.coupling[3 * t + k]);
    }
  };
  for (std::size_t b = 0; b < bands; ++b) {
    const std::size_t t0 = c.empty() ? 0 : bs.triangle_begin[b], t1 = c.empty() ? 0 : bs.triangle_begin[b + 1];
    r.triangle_begin.push_back(r.coupling.size() / 3);
    for (std::size_t t = t0; t < t1; ++t) {
      if (crosses[t] == 0) add_triangle(t, r.band_begin[b], r.crossing_begin[b]);
    }
    r.triangle_crossing.push_back(r.coupling.size() / 3);
    const std::size_t region_end = b + 1 < bands ? r.inside_begin[b + 1] : r.deferred_begin[b];
    for (std::size_t t = t0; t < t1; ++t) {
      if (crosses[t] != 0) add_triangle(t, r.deferred_begin[b], region_end);
    }
  }
  r.triangle_begin.push_back(r.coupling.size() / 3);

  // The scatter rows of inside(b) (A(b), force scratch indexed from
  // band_begin[b]) and crossing(b) (the region, from region_offset[b]).
  r.row_begin.push_back(0);
  for (std::size_t b = 0; b < bands; ++b) {
    add_scatter_rows(r, r.inside_begin[b], r.deferred_begin[b], 2 * (r.inside_begin[b] - r.band_begin[b]),
                     2 * r.max_inside_slots);
    const std::size_t region_end = b + 1 < bands ? r.inside_begin[b + 1] : r.deferred_begin[b];
    add_scatter_rows(r, r.deferred_begin[b], region_end, 2 * r.region_offset[b], 2 * r.region_slots);
  }
  return r;
}

void gather_indexed_slots(const IndexedSprings& springs, std::span<const std::uint8_t> per_spring,
                          std::vector<std::uint8_t>& per_slot) {
  per_slot.resize(springs.slots());
  for (std::size_t k = 0; k < springs.slots(); ++k) per_slot[k] = per_spring[springs.spring_of_slot[k]] != 0 ? 1 : 0;
}

namespace {

/// Springs measured together: their per-spring stages (measure, rupture,
/// energy) run over this many slots at a time, in L1.
constexpr std::size_t kChunk = 512;

using simd::load2;
using simd::store2;
using simd::v2;
using simd::v8;
using v4 = simd::v4;

struct PassArgs {
  const IndexedSprings* springs;
  const Vec2* u;
  Vec2* f;
  IndexedRupture* rupture;
  std::size_t index;  ///< band or boundary
  IndexedScratch* local;
  IndexedScratch* regions;
};

/// u_j - u_i of four springs, interleaved: x0 y0 x1 y1 x2 y2 x3 y3.
[[gnu::always_inline]] inline v8 end_differences(const double* u, const NodeId* ni, const NodeId* nj) {
  const auto at = [&](int k) __attribute__((always_inline)) {
    return load2(u + 2 * static_cast<std::size_t>(nj[k])) - load2(u + 2 * static_cast<std::size_t>(ni[k]));
  };
  const v4 ab = __builtin_shufflevector(at(0), at(1), 0, 1, 2, 3);
  const v4 cd = __builtin_shufflevector(at(2), at(3), 0, 1, 2, 3);
  return __builtin_shufflevector(ab, cd, 0, 1, 2, 3, 4, 5, 6, 7);
}

/// The intact laws of eight slots from `slot` on: two vectors of four, each
/// value in both lanes of its spring's x and y (`pairs`), or one of eight.
template <template <class> class Law>
[[gnu::always_inline]] inline Law<v8> laws_at(const LawFieldPointers& P, std::size_t slot) {
  return Law<v8>::template load<false>(
      P, [slot](const double* field) __attribute__((always_inline)) { return simd::load(field + slot); });
}
template <template <class> class Law>
[[gnu::always_inline]] inline Law<v8> paired_laws_at(const LawFieldPointers& P, std::size_t slot) {
  return Law<v8>::template load<false>(
      P, [slot](const double* field) __attribute__((always_inline)) { return simd::pairs(simd::load4(field + slot)); });
}

/// Elongation h, axial force (the intact law's, K h) and (finite
/// kinematics) unit direction of slots [s0, s1), into h[k], ax[k], dir[2k],
/// dir[2k + 1] for k = slot - s0. Eight springs at a time on the
/// interleaved x, y (simd.hpp), as the run pass does, with the same
/// operations per spring as the scalar rest.
template <template <class> class Law, Kinematics kKinematics>
[[gnu::always_inline]] inline void measure(const IndexedSprings& S, const double* __restrict u, std::size_t s0,
                                           std::size_t s1, double* __restrict h, double* __restrict ax,
                                           double* __restrict dir) {
  const NodeId* __restrict ni = S.node_i.data() + s0;
  const NodeId* __restrict nj = S.node_j.data() + s0;
  const double* __restrict R = S.rest.data() + 2 * s0;
  const LawFieldPointers P = pointers_of(S);
  const double* __restrict L = kKinematics == Kinematics::finite ? S.rest_length.data() + s0 : nullptr;
  const auto n = static_cast<std::ptrdiff_t>(s1 - s0);
  std::ptrdiff_t k = 0;
  for (; k + 8 <= n; k += 8) {
    const v8 du_a = end_differences(u, ni + k, nj + k), du_b = end_differences(u, ni + k + 4, nj + k + 4);
    const v8 Ra = simd::load(R + 2 * k), Rb = simd::load(R + 2 * k + 8);
    if constexpr (kKinematics == Kinematics::small) {
      const v8 ha = simd::pair_sums(Ra * du_a), hb = simd::pair_sums(Rb * du_b);  // n0 . du
      const Law<v8> law_a = paired_laws_at<Law>(P, s0 + k), law_b = paired_laws_at<Law>(P, s0 + k + 4);
      simd::store(h + k, simd::evens(ha, hb));
      simd::store(ax + k, simd::evens(law_a.force(ha), law_b.force(hb)));
    } else {
      const v8 da = Ra + du_a, db = Rb + du_b;  // L n0 + du
      const v8 len = simd::sqrt(simd::evens(simd::pair_sums(da * da), simd::pair_sums(db * db)));
      const v8 inv = 1.0 / len;
      const v8 H = len - simd::load(L + k);
      simd::store(h + k, H);
      simd::store(ax + k, laws_at<Law>(P, s0 + k).force(H));
      simd::store(dir + 2 * k, simd::low_pairs(inv) * da);
      simd::store(dir + 2 * k + 8, simd::high_pairs(inv) * db);
    }
  }
  for (; k < n; ++k) {
    const std::size_t i = 2 * static_cast<std::size_t>(ni[k]), j = 2 * static_cast<std::size_t>(nj[k]);
    const double dux = u[j] - u[i], duy = u[j + 1] - u[i + 1];
    if constexpr (kKinematics == Kinematics::small) {
      const double H = R[2 * k] * dux + R[2 * k + 1] * duy;
      h[k] = H;
      ax[k] = law_at<Law<double>, false>(P, s0 + k).force(H);
    } else {
      const double dx = R[2 * k] + dux, dy = R[2 * k + 1] + duy;
      const double len = std::sqrt(dx * dx + dy * dy);
      const double inv = 1.0 / len;
      const double H = len - L[k];
      h[k] = H;
      ax[k] = law_at<Law<double>, false>(P, s0 + k).force(H);
      dir[2 * k] = inv * dx;
      dir[2 * k + 1] = inv * dy;
    }
  }
}

/// The elongation of slot `slot` for the end displacements du (rare: breaks).
template <Kinematics kKinematics>
double elongation(const IndexedSprings& S, std::size_t slot, Vec2 du) {
  const double rx = S.rest[2 * slot], ry = S.rest[2 * slot + 1];
  if constexpr (kKinematics == Kinematics::small) {
    return rx * du.x + ry * du.y;
  } else {
    const double dx = rx + du.x, dy = ry + du.y;
    return std::sqrt(dx * dx + dy * dy) - S.rest_length[slot];
  }
}

/// Slot `slot`'s elongation one step back (undoing the drift), or now before any step.
template <Kinematics kKinematics>
double elongation_before(const IndexedSprings& S, std::size_t slot, const Vec2* u, const IndexedRupture& R, double h) {
  if (R.drift_velocity.empty()) return h;
  return elongation<kKinematics>(
      S, slot, end_difference_before_drift(u, R.drift_velocity, R.dt, S.node_i[slot], S.node_j[slot]));
}

/// damage_stage's sums, in slot order: the springs' energy (1/2) N h and
/// the damaged ones' dissipation (1/2) K h0 h (a0^2 - a^2).
template <Kinematics kKinematics, bool kEnergy>
[[gnu::noinline]] double damage_sums(const IndexedSprings& S, const Vec2* u, IndexedRupture& R, std::size_t s0,
                                     std::size_t s1, const double* __restrict h, const double* __restrict ax) {
  IndexedDamage& D = *R.damage;
  double energy = 0.0, dissipation = 0.0;
  if constexpr (kEnergy)
    for (std::size_t k = 0; k < s1 - s0; ++k) energy += 0.5 * ax[k] * h[k];
  if (!R.drift_velocity.empty()) {
    const double* scale = D.scale.data();
    for (std::size_t k = 0; k < s1 - s0; ++k) {
      const std::size_t slot = s0 + k;
      if (scale[slot] == 1.0) {  // nor was it in the last step
        D.changed[slot] = 0;
        continue;
      }
      const double h0 = elongation_before<kKinematics>(S, slot, u, R, h[k]);
      const double a0 = tension_factor(h0, D.scale_before[slot]), a = D.factor[slot];
      // For its triangles (damaged_coupling_stage).
      D.h0[slot] = h0;
      D.changed[slot] = a0 != a ? 1 : 0;
      // An unchanged law dissipates nothing: the term would add a zero.
      if (a0 != a) dissipation += 0.5 * S.stiffness_normal[slot] * h0 * h[k] * (a0 * a0 - a * a);
    }
  }
  D.dissipation += dissipation;
  return energy;
}

/// Breaks slot `slot` with elongation h and tension K h (as spring_forces.cpp does).
template <template <class> class Law, Kinematics kKinematics>
[[gnu::noinline]] void record_break(const IndexedSprings& S, std::size_t slot, double h, double tension, const Vec2* u,
                                    IndexedRupture& R, std::vector<SpringBreak>& breaks) {
  const Law<double> law = law_at<Law<double>, true>(pointers_of(S), slot);
  double energy = 0.0;
  if (R.drift_velocity.empty()) {
    energy = law.energy(h);
  } else {
    const Vec2 du_before = end_difference_before_drift(u, R.drift_velocity, R.dt, S.node_i[slot], S.node_j[slot]);
    energy = law.released_energy(elongation<kKinematics>(S, slot, du_before), h);
  }
  R.broken_slot[slot] = 1;
  R.broken_spring[S.spring_of_slot[slot]] = 1;
  breaks.push_back({0.0, S.spring_of_slot[slot], tension, energy});
}

/// Rupture of slots [s0, s1) after measure: new breaks (the law's
/// criterion: the paper's, tension K h reaching the capacity), then the
/// broken springs' law (re-contact: K h in compression, 0 in tension).
template <template <class> class Law, Kinematics kKinematics>
[[gnu::always_inline]] inline void rupture_stage(const IndexedSprings& S, const Vec2* u, IndexedRupture& R,
                                                 std::vector<SpringBreak>& breaks, std::size_t s0, std::size_t s1,
                                                 const double* __restrict h, double* __restrict ax) {
  const LawFieldPointers P = pointers_of(S);
  const auto n = static_cast<std::ptrdiff_t>(s1 - s0);
  int breaking = 0, broken = 0;
  {
    const std::uint8_t* __restrict b = R.broken_slot.data() + s0;
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const auto slot = s0 + static_cast<std::size_t>(k);
      breaking |= static_cast<int>(b[k] == 0) & static_cast<int>(law_at<Law<double>, true>(P, slot).breaks(h[k]));
      broken |= b[k];
    }
  }
  if (breaking != 0) {
    // Rare: in slot order, so the records do not depend on the ISA.
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const auto slot = s0 + static_cast<std::size_t>(k);
      if (R.broken_slot[slot] == 0 && law_at<Law<double>, true>(P, slot).breaks(h[k]))
        record_break<Law, kKinematics>(S, slot, h[k], ax[k], u, R, breaks);
    }
  }
  if ((breaking | broken) != 0) {
    const std::uint8_t* __restrict b = R.broken_slot.data() + s0;
    for (std::ptrdiff_t k = 0; k < n; ++k)
      ax[k] = law_at<Law<double>, false>(P, s0 + static_cast<std::size_t>(k)).force(h[k], static_cast<double>(b[k]));
  }
}

/// Energy of slots [s0, s1): the law's, a broken spring's across rupture.
template <template <class> class Law, bool kRupture>
[[gnu::always_inline]] inline double spring_energy(const IndexedSprings& S, const IndexedRupture* R, std::size_t s0,
                                                   std::size_t s1, const double* __restrict h) {
  const LawFieldPointers P = pointers_of(S);
  double energy = 0.0;
  for (std::size_t k = 0; k < s1 - s0; ++k) {
    const Law<double> law = law_at<Law<double>, false>(P, s0 + k);
    if constexpr (kRupture) {
      energy += law.energy(h[k], static_cast<double>(R->broken_slot[s0 + k]));
    } else {
      energy += law.energy(h[k]);
    }
  }
  return energy;
}

// Gathers and adds by index: kept scalar (the same operations either way;
// the vector versions would emulate the gathers, and the adds to the
// triangles' shared edges cannot be vectorised).
// Clang has no optimize attribute (under -Werror the fuzz build, clang's
// only one, fails on it): its loops vectorise without reordering a sum, as
// GCC's do, and -ffp-contract=off is on for the whole library.
#if defined(__clang__)
#define LATDEM_SCALAR_LOOPS [[gnu::noinline]]
#else
#define LATDEM_SCALAR_LOOPS [[gnu::noinline, gnu::optimize("no-tree-vectorize", "fp-contract=off")]]
#endif

/// The couplings of triangles [t0, t1) (edges as indices into h, ax and
/// broken): N_k += M_kl h_l + M_km h_m for each edge k of an intact
/// triangle, in triangle order; their energy when kEnergy.
template <bool kRupture, bool kEnergy>
LATDEM_SCALAR_LOOPS double coupling_stage(const IndexedSprings& S, std::size_t t0, std::size_t t1,
                                          const std::uint8_t* broken, const double* __restrict h,
                                          double* __restrict ax) {
  const std::uint32_t* __restrict edges = S.triangle_edges.data();
  const double* __restrict m = S.coupling.data();
  double energy = 0.0;
  for (std::size_t t = t0; t < t1; ++t) {
    const std::uint32_t e0 = edges[3 * t], e1 = edges[3 * t + 1], e2 = edges[3 * t + 2];
    if constexpr (kRupture) {
      if ((broken[e0] | broken[e1] | broken[e2]) != 0) continue;
    }
    const double h0 = h[e0], h1 = h[e1], h2 = h[e2];
    const double m01 = m[3 * t], m12 = m[3 * t + 1], m20 = m[3 * t + 2];
    ax[e0] += m01 * h1 + m20 * h2;
    ax[e1] += m01 * h0 + m12 * h2;
    ax[e2] += m12 * h1 + m20 * h0;
    if constexpr (kEnergy) energy += m01 * h0 * h1 + m12 * h1 * h2 + m20 * h2 * h0;
  }
  return energy;
}

/// Softening triangle springs: the couplings of triangles [t0, t1) (edges
/// as indices into h, slot = base + index) in the edges' scaled
/// elongations g = a h: each edge's sum C_k of M_kl g_l + M_km g_m over its
/// triangles (its axial force gets a_k C_k once complete, finish_damaged),
/// and what a damaged triangle's change of law dissipates; their energy
/// when kEnergy.
template <Kinematics kKinematics, bool kEnergy>
LATDEM_SCALAR_LOOPS double damaged_coupling_stage(const IndexedSprings& S, const Vec2* u, IndexedRupture& R,
                                                  std::size_t t0, std::size_t t1, std::size_t base,
                                                  const double* __restrict h) {
  IndexedDamage& D = *R.damage;
  const std::uint32_t* __restrict edges = S.triangle_edges.data();
  const double* __restrict m = S.coupling.data();
  // Distinct arrays: the sums' loads need not wait for the stores before them.
  const double* __restrict before = D.scale_before.data() + base;
  const double* __restrict scale = D.scale.data() + base;
  const double* __restrict factor = D.factor.data() + base;
  const double* __restrict scaled = D.g.data() + base;
  const double* __restrict earlier = D.h0.data() + base;
  const std::uint8_t* __restrict changed = D.changed.data() + base;
  double* __restrict coupling = D.coupling.data() + base;
  const bool stepped = !R.drift_velocity.empty();
  double energy = 0.0, dissipation = 0.0;
  for (std::size_t t = t0; t < t1; ++t) {
    const std::uint32_t e[3] = {edges[3 * t], edges[3 * t + 1], edges[3 * t + 2]};
    const double g[3] = {scaled[e[0]], scaled[e[1]], scaled[e[2]]};
    const double m01 = m[3 * t], m12 = m[3 * t + 1], m20 = m[3 * t + 2];
    const double sum[3] = {m01 * g[1] + m20 * g[2], m01 * g[0] + m12 * g[2], m12 * g[1] + m20 * g[0]};
    for (int k = 0; k < 3; ++k) coupling[e[k]] += sum[k];
    if constexpr (kEnergy) energy += m01 * g[0] * g[1] + m12 * g[1] * g[2] + m20 * g[2] * g[0];
    // An edge's law changed since the last step (its tension factor then
    // and now differ; the measure found which): the change dissipates.
    // Where none did, the pairs below would add zeros: most damaged
    // triangles, most steps (the springs that unloaded).
    if (stepped && (changed[e[0]] | changed[e[1]] | changed[e[2]]) != 0) [[unlikely]] {
      const double a[3] = {factor[e[0]], factor[e[1]], factor[e[2]]};
      // The damaged edges' h0 from the measure; an intact edge's factor is 1 either way.
      double h0[3], b[3];
      for (int k = 0; k < 3; ++k) {
        h0[k] = scale[e[k]] != 1.0 ? earlier[e[k]] : elongation_before<kKinematics>(S, base + e[k], u, R, h[e[k]]);
        b[k] = tension_factor(h0[k], before[e[k]]);
      }
      const auto pair = [&](int k, int l, double M) {
        return M * (h0[k] * h[e[l]] + h0[l] * h[e[k]]) * (b[k] * b[l] - a[k] * a[l]);
      };
      dissipation += 0.5 * (pair(0, 1, m01) + pair(1, 2, m12) + pair(2, 0, m20));
    }
  }
  D.dissipation += dissipation;
  return energy;
}

/// Softening triangle springs, slots [s0, s1) complete (every triangle of
/// theirs added): N = (a^2)(K h) + a C.
[[gnu::always_inline]] inline void finish_damaged(const IndexedRupture& R, std::size_t s0, std::size_t s1,
                                                  double* __restrict ax) {
  const double* __restrict factor = R.damage->factor.data() + s0;
  const double* __restrict coupling = R.damage->coupling.data() + s0;
  for (std::size_t k = 0; k < s1 - s0; ++k) ax[k] += factor[k] * coupling[k];
}

/// The forces N e of slots [s0, s1) and their negatives: force[4k ..] =
/// (N ex, N ey, -(N ex), -(N ey)).
template <Kinematics kKinematics>
[[gnu::always_inline]] inline void forces(const IndexedSprings& S, std::size_t s0, std::size_t s1,
                                          const double* __restrict ax, const double* __restrict dir,
                                          double* __restrict force) {
  const auto n = static_cast<std::ptrdiff_t>(s1 - s0);
  const double* __restrict e = kKinematics == Kinematics::small ? S.rest.data() + 2 * s0 : dir;
  std::ptrdiff_t k = 0;
  for (; k + 4 <= n; k += 4) {
    // Four slots: x0 y0 x1 y1 x2 y2 x3 y3 times N, then each with its negative.
    const v8 F = simd::pairs(simd::load4(ax + k)) * simd::load(e + 2 * k), minus = -F;
    simd::store(force + 4 * k, __builtin_shufflevector(F, minus, 0, 1, 8, 9, 2, 3, 10, 11));
    simd::store(force + 4 * k + 8, __builtin_shufflevector(F, minus, 4, 5, 12, 13, 6, 7, 14, 15));
  }
  for (; k < n; ++k) {
    const double Fx = ax[k] * e[2 * k], Fy = ax[k] * e[2 * k + 1];
    force[4 * k] = Fx;
    force[4 * k + 1] = Fy;
    force[4 * k + 2] = -Fx;
    force[4 * k + 3] = -Fy;
  }
}

/// The forces to the nodes by the rows of pass `pass`
/// (IndexedSprings::scatter_node): per row, f_n plus its entries in order.
/// (Spring by spring instead, f_i += F and f_j += -F, gives the same sums
/// but was measured 2.4 times slower: each node's change of i mispredicts,
/// and with f_i in memory every add waits for the previous store.)
[[gnu::always_inline]] inline void scatter(const IndexedSprings& S, std::size_t pass, const double* __restrict force,
                                           double* __restrict f) {
  const NodeId* __restrict node = S.scatter_node.data();
  const std::uint32_t* __restrict entry = S.scatter_entry.data();
  for (std::size_t row = S.row_begin[pass]; row < S.row_begin[pass + 1]; ++row) {
    const std::uint32_t* e = entry + kScatterWidth * row;
    double* at = f + 2 * static_cast<std::size_t>(node[row]);
    v2 sum = load2(at);
    for (std::size_t w = 0; w < kScatterWidth; ++w) sum += load2(force + 2 * static_cast<std::size_t>(e[w]));
    store2(at, sum);
  }
}

/// Softening triangle springs, slots [s0, s1) after measure: h and a zero
/// coupling sum for the damage update, the factor a, the scaled axial
/// force (a^2)(K h), the energy, and what a damaged spring's change of law
/// dissipates.
template <Kinematics kKinematics, bool kEnergy>
[[gnu::always_inline]] inline double damage_stage(const IndexedSprings& S, const Vec2* u, IndexedRupture& R,
                                                  std::size_t s0, std::size_t s1, const double* __restrict h,
                                                  double* __restrict ax) {
  IndexedDamage& D = *R.damage;
  const auto n = static_cast<std::ptrdiff_t>(s1 - s0);
  {
    // One spring per iteration, no sum: vectorises.
    const double* __restrict scale = D.scale.data() + s0;
    double* __restrict h_out = D.h.data() + s0;
    double* __restrict coupling = D.coupling.data() + s0;
    double* __restrict factor = D.factor.data() + s0;
    double* __restrict g = D.g.data() + s0;
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const double a = h[k] > 0.0 ? scale[k] : 1.0;
      h_out[k] = h[k];
      coupling[k] = 0.0;
      factor[k] = a;
      g[k] = a * h[k];
      ax[k] = (a * a) * ax[k];
    }
  }
  return damage_sums<kKinematics, kEnergy>(S, u, R, s0, s1, h, ax);
}

/// Measure, rupture and energy of slots [s0, s1) into scratch (h, ax, dir at s0).
template <template <class> class Law, Kinematics kKinematics, bool kRupture, bool kEnergy, bool kDamage>
[[gnu::always_inline]] inline double measure_range(const PassArgs& a, std::vector<SpringBreak>* breaks, std::size_t s0,
                                                   std::size_t s1, double* h, double* ax, double* dir) {
  const IndexedSprings& S = *a.springs;
  const double* u = &a.u->x;
  double energy = 0.0;
  for (std::size_t c0 = s0; c0 < s1; c0 += kChunk) {
    const std::size_t c1 = std::min(c0 + kChunk, s1), o = c0 - s0;
    measure<Law, kKinematics>(S, u, c0, c1, h + o, ax + o, dir + 2 * o);
    if constexpr (kDamage) {
      energy += damage_stage<kKinematics, kEnergy>(S, a.u, *a.rupture, c0, c1, h + o, ax + o);
    } else {
      if constexpr (kRupture) rupture_stage<Law, kKinematics>(S, a.u, *a.rupture, *breaks, c0, c1, h + o, ax + o);
      if constexpr (kEnergy) energy += spring_energy<Law, kRupture>(S, a.rupture, c0, c1, h + o);
    }
  }
  return energy;
}

/// Copies n slots of the scratch `from` (from index from0) to `to` (at to0).
inline void copy_slots(const IndexedScratch& from, std::size_t from0, IndexedScratch& to, std::size_t to0,
                       std::size_t n, bool directions) {
  std::copy_n(from.h.data() + from0, n, to.h.data() + to0);
  std::copy_n(from.axial.data() + from0, n, to.axial.data() + to0);
  if (directions) std::copy_n(from.dir.data() + 2 * from0, 2 * n, to.dir.data() + 2 * to0);
}

template <template <class> class Law, Kinematics kKinematics, bool kRupture, bool kEnergy, bool kDamage = false>
[[gnu::always_inline]] inline double inside_pass(const PassArgs& a) {
  const IndexedSprings& S = *a.springs;
  const std::size_t b = a.index;
  const std::size_t s0 = S.band_begin[b], s1 = S.crossing_begin[b];
  IndexedScratch& L = *a.local;
  double *h = L.h.data(), *ax = L.axial.data(), *dir = L.dir.data();
  std::vector<SpringBreak>* breaks = kRupture ? a.rupture->breaks : nullptr;
  double energy = measure_range<Law, kKinematics, kRupture, kEnergy, kDamage>(a, breaks, s0, s1, h, ax, dir);
  if (kDamage && !S.triangle_edges.empty()) {
    energy += damaged_coupling_stage<kKinematics, kEnergy>(S, a.u, *a.rupture, S.triangle_begin[b],
                                                           S.triangle_crossing[b], s0, h);
  } else if (!S.triangle_edges.empty()) {
    energy += coupling_stage<kRupture, kEnergy>(S, S.triangle_begin[b], S.triangle_crossing[b],
                                                kRupture ? a.rupture->broken_slot.data() + s0 : nullptr, h, ax);
  }
  // The springs no crossing triangle touches are complete: their forces to
  // the band's nodes.
  const std::size_t a0 = S.inside_begin[b] - s0, a1 = S.deferred_begin[b] - s0;
  if constexpr (kDamage) finish_damaged(*a.rupture, s0 + a0, s0 + a1, ax + a0);
  forces<kKinematics>(S, s0 + a0, s0 + a1, ax + a0, dir + 2 * a0, L.force.data() + 4 * a0);
  scatter(S, 2 * b, L.force.data(), &a.f->x);
  // The others wait in their boundary's region.
  const bool directions = kKinematics == Kinematics::finite;
  if (b > 0) {
    copy_slots(L, 0, *a.regions, S.region_offset[b - 1] + (s0 - S.deferred_begin[b - 1]), a0, directions);
  }
  copy_slots(L, a1, *a.regions, S.region_offset[b], s1 - s0 - a1, directions);
  return energy;
}

template <template <class> class Law, Kinematics kKinematics, bool kRupture, bool kEnergy, bool kDamage = false>
[[gnu::always_inline]] inline double crossing_pass(const PassArgs& a) {
  const IndexedSprings& S = *a.springs;
  const std::size_t b = a.index;
  const std::size_t r0 = S.deferred_begin[b], r1 = S.inside_begin[b + 1];
  IndexedScratch& R = *a.regions;
  const std::size_t base = S.region_offset[b];
  double *h = R.h.data() + base, *ax = R.axial.data() + base, *dir = R.dir.data() + 2 * base;
  std::vector<SpringBreak>* breaks = kRupture ? a.rupture->breaks : nullptr;
  const std::size_t c0 = S.crossing_begin[b] - r0, c1 = S.band_begin[b + 1] - r0;
  double energy = measure_range<Law, kKinematics, kRupture, kEnergy, kDamage>(a, breaks, r0 + c0, r0 + c1, h + c0,
                                                                              ax + c0, dir + 2 * c0);
  if (kDamage && !S.triangle_edges.empty()) {
    energy += damaged_coupling_stage<kKinematics, kEnergy>(S, a.u, *a.rupture, S.triangle_crossing[b],
                                                           S.triangle_begin[b + 1], r0, h);
  } else if (!S.triangle_edges.empty()) {
    energy += coupling_stage<kRupture, kEnergy>(S, S.triangle_crossing[b], S.triangle_begin[b + 1],
                                                kRupture ? a.rupture->broken_slot.data() + r0 : nullptr, h, ax);
  }
  if constexpr (kDamage) finish_damaged(*a.rupture, r0, r1, ax);
  forces<kKinematics>(S, r0, r1, ax, dir, R.force.data() + 4 * base);
  scatter(S, 2 * b + 1, R.force.data(), &a.f->x);
  return energy;
}

// One entry point per law and variant, each compiled in the vector versions,
// and their table, indexed by [law][crossing][finite][rupture][energy]
// (CentralLaw's order is LATDEM_CENTRAL_LAWS').
using Pass = double (*)(const PassArgs&);
using PassTable = Pass[2][2][2][2];
#define LATDEM_INDEXED_PASS(NAME, PASS, LAW, KIN, RUPTURE, ENERGY) \
  LATDEM_VECTOR_VERSIONS double NAME(const PassArgs& a) {          \
    return PASS<LAW, KIN, RUPTURE, ENERGY>(a);                     \
  }
#define LATDEM_INDEXED_PASSES(LAW, NAME)                                                                         \
  LATDEM_INDEXED_PASS(NAME##_inside_small, inside_pass, LAW, Kinematics::small, false, false)                    \
  LATDEM_INDEXED_PASS(NAME##_inside_small_energy, inside_pass, LAW, Kinematics::small, false, true)              \
  LATDEM_INDEXED_PASS(NAME##_inside_small_rupture, inside_pass, LAW, Kinematics::small, true, false)             \
  LATDEM_INDEXED_PASS(NAME##_inside_small_rupture_energy, inside_pass, LAW, Kinematics::small, true, true)       \
  LATDEM_INDEXED_PASS(NAME##_inside_finite, inside_pass, LAW, Kinematics::finite, false, false)                  \
  LATDEM_INDEXED_PASS(NAME##_inside_finite_energy, inside_pass, LAW, Kinematics::finite, false, true)            \
  LATDEM_INDEXED_PASS(NAME##_inside_finite_rupture, inside_pass, LAW, Kinematics::finite, true, false)           \
  LATDEM_INDEXED_PASS(NAME##_inside_finite_rupture_energy, inside_pass, LAW, Kinematics::finite, true, true)     \
  LATDEM_INDEXED_PASS(NAME##_crossing_small, crossing_pass, LAW, Kinematics::small, false, false)                \
  LATDEM_INDEXED_PASS(NAME##_crossing_small_energy, crossing_pass, LAW, Kinematics::small, false, true)          \
  LATDEM_INDEXED_PASS(NAME##_crossing_small_rupture, crossing_pass, LAW, Kinematics::small, true, false)         \
  LATDEM_INDEXED_PASS(NAME##_crossing_small_rupture_energy, crossing_pass, LAW, Kinematics::small, true, true)   \
  LATDEM_INDEXED_PASS(NAME##_crossing_finite, crossing_pass, LAW, Kinematics::finite, false, false)              \
  LATDEM_INDEXED_PASS(NAME##_crossing_finite_energy, crossing_pass, LAW, Kinematics::finite, false, true)        \
  LATDEM_INDEXED_PASS(NAME##_crossing_finite_rupture, crossing_pass, LAW, Kinematics::finite, true, false)       \
  LATDEM_INDEXED_PASS(NAME##_crossing_finite_rupture_energy, crossing_pass, LAW, Kinematics::finite, true, true) \
  constexpr PassTable NAME##_passes = {{{{NAME##_inside_small, NAME##_inside_small_energy},                      \
                                         {NAME##_inside_small_rupture, NAME##_inside_small_rupture_energy}},     \
                                        {{NAME##_inside_finite, NAME##_inside_finite_energy},                    \
                                         {NAME##_inside_finite_rupture, NAME##_inside_finite_rupture_energy}}},  \
                                       {{{NAME##_crossing_small, NAME##_crossing_small_energy},                  \
                                         {NAME##_crossing_small_rupture, NAME##_crossing_small_rupture_energy}}, \
                                        {{NAME##_crossing_finite, NAME##_crossing_finite_energy},                \
                                         {NAME##_crossing_finite_rupture, NAME##_crossing_finite_rupture_energy}}}};
LATDEM_CENTRAL_LAWS(LATDEM_INDEXED_PASSES)
#define LATDEM_INDEXED_PASS_TABLE(LAW, NAME) &NAME##_passes,
constexpr const PassTable* kPasses[] = {LATDEM_CENTRAL_LAWS(LATDEM_INDEXED_PASS_TABLE)};
#undef LATDEM_INDEXED_PASS_TABLE
// Softening triangle springs (the paper's linear spring, scaled by its
// damage), by [crossing][finite][energy].
#define LATDEM_DAMAGE_PASS(NAME, PASS, KIN, ENERGY)                \
  LATDEM_VECTOR_VERSIONS double NAME(const PassArgs& a) {          \
    return PASS<BrittleLinearSpring, KIN, false, ENERGY, true>(a); \
  }
LATDEM_DAMAGE_PASS(damaged_inside_small, inside_pass, Kinematics::small, false)
LATDEM_DAMAGE_PASS(damaged_inside_small_energy, inside_pass, Kinematics::small, true)
LATDEM_DAMAGE_PASS(damaged_inside_finite, inside_pass, Kinematics::finite, false)
LATDEM_DAMAGE_PASS(damaged_inside_finite_energy, inside_pass, Kinematics::finite, true)
LATDEM_DAMAGE_PASS(damaged_crossing_small, crossing_pass, Kinematics::small, false)
LATDEM_DAMAGE_PASS(damaged_crossing_small_energy, crossing_pass, Kinematics::small, true)
LATDEM_DAMAGE_PASS(damaged_crossing_finite, crossing_pass, Kinematics::finite, false)
LATDEM_DAMAGE_PASS(damaged_crossing_finite_energy, crossing_pass, Kinematics::finite, true)
#undef LATDEM_DAMAGE_PASS
constexpr Pass kDamagePasses[2][2][2] = {
    {{damaged_inside_small, damaged_inside_small_energy}, {damaged_inside_finite, damaged_inside_finite_energy}},
    {{damaged_crossing_small, damaged_crossing_small_energy},
     {damaged_crossing_finite, damaged_crossing_finite_energy}}};
#undef LATDEM_INDEXED_PASSES
#undef LATDEM_INDEXED_PASS

double dispatch(bool crossing, const IndexedSprings& S, std::span<const Vec2> u, std::span<Vec2> f,
                IndexedRupture* rupture, std::size_t index, IndexedScratch* local, IndexedScratch& regions,
                bool want_energy) {
  if (index >= S.bands() || (crossing && index + 1 >= S.bands()))
    throw std::invalid_argument("no such band or boundary of the indexed springs");
  const auto fits = [](const IndexedScratch& s, std::size_t slots) {
    return s.h.size() >= slots && s.force.size() >= 4 * slots + 4 && s.force[4 * slots] == 0.0 &&
           std::signbit(s.force[4 * slots]) && std::signbit(s.force[4 * slots + 1]);
  };
  if (!fits(regions, S.region_slots) || (local != nullptr && !fits(*local, S.max_inside_slots)))
    throw std::invalid_argument("indexed springs: scratch too small (IndexedScratch::reserve)");
  if (rupture != nullptr && (rupture->broken_slot.size() != S.slots() || S.capacity.size() != S.slots()))
    throw std::invalid_argument("rupture state does not fit the indexed springs");
  const PassArgs a{&S, u.data(), f.data(), rupture, index, local, &regions};
  if (rupture != nullptr && rupture->damage != nullptr) {
    const IndexedDamage& d = *rupture->damage;
    if (d.scale.size() != S.slots() || d.scale_before.size() != S.slots() || d.h.size() != S.slots() ||
        d.coupling.size() != S.slots() || d.factor.size() != S.slots() || d.g.size() != S.slots() ||
        S.central_law != CentralLaw::brittle_linear)
      throw std::invalid_argument("the damage state does not fit the indexed springs");
    return kDamagePasses[crossing ? 1 : 0][S.kinematics == Kinematics::finite ? 1 : 0][want_energy ? 1 : 0](a);
  }
  const PassTable& passes = *kPasses[static_cast<int>(S.central_law)];
  return passes[crossing ? 1 : 0][S.kinematics == Kinematics::finite ? 1 : 0][rupture != nullptr ? 1 : 0]
               [want_energy ? 1 : 0](a);
}

}  // namespace

void indexed_elongations_before(const IndexedSprings& S, std::span<const Vec2> u, IndexedRupture& R, std::size_t k0,
                                std::size_t k1, const double* h) {
  IndexedDamage& D = *R.damage;
  for (std::size_t k = k0; k < k1; ++k) {
    if (D.scale[k] == 1.0) {
      D.changed[k] = 0;
      continue;
    }
    D.h0[k] = S.kinematics == Kinematics::small ? elongation_before<Kinematics::small>(S, k, u.data(), R, h[k - k0])
                                                : elongation_before<Kinematics::finite>(S, k, u.data(), R, h[k - k0]);
    D.changed[k] = tension_factor(D.h0[k], D.scale_before[k]) != D.factor[k] ? 1 : 0;
  }
}

double add_indexed_inside(const IndexedSprings& springs, std::span<const Vec2> u, std::span<Vec2> f,
                          IndexedRupture* rupture, std::size_t band, IndexedScratch& local, IndexedScratch& regions,
                          bool want_energy) {
  return dispatch(false, springs, u, f, rupture, band, &local, regions, want_energy);
}

double add_indexed_crossing(const IndexedSprings& springs, std::span<const Vec2> u, std::span<Vec2> f,
                            IndexedRupture* rupture, std::size_t boundary, IndexedScratch& regions, bool want_energy) {
  return dispatch(true, springs, u, f, rupture, boundary, nullptr, regions, want_energy);
}

}  // namespace latdem
