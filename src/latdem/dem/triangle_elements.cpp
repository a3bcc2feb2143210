#include "latdem/dem/triangle_elements.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "latdem/core/lanes.hpp"
#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"
#include "latdem/dem/edge_elongation.hpp"
#include "latdem/dem/indexed_springs.hpp"
#include "latdem/springs/central_laws.hpp"

namespace latdem {

namespace {

using simd::v2;
using simd::v8;

/// The v2 index of corner c (0 A, 1 B, 2 C) of lane l of block b in the
/// corner ring of `ring` blocks: each block's corners as the kernel stores
/// them, the even lanes' (x, y) pairs then the odd lanes', corner by corner.
std::uint32_t corner_slot(std::size_t b, std::size_t c, std::size_t l, std::size_t ring) {
  const std::size_t v = 3 * kTriangleBlock * (b % ring) + kTriangleBlock * c + (kTriangleBlock / 2) * (l % 2) + l / 2;
  if (v > UINT32_MAX) throw std::length_error("triangle elements: more than 2^32 corners");
  return static_cast<std::uint32_t>(v);
}

/// The particle two edges share.
NodeId shared_end(const SpringArrays& s, SpringId a, SpringId b) {
  const NodeId ai = s.node_i[a], aj = s.node_j[a];
  if (ai == s.node_i[b] || ai == s.node_j[b]) return ai;
  if (aj == s.node_i[b] || aj == s.node_j[b]) return aj;
  throw std::invalid_argument("triangle elements: two of a triangle's edges share no particle");
}

/// Blocks ahead of the kernel its parameters are fetched.
constexpr std::size_t kPrefetchBlocks = 12;

/// The x and y of eight particles' u, lane l from particle index[l]: each
/// particle's (x, y) pair loaded once (half the loads of one lane at a
/// time), then split into x lanes and y lanes.
[[gnu::always_inline]] inline void gather_xy(const double* u, const NodeId* index, v8& x, v8& y) {
  const auto pair = [&](int l) __attribute__((always_inline)) {
    return simd::load2(u + 2 * static_cast<std::size_t>(index[l]));
  };
  const simd::v4 p01 = __builtin_shufflevector(pair(0), pair(1), 0, 1, 2, 3);
  const simd::v4 p23 = __builtin_shufflevector(pair(2), pair(3), 0, 1, 2, 3);
  const simd::v4 p45 = __builtin_shufflevector(pair(4), pair(5), 0, 1, 2, 3);
  const simd::v4 p67 = __builtin_shufflevector(pair(6), pair(7), 0, 1, 2, 3);
  const v8 lo = __builtin_shufflevector(p01, p23, 0, 1, 2, 3, 4, 5, 6, 7);  // x0 y0 x1 y1 x2 y2 x3 y3
  const v8 hi = __builtin_shufflevector(p45, p67, 0, 1, 2, 3, 4, 5, 6, 7);
  x = __builtin_shufflevector(lo, hi, 0, 2, 4, 6, 8, 10, 12, 14);
  y = __builtin_shufflevector(lo, hi, 1, 3, 5, 7, 9, 11, 13, 15);
}

/// The (x, y) pairs of lanes 0, 2, 4, 6 then of 1, 3, 5, 7 (corner_slot's order).
[[gnu::always_inline]] inline void store_corner(double* at, v8 x, v8 y) {
  simd::store(at, __builtin_shufflevector(x, y, 0, 8, 2, 10, 4, 12, 6, 14));
  simd::store(at + kTriangleBlock, __builtin_shufflevector(x, y, 1, 9, 3, 11, 5, 13, 7, 15));
}

/// Lanes a, where m is set, else b, bit for bit.
[[gnu::always_inline]] inline v8 select(simd::m8 m, v8 a, v8 b) {
  const simd::m8 r = (simd::bits(a) & m) | (simd::bits(b) & ~m);
  v8 x;
  std::memcpy(&x, &r, sizeof x);
  return x;
}

/// What the kernel computes beside the elastic law.
enum class ElementMode { elastic, breaking, softening };

/// Spring e's capacity, N: infinite where the pass has none (only a slit breaks springs).
double capacity_of(std::span<const double> capacity, SpringId e) {
  return capacity.empty() ? std::numeric_limits<double>::infinity() : capacity[e];
}

/// Block b's edges that reached their onsets (hit, all ones per lane and
/// edge, at h): broken from now on, and their springs' breaks recorded by
/// their recording edges, in lane order. Rare: out of line, in scalars.
template <Kinematics kKinematics>
[[gnu::noinline]] void break_edges(const TriangleElements& E, ElementRupture& R, std::size_t b, const double* h,
                                   const long long* hit, const double* u) {
  const SpringArrays& s = *R.springs;
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t l = 0; l < kTriangleBlock; ++l) {
      const std::size_t lane = kTriangleBlock * k + l;
      if (hit[lane] == 0) continue;
      // The law's own test (the onset is a float just below its h_R).
      const SpringId e = E.spring[3 * kTriangleBlock * b + lane];
      const BrittleLinearSpring<double> law{s.stiffness_normal[e], capacity_of(R.capacity, e)};
      if (!law.breaks(h[lane])) continue;
      R.state->onset[3 * kTriangleBlock * b + lane] = std::numeric_limits<float>::infinity();
      R.state->broken[b] |= std::uint32_t{1} << lane;
      if ((E.recorder[b] >> lane & 1U) == 0) continue;
      // As the indexed pass records it (its record_break): K h, and what the spring held.
      double energy = law.energy(h[lane]);
      if (!R.drift_velocity.empty()) {
        const Vec2 du = end_difference_before_drift(reinterpret_cast<const Vec2*>(u), R.drift_velocity, R.dt,
                                                    s.node_i[e], s.node_j[e]);
        Vec2 direction;
        energy = law.released_energy(edge_elongation<kKinematics>(s, e, du, direction), h[lane]);
      }
      R.broken_spring[e] = 1;
      R.breaks->push_back({0.0, e, law.force(h[lane]), energy});
    }
  }
}

/// The springs of block b's edges that reached their thresholds (hit, all
/// ones per lane and edge), for the damage update. Out of line.
[[gnu::noinline]] void name_candidates(const TriangleElements& E, ElementDamage& D, std::size_t b,
                                       const long long* hit) {
  for (std::size_t lane = 0; lane < 3 * kTriangleBlock; ++lane)
    if (hit[lane] != 0) D.candidates->push_back(E.spring[3 * kTriangleBlock * b + lane]);
}

/// Eight floats as doubles (exactly).
[[gnu::always_inline]] inline v8 load_widened(const float* p) {
  using f8 = float __attribute__((vector_size(32)));
  f8 x;
  std::memcpy(&x, p, sizeof x);
  return __builtin_convertvector(x, v8);
}

/// Per lane, 1.0 where edge k (bits k * 8 on) of a block's broken mask is broken, else 0.0.
[[gnu::always_inline]] inline v8 broken_lanes(std::uint32_t mask, std::size_t k) {
  v8 b;
  for (std::size_t l = 0; l < kTriangleBlock; ++l) b[l] = static_cast<double>(mask >> (kTriangleBlock * k + l) & 1U);
  return b;
}

/// Finite kinematics: edge k's elongation |r + du| - L and its unit
/// direction, r = L d its signed rest vector (as the indexed pass measures
/// it: the same operations, so the spring's own h, and its direction signed).
[[gnu::always_inline]] inline v8 finite_elongation(v8 rx, v8 ry, v8 dux, v8 duy, v8 L, v8& ex, v8& ey) {
  const v8 dx = rx + dux, dy = ry + duy;
  const v8 len = simd::sqrt(dx * dx + dy * dy);
  const v8 inv = 1.0 / len;
  ex = inv * dx;
  ey = inv * dy;
  return len - L;
}

/// Block b's three edges' elongations h at corners (ax, ay), (bx, by),
/// (cx, cy) and the directions their forces act along, e: small
/// kinematics, h = d . (second - first) along the rest direction d (each
/// spring's own h, bit for bit); finite, h = |r + second - first| - L and
/// the current unit direction, r = L d the signed rest vector.
template <Kinematics kKinematics>
[[gnu::always_inline]] inline void edge_elongations(const TriangleElements& E, std::size_t b, v8 ax, v8 ay, v8 bx,
                                                    v8 by, v8 cx, v8 cy, v8 (&h)[3], v8 (&ex)[3], v8 (&ey)[3]) {
  const double* d = E.direction.data() + 6 * kTriangleBlock * b;
  const v8 dux[3] = {bx - ax, cx - bx, ax - cx}, duy[3] = {by - ay, cy - by, ay - cy};
  for (std::size_t k = 0; k < 3; ++k) {
    ex[k] = simd::load(d + 16 * k);
    ey[k] = simd::load(d + 16 * k + 8);
    if constexpr (kKinematics == Kinematics::small) {
      h[k] = ex[k] * dux[k] + ey[k] * duy[k];
    } else {
      const v8 L = simd::load(E.rest_length.data() + 3 * kTriangleBlock * b + kTriangleBlock * k);
      h[k] = finite_elongation(ex[k], ey[k], dux[k], duy[k], L, ex[k], ey[k]);
    }
  }
}

template <ElementMode kMode, Kinematics kKinematics>
[[gnu::always_inline]] inline double element_kernel(const TriangleElements& E, const double* __restrict u,
                                                    double* __restrict corner, std::size_t b0, std::size_t b1,
                                                    bool want_energy, ElementRupture* R, ElementDamage* D) {
  constexpr bool kRupture = kMode == ElementMode::breaking;
  constexpr bool kDamage = kMode == ElementMode::softening;
  double energy = 0.0;
  for (std::size_t b = b0; b < b1; ++b) {
    const NodeId* c = E.corner.data() + 3 * kTriangleBlock * b;
    const double* k = E.stiffness.data() + 6 * kTriangleBlock * b;
    // The parameters stream from memory at 1e6 particles: ask for them
    // kPrefetchBlocks ahead (each block's 864 bytes, 14 lines): the 1e6
    // plate's pass 19.9 ms without, 17.1, 15.5 and 15.9 ms at 6, 12 and 24.
    const std::size_t ahead = std::min(b + kPrefetchBlocks, E.blocks() - 1);
    for (std::size_t line = 0; line < 6 * kTriangleBlock; line += 8) {
      __builtin_prefetch(E.direction.data() + 6 * kTriangleBlock * ahead + line);
      __builtin_prefetch(E.stiffness.data() + 6 * kTriangleBlock * ahead + line);
    }
    __builtin_prefetch(E.corner.data() + 3 * kTriangleBlock * ahead);
    __builtin_prefetch(E.corner.data() + 3 * kTriangleBlock * ahead + 16);
    if constexpr (kRupture) {
      for (std::size_t line = 0; line < 3 * kTriangleBlock; line += 16)
        __builtin_prefetch(R->state->onset.data() + 3 * kTriangleBlock * ahead + line);
    }
    if constexpr (kDamage) {
      for (std::size_t line = 0; line < 3 * kTriangleBlock; line += 16)
        __builtin_prefetch(D->state->threshold.data() + 3 * kTriangleBlock * ahead + line);
    }
    if constexpr (kKinematics == Kinematics::finite) {
      for (std::size_t line = 0; line < 3 * kTriangleBlock; line += 8)
        __builtin_prefetch(E.rest_length.data() + 3 * kTriangleBlock * ahead + line);
    }
    v8 ax, ay, bx, by, cx, cy;
    gather_xy(u, c, ax, ay);
    gather_xy(u, c + kTriangleBlock, bx, by);
    gather_xy(u, c + 2 * kTriangleBlock, cx, cy);
    v8 elongation[3], dx[3], dy[3];
    edge_elongations<kKinematics>(E, b, ax, ay, bx, by, cx, cy, elongation, dx, dy);
    const v8 h0 = elongation[0], h1 = elongation[1], h2 = elongation[2];
    const v8 d0x = dx[0], d0y = dy[0], d1x = dx[1], d1y = dy[1], d2x = dx[2], d2y = dy[2];
    const v8 k0 = simd::load(k), k1 = simd::load(k + 8), k2 = simd::load(k + 16), m01 = simd::load(k + 24),
             m12 = simd::load(k + 32), m20 = simd::load(k + 40);
    v8 N0 = (k0 * h0 + m01 * h1) + m20 * h2;
    v8 N1 = (k1 * h1 + m01 * h0) + m12 * h2;
    v8 N2 = (k2 * h2 + m12 * h1) + m20 * h0;
    v8 e{};
    if (want_energy)
      e = 0.5 * ((k0 * h0) * h0 + (k1 * h1) * h1 + (k2 * h2) * h2) + (m01 * h0 * h1 + m12 * h1 * h2) + m20 * h2 * h0;
    if constexpr (kRupture) {
      const float* onset = R->state->onset.data() + 3 * kTriangleBlock * b;
      const simd::m8 hit0 = lanes::at_least(h0, load_widened(onset)),
                     hit1 = lanes::at_least(h1, load_widened(onset + 8)),
                     hit2 = lanes::at_least(h2, load_widened(onset + 16));
      if (simd::any(hit0 | hit1 | hit2)) [[unlikely]] {
        alignas(64) double h[3 * kTriangleBlock];
        alignas(64) long long hit[3 * kTriangleBlock];
        simd::store(h, h0);
        simd::store(h + 8, h1);
        simd::store(h + 16, h2);
        std::memcpy(hit, &hit0, sizeof hit0);
        std::memcpy(hit + 8, &hit1, sizeof hit1);
        std::memcpy(hit + 16, &hit2, sizeof hit2);
        break_edges<kKinematics>(E, *R, b, h, hit, u);
      }
      if (const std::uint32_t mask = R->state->broken[b]; mask != 0) [[unlikely]] {
        // A triangle with a broken edge: each edge its share's law across
        // rupture (RupturedSpring), no couplings; the others as above.
        const v8 g0 = broken_lanes(mask, 0), g1 = broken_lanes(mask, 1), g2 = broken_lanes(mask, 2);
        const simd::m8 cut = ~simd::zero_lanes(g0 + g1 + g2);
        N0 = select(cut, RupturedSpring<v8>{k0, g0}.force(h0), N0);
        N1 = select(cut, RupturedSpring<v8>{k1, g1}.force(h1), N1);
        N2 = select(cut, RupturedSpring<v8>{k2, g2}.force(h2), N2);
        if (want_energy) {
          const v8 cut_energy = (RupturedSpring<v8>{k0, g0}.energy(h0) + RupturedSpring<v8>{k1, g1}.energy(h1)) +
                                RupturedSpring<v8>{k2, g2}.energy(h2);
          e = select(cut, cut_energy, e);
        }
      }
    }
    if constexpr (kDamage) {
      // The triangles with a damaged edge (dm: all ones in their lanes)
      // take their edges' tension factors; each edge's part of its spring's
      // twice-released energy meets its share of the threshold (h N in an
      // intact triangle) or names the spring.
      const std::uint32_t mask = D->state->damaged[b];
      simd::m8 dm{};
      simd::m8 hit0{}, hit1{}, hit2{};
      const bool naming = D->candidates != nullptr;
      const float* threshold = D->state->threshold.data() + 3 * kTriangleBlock * b;
      const v8 t0 = load_widened(threshold), t1 = load_widened(threshold + 8), t2 = load_widened(threshold + 16);
      if (naming) {
        hit0 = lanes::at_least(h0 * N0, t0) & simd::nonnegative(h0);
        hit1 = lanes::at_least(h1 * N1, t1) & simd::nonnegative(h1);
        hit2 = lanes::at_least(h2 * N2, t2) & simd::nonnegative(h2);
      }
      if (mask != 0) [[unlikely]] {
        const unsigned damaged_lanes = (mask | mask >> 8 | mask >> 16) & 0xffU;
        for (std::size_t l = 0; l < kTriangleBlock; ++l) dm[l] = (damaged_lanes >> l & 1U) != 0 ? -1 : 0;
        // Each edge's scale of this pass and of the last step's (the padding's 1).
        v8 s0, s1, s2, sb0, sb1, sb2;
        const SpringId* spring = E.spring.data() + 3 * kTriangleBlock * b;
        const auto scales = [&](std::size_t edge, v8 & now, v8 & before) __attribute__((always_inline)) {
          for (std::size_t l = 0; l < kTriangleBlock; ++l) {
            const SpringId id = spring[kTriangleBlock * edge + l];
            now[l] = id == kNoElementSpring ? 1.0 : D->scale[id];
            before[l] = id == kNoElementSpring ? 1.0 : D->scale_before[id];
          }
        };
        scales(0, s0, sb0);
        scales(1, s1, sb1);
        scales(2, s2, sb2);
        const auto positive = [](v8 x) __attribute__((always_inline)) {
          return simd::nonnegative(x) & ~simd::zero_lanes(x);
        };
        const v8 one = simd::splat(1.0);
        const v8 a0 = select(positive(h0), s0, one), a1 = select(positive(h1), s1, one),
                 a2 = select(positive(h2), s2, one);
        const v8 g0 = a0 * h0, g1 = a1 * h1, g2 = a2 * h2;
        const v8 c0 = m01 * g1 + m20 * g2, c1 = m01 * g0 + m12 * g2, c2 = m12 * g1 + m20 * g0;
        N0 = select(dm, a0 * (k0 * g0 + c0), N0);
        N1 = select(dm, a1 * (k1 * g1 + c1), N1);
        N2 = select(dm, a2 * (k2 * g2 + c2), N2);
        if (want_energy) {
          const v8 damaged_energy = 0.5 * ((k0 * g0) * g0 + (k1 * g1) * g1 + (k2 * g2) * g2) +
                                    (m01 * g0 * g1 + m12 * g1 * g2) + m20 * g2 * g0;
          e = select(dm, damaged_energy, e);
        }
        if (naming) {
          // k h^2 + h c / s where stretched and not broken.
          const auto part_hit = [&](v8 k_, v8 h, v8 c_, v8 s_, v8 t) __attribute__((always_inline)) {
            return lanes::at_least((k_ * h) * h + (h * c_) / s_, t) & positive(h) & ~simd::zero_lanes(s_) & dm;
          };
          hit0 = (hit0 & ~dm) | part_hit(k0, h0, c0, s0, t0);
          hit1 = (hit1 & ~dm) | part_hit(k1, h1, c1, s1, t1);
          hit2 = (hit2 & ~dm) | part_hit(k2, h2, c2, s2, t2);
        }
        if (!D->drift_velocity.empty()) {
          // (1/2) h0^T (M_0 - M_1) h: the springs' shares, then the couplings'
          // pairs M_kl (p_k h_l + p_l h_k)(f_k f_l - a_k a_l), p the edges'
          // elongations one step back (undoing the drift), f the last step's
          // factors (its scales at their signs).
          const double* v = &D->drift_velocity.data()->x;
          v8 vax, vay, vbx, vby, vcx, vcy;
          gather_xy(v, c, vax, vay);
          gather_xy(v, c + kTriangleBlock, vbx, vby);
          gather_xy(v, c + 2 * kTriangleBlock, vcx, vcy);
          const v8 dt = simd::splat(D->dt);
          const v8 pax = ax - dt * vax, pay = ay - dt * vay, pbx = bx - dt * vbx, pby = by - dt * vby,
                   pcx = cx - dt * vcx, pcy = cy - dt * vcy;
          v8 p[3], unused_x[3], unused_y[3];
          edge_elongations<kKinematics>(E, b, pax, pay, pbx, pby, pcx, pcy, p, unused_x, unused_y);
          const v8 p0 = p[0], p1 = p[1], p2 = p[2];
          const v8 f0 = select(positive(p0), sb0, one), f1 = select(positive(p1), sb1, one),
                   f2 = select(positive(p2), sb2, one);
          const v8 springs = ((0.5 * k0) * p0 * h0) * (f0 * f0 - a0 * a0) +
                             ((0.5 * k1) * p1 * h1) * (f1 * f1 - a1 * a1) +
                             ((0.5 * k2) * p2 * h2) * (f2 * f2 - a2 * a2);
          const v8 pairs = (m01 * (p0 * h1 + p1 * h0)) * (f0 * f1 - a0 * a1) +
                           (m12 * (p1 * h2 + p2 * h1)) * (f1 * f2 - a1 * a2) +
                           (m20 * (p2 * h0 + p0 * h2)) * (f2 * f0 - a2 * a0);
          const v8 dissipation = select(dm, springs + 0.5 * pairs, v8{});
          for (std::size_t l = 0; l < kTriangleBlock; ++l) D->dissipation += dissipation[l];
        }
      }
      if (naming && simd::any(hit0 | hit1 | hit2)) [[unlikely]] {
        alignas(64) long long hit[3 * kTriangleBlock];
        std::memcpy(hit, &hit0, sizeof hit0);
        std::memcpy(hit + 8, &hit1, sizeof hit1);
        std::memcpy(hit + 16, &hit2, sizeof hit2);
        name_candidates(E, *D, b, hit);
      }
    }
    const v8 F0x = N0 * d0x, F0y = N0 * d0y, F1x = N1 * d1x, F1y = N1 * d1y, F2x = N2 * d2x, F2y = N2 * d2y;
    double* out = corner + 6 * kTriangleBlock * (b % E.ring_blocks);
    store_corner(out, F0x - F2x, F0y - F2y);
    store_corner(out + 2 * kTriangleBlock, F1x - F0x, F1y - F0y);
    store_corner(out + 4 * kTriangleBlock, F2x - F1x, F2y - F1y);
    // Triangle by triangle in order (the padding's terms are zeros).
    if (want_energy)
      for (std::size_t l = 0; l < kTriangleBlock; ++l) energy += e[l];
  }
  return energy;
}

[[gnu::always_inline]] inline void corner_scatter(const TriangleElements& E, const double* __restrict corner,
                                                  double* __restrict f, std::size_t r0, std::size_t r1) {
  const NodeId* node = E.row_node.data();
  const std::uint32_t* entry = E.row_entry.data();
  for (std::size_t row = r0; row < r1; ++row) {
    const std::uint32_t* e = entry + kScatterWidth * row;
    double* at = f + 2 * static_cast<std::size_t>(node[row]);
    v2 sum = simd::load2(at);
    for (std::size_t w = 0; w < kScatterWidth; ++w) sum += simd::load2(corner + 2 * static_cast<std::size_t>(e[w]));
    simd::store2(at, sum);
  }
}

/// The kernel chunk by chunk, each followed by the rows it completes.
template <ElementMode kMode, Kinematics kKinematics>
[[gnu::always_inline]] inline double chunked_pass(const TriangleElements& E, const double* __restrict u,
                                                  double* __restrict corner, double* __restrict f, bool want_energy,
                                                  ElementRupture* R, ElementDamage* D = nullptr) {
  double energy = 0.0;
  for (std::size_t k = 0; k < E.chunks(); ++k) {
    energy += element_kernel<kMode, kKinematics>(E, u, corner, k * kElementChunk,
                                                 std::min(E.blocks(), (k + 1) * kElementChunk), want_energy, R, D);
    corner_scatter(E, corner, f, E.row_chunk[k], E.row_chunk[k + 1]);
  }
  return energy;
}

LATDEM_VECTOR_VERSIONS double element_pass(const TriangleElements& E, const double* __restrict u,
                                           double* __restrict corner, double* __restrict f, bool want_energy) {
  return chunked_pass<ElementMode::elastic, Kinematics::small>(E, u, corner, f, want_energy, nullptr);
}

LATDEM_VECTOR_VERSIONS double breaking_element_pass(const TriangleElements& E, const double* __restrict u,
                                                    double* __restrict corner, double* __restrict f, bool want_energy,
                                                    ElementRupture& R) {
  return chunked_pass<ElementMode::breaking, Kinematics::small>(E, u, corner, f, want_energy, &R);
}

LATDEM_VECTOR_VERSIONS double finite_element_pass(const TriangleElements& E, const double* __restrict u,
                                                  double* __restrict corner, double* __restrict f, bool want_energy) {
  return chunked_pass<ElementMode::elastic, Kinematics::finite>(E, u, corner, f, want_energy, nullptr);
}

LATDEM_VECTOR_VERSIONS double finite_breaking_element_pass(const TriangleElements& E, const double* __restrict u,
                                                           double* __restrict corner, double* __restrict f,
                                                           bool want_energy, ElementRupture& R) {
  return chunked_pass<ElementMode::breaking, Kinematics::finite>(E, u, corner, f, want_energy, &R);
}

LATDEM_VECTOR_VERSIONS double softening_element_pass(const TriangleElements& E, const double* __restrict u,
                                                     double* __restrict corner, double* __restrict f, bool want_energy,
                                                     ElementDamage& D) {
  return chunked_pass<ElementMode::softening, Kinematics::small>(E, u, corner, f, want_energy, nullptr, &D);
}

LATDEM_VECTOR_VERSIONS double finite_softening_element_pass(const TriangleElements& E, const double* __restrict u,
                                                            double* __restrict corner, double* __restrict f,
                                                            bool want_energy, ElementDamage& D) {
  return chunked_pass<ElementMode::softening, Kinematics::finite>(E, u, corner, f, want_energy, nullptr, &D);
}

}  // namespace

std::optional<std::string> triangle_elements_refusal(const LatticeModel& model) {
  const SpringArrays& s = model.springs;
  const TriangleCouplingTerms& c = model.couplings;
  if (c.empty() || model.spring_model != SpringModel::triangle_springs) return "the model is not triangle_springs";
  // Each spring's K must be its triangles' shares, summed as the model
  // summed them; in a window, those of its springs with both triangles (its
  // edge rows' lack the one beyond it, model_window.hpp).
  std::vector<double> summed(s.size(), 0.0);
  std::vector<std::uint8_t> triangles(s.size(), 0);
  for (std::size_t t = 0; t < c.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      summed[c.springs[3 * t + k]] += c.edge_stiffness[3 * t + k];
      ++triangles[c.springs[3 * t + k]];
    }
  }
  for (std::size_t e = 0; e < s.size(); ++e)
    if (summed[e] != s.stiffness_normal[e] && !(model.window && triangles[e] < 2))
      return "a spring's stiffness is not its triangles' shares";
  return std::nullopt;
}

TriangleElements build_triangle_elements(const LatticeModel& model) {
  if (const auto why = triangle_elements_refusal(model)) throw std::invalid_argument("triangle elements: " + *why);
  std::vector<std::uint32_t> all(model.couplings.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = static_cast<std::uint32_t>(t);
  return build_triangle_elements(model, all);
}

TriangleElements build_triangle_elements(const LatticeModel& model, std::span<const std::uint32_t> triangles,
                                         bool breakable) {
  const SpringArrays& s = model.springs;
  const TriangleCouplingTerms& c = model.couplings;
  TriangleElements E;
  E.triangles = triangles.size();
  const std::size_t blocks = E.blocks(), B = kTriangleBlock;
  E.corner.assign(3 * B * blocks, 0);
  E.direction.assign(6 * B * blocks, 0.0);
  E.stiffness.assign(6 * B * blocks, 0.0);
  E.kinematics = model.kinematics;
  const bool finite = model.kinematics == Kinematics::finite;
  // The padding's edges in finite kinematics: rest vectors (1, 0) of length
  // 1, so that they measure h = 0 along (1, 0) (not 0 / 0), at zero stiffness.
  if (finite) {
    E.rest_length.assign(3 * B * blocks, 1.0);
    for (std::size_t b = 0; b < blocks; ++b)
      for (std::size_t k = 0; k < 3; ++k)
        for (std::size_t l = 0; l < B; ++l) E.direction[6 * B * b + B * (2 * k) + l] = 1.0;
  }
  if (breakable) {
    E.spring.assign(3 * B * blocks, kNoElementSpring);
    E.recorder.assign(blocks, 0);
    E.triangle.assign(B * blocks, ~std::uint32_t{0});
  }
  // Each corner: its particle, block and lane (its ring slot once the ring is sized).
  struct Corner {
    NodeId node;
    std::uint32_t block;
    std::uint8_t corner, lane;
  };
  std::vector<Corner> corners_of;
  corners_of.reserve(3 * triangles.size());
  // The kernel's order: by lowest corner (then the model's order), so that
  // a block's corners, and each particle's corners, lie near each other: a
  // few rows of the lattice, not the model's triangle order across all of u.
  std::vector<std::uint32_t> order(triangles.begin(), triangles.end());
  const auto lowest = [&](std::uint32_t t) {
    const SpringId e0 = c.springs[3 * t], e1 = c.springs[3 * t + 1];
    return std::min({s.node_i[e0], s.node_j[e0], s.node_i[e1], s.node_j[e1]});
  };
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return lowest(a) < lowest(b); });
  // The last block's padding: triangles of zero stiffness at the first's first corner.
  const NodeId pad_node = order.empty() ? 0 : shared_end(s, c.springs[3 * order[0]], c.springs[3 * order[0] + 2]);
  std::fill(E.corner.begin(), E.corner.end(), pad_node);
  for (std::size_t q = 0; q < order.size(); ++q) {
    const std::size_t t = order[q], b = q / B, l = q % B;
    const SpringId e0 = c.springs[3 * t], e1 = c.springs[3 * t + 1], e2 = c.springs[3 * t + 2];
    const NodeId A = shared_end(s, e0, e2), Bn = shared_end(s, e0, e1), C = shared_end(s, e1, e2);
    const NodeId corners[3] = {A, Bn, C};
    if (breakable) E.triangle[B * b + l] = static_cast<std::uint32_t>(t);
    const SpringId edges[3] = {e0, e1, e2};
    for (std::size_t k = 0; k < 3; ++k) {
      E.corner[3 * B * b + B * k + l] = corners[k];
      // Edge k runs from corner k to corner k + 1: +n0 where that is i to j.
      const Vec2 n0 = s.rest_direction[edges[k]];
      // Finite kinematics: the rest vector L n0 (the indexed pass's product), signed.
      const double L = s.rest_length[edges[k]];
      const Vec2 r = finite ? Vec2{L * n0.x, L * n0.y} : n0;
      const Vec2 d = s.node_i[edges[k]] == corners[k] ? r : Vec2{-r.x, -r.y};
      if (finite) E.rest_length[3 * B * b + B * k + l] = L;
      E.direction[6 * B * b + B * (2 * k) + l] = d.x;
      E.direction[6 * B * b + B * (2 * k + 1) + l] = d.y;
      E.stiffness[6 * B * b + B * k + l] = c.edge_stiffness[3 * t + k];
      E.stiffness[6 * B * b + B * (3 + k) + l] = c.coupling[3 * t + k];
      if (breakable) E.spring[3 * B * b + B * k + l] = edges[k];
      corners_of.push_back(
          {corners[k], static_cast<std::uint32_t>(b), static_cast<std::uint8_t>(k), static_cast<std::uint8_t>(l)});
    }
  }
  // By particle, each one's corners in kernel order.
  std::stable_sort(corners_of.begin(), corners_of.end(),
                   [](const Corner& a, const Corner& b) { return a.node < b.node; });
  // Each particle's blocks span: the ring must hold a particle's first
  // corner until the chunk of its last is done.
  std::size_t span = 0;
  for (std::size_t e = 0; e < corners_of.size();) {
    std::size_t f = e;
    std::uint32_t first = corners_of[e].block, last = first;
    for (; f < corners_of.size() && corners_of[f].node == corners_of[e].node; ++f) {
      first = std::min(first, corners_of[f].block);
      last = std::max(last, corners_of[f].block);
    }
    span = std::max<std::size_t>(span, last - first + 1);
    e = f;
  }
  E.ring_blocks = std::min(blocks, std::bit_ceil(span + 2 * kElementChunk));
  E.ring_blocks = std::max<std::size_t>(E.ring_blocks, 1);
  // Rows, grouped by the chunk of each particle's last corner.
  struct Row {
    std::size_t chunk;
    NodeId node;
    std::array<std::uint32_t, kScatterWidth> entry;
  };
  std::vector<Row> rows;
  const auto pad = static_cast<std::uint32_t>(3 * B * E.ring_blocks);
  for (std::size_t e = 0; e < corners_of.size();) {
    const NodeId node = corners_of[e].node;
    std::size_t f = e;
    std::uint32_t last = 0;
    for (; f < corners_of.size() && corners_of[f].node == node; ++f) last = std::max(last, corners_of[f].block);
    for (; e < f;) {
      Row row{last / kElementChunk, node, {}};
      for (std::size_t w = 0; w < kScatterWidth; ++w, e += e < f ? 1 : 0)
        row.entry[w] =
            e < f ? corner_slot(corners_of[e].block, corners_of[e].corner, corners_of[e].lane, E.ring_blocks) : pad;
      rows.push_back(row);
    }
  }
  // A particle's rows stay in order (stable), and each chunk's rows by particle.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.chunk < b.chunk; });
  E.row_chunk.assign(E.chunks() + 1, 0);
  for (const Row& row : rows) {
    E.row_node.push_back(row.node);
    E.row_entry.insert(E.row_entry.end(), row.entry.begin(), row.entry.end());
    ++E.row_chunk[row.chunk + 1];
  }
  for (std::size_t k = 0; k < E.chunks(); ++k) E.row_chunk[k + 1] += E.row_chunk[k];
  return E;
}

double add_triangle_element_forces(const TriangleElements& elements, std::span<const Vec2> u, std::span<Vec2> f,
                                   std::vector<double>& corner, bool want_energy, ElementRupture* rupture) {
  if (u.size() != f.size()) throw std::invalid_argument("triangle elements: u and f differ in size");
  if (elements.triangles == 0) return 0.0;
  if (corner.size() < elements.scratch_size()) corner.resize(elements.scratch_size());
  corner[elements.scratch_size() - 2] = corner[elements.scratch_size() - 1] = -0.0;
  const bool finite = elements.kinematics == Kinematics::finite;
  if (rupture == nullptr) {
    return finite ? finite_element_pass(elements, &u.data()->x, corner.data(), &f.data()->x, want_energy)
                  : element_pass(elements, &u.data()->x, corner.data(), &f.data()->x, want_energy);
  }
  const std::size_t lanes = 3 * kTriangleBlock * elements.blocks();
  if (!elements.breakable() || rupture->state == nullptr || rupture->state->onset.size() != lanes ||
      rupture->state->broken.size() != elements.blocks() || rupture->springs == nullptr || rupture->breaks == nullptr)
    throw std::invalid_argument("triangle elements: rupture without its state, or elements built unbreakable");
  return finite
             ? finite_breaking_element_pass(elements, &u.data()->x, corner.data(), &f.data()->x, want_energy, *rupture)
             : breaking_element_pass(elements, &u.data()->x, corner.data(), &f.data()->x, want_energy, *rupture);
}

double add_triangle_element_forces(const TriangleElements& elements, std::span<const Vec2> u, std::span<Vec2> f,
                                   std::vector<double>& corner, bool want_energy, ElementDamage& damage) {
  if (u.size() != f.size()) throw std::invalid_argument("triangle elements: u and f differ in size");
  if (elements.triangles == 0) return 0.0;
  const std::size_t lanes = 3 * kTriangleBlock * elements.blocks();
  if (!elements.breakable() || damage.state == nullptr || damage.state->threshold.size() != lanes ||
      damage.state->damaged.size() != elements.blocks() || damage.scale.size() != damage.scale_before.size())
    throw std::invalid_argument("triangle elements: softening without its state, or elements built unbreakable");
  if (corner.size() < elements.scratch_size()) corner.resize(elements.scratch_size());
  corner[elements.scratch_size() - 2] = corner[elements.scratch_size() - 1] = -0.0;
  return elements.kinematics == Kinematics::finite
             ? finite_softening_element_pass(elements, &u.data()->x, corner.data(), &f.data()->x, want_energy, damage)
             : softening_element_pass(elements, &u.data()->x, corner.data(), &f.data()->x, want_energy, damage);
}

double break_onset(double stiffness, double capacity) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const auto reaches = [&](double h) { return stiffness * h >= capacity; };
  if (!(stiffness > 0.0)) return capacity <= 0.0 ? -kInf : kInf;
  if (reaches(-kInf)) return -kInf;
  if (!reaches(kInf)) return kInf;
  // R / K is within an ulp or two of the onset (for an infinite R, the
  // product's overflow is near DBL_MAX / K); then step to it: K h rounded
  // is monotone in h.
  double h = std::isinf(capacity) ? std::numeric_limits<double>::max() / stiffness : capacity / stiffness;
  while (!reaches(h)) h = std::nextafter(h, kInf);
  while (reaches(std::nextafter(h, -kInf))) h = std::nextafter(h, -kInf);
  return h;
}

float float_below(double h) {
  const auto f = static_cast<float>(h);
  return static_cast<double>(f) > h ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

std::vector<float> spring_break_onsets(const SpringArrays& s, std::span<const double> capacity) {
  if (!capacity.empty() && capacity.size() != s.size())
    throw std::invalid_argument("triangle elements: a capacity per spring, or none");
  std::vector<float> onset(s.size());
  for (std::size_t e = 0; e < s.size(); ++e)
    onset[e] = float_below(break_onset(s.stiffness_normal[e], capacity_of(capacity, static_cast<SpringId>(e))));
  return onset;
}

void gather_element_breaks(const TriangleElements& E, std::span<const float> onset,
                           std::span<const std::uint8_t> broken, ElementBreakState& state) {
  if (!E.breakable()) throw std::invalid_argument("triangle elements: built unbreakable");
  if (onset.size() != broken.size()) throw std::invalid_argument("triangle elements: onsets and flags differ in size");
  constexpr float kInf = std::numeric_limits<float>::infinity();
  state.onset.assign(3 * kTriangleBlock * E.blocks(), kInf);
  state.broken.assign(E.blocks(), 0);
  for (std::size_t b = 0; b < E.blocks(); ++b) {
    for (std::size_t lane = 0; lane < 3 * kTriangleBlock; ++lane) {
      const SpringId e = E.spring[3 * kTriangleBlock * b + lane];
      if (e == kNoElementSpring) continue;
      if (broken[e] != 0) {
        state.broken[b] |= std::uint32_t{1} << lane;
        continue;
      }
      state.onset[3 * kTriangleBlock * b + lane] = onset[e];
    }
  }
}

void mark_break_recorders(std::span<TriangleElements> passes, std::size_t springs) {
  std::vector<std::uint8_t> seen(springs, 0);
  for (TriangleElements& E : passes) {
    if (!E.breakable()) throw std::invalid_argument("triangle elements: built unbreakable");
    for (std::size_t b = 0; b < E.blocks(); ++b) {
      E.recorder[b] = 0;
      for (std::size_t l = 0; l < kTriangleBlock; ++l)
        for (std::size_t k = 0; k < 3; ++k) {
          const std::size_t lane = kTriangleBlock * k + l;
          const SpringId e = E.spring[3 * kTriangleBlock * b + lane];
          if (e == kNoElementSpring || seen[e] != 0) continue;
          seen[e] = 1;
          E.recorder[b] |= std::uint32_t{1} << lane;
        }
    }
  }
}

double compute_triangle_element_forces(const TriangleElements& elements, std::span<const Vec2> u, std::span<Vec2> f,
                                       std::vector<double>& corner, bool want_energy) {
  std::fill(f.begin(), f.end(), Vec2{0.0, 0.0});
  return add_triangle_element_forces(elements, u, f, corner, want_energy);
}

}  // namespace latdem
