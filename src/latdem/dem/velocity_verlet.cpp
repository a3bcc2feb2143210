#include "latdem/dem/velocity_verlet.hpp"

#include <omp.h>
#include <algorithm>
#include <cstddef>

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"

namespace latdem {
namespace {

/// Runs body(b, e) over [begin, end): split in one contiguous block per
/// OpenMP thread when the range is large enough to pay for a parallel
/// region, else in one call (an outlined region costs microseconds a step
/// on small lattices). Each particle's update is independent of the others,
/// so the split never changes a result.
template <class Body>
inline void for_particle_blocks(std::size_t begin, std::size_t end, Body&& body) {
  const auto first = static_cast<std::ptrdiff_t>(begin), n = static_cast<std::ptrdiff_t>(end - begin);
  if (end - begin >= kThreadsPayFromParticles && omp_get_max_threads() > 1) {
#pragma omp parallel
    {
      const std::ptrdiff_t threads = omp_get_num_threads(), t = omp_get_thread_num();
      body(first + n * t / threads, first + n * (t + 1) / threads);
    }
  } else {
    body(first, first + n);
  }
}

// Eight particles at a time on the interleaved x, y (simd.hpp): the
// auto-vectoriser would split them into x and y and back with shuffles that
// cost more than the arithmetic. The same operations for every particle.
template <bool kClearForce, class Force>  // Force: double* (kClearForce) or const double*
[[gnu::always_inline]] inline void first_kick_drift(double* __restrict u, double* __restrict v, Force __restrict f,
                                                    const double* __restrict inverse_mass, std::ptrdiff_t begin,
                                                    std::ptrdiff_t end, double half_dt, double keep, double dt) {
  using simd::v8;
  const v8 H = simd::splat(half_dt), Keep = simd::splat(keep), Dt = simd::splat(dt), zero = simd::splat(0.0);
  std::ptrdiff_t k = begin;
  for (; k + 8 <= end; k += 8) {
    const v8 m = simd::load(inverse_mass + k);
    const v8 a_lo = H * simd::low_pairs(m), a_hi = H * simd::high_pairs(m);
    const v8 v_lo = Keep * simd::load(v + 2 * k) + a_lo * simd::load(f + 2 * k);
    const v8 v_hi = Keep * simd::load(v + 2 * k + 8) + a_hi * simd::load(f + 2 * k + 8);
    simd::store(v + 2 * k, v_lo);
    simd::store(v + 2 * k + 8, v_hi);
    simd::store(u + 2 * k, simd::load(u + 2 * k) + Dt * v_lo);
    simd::store(u + 2 * k + 8, simd::load(u + 2 * k + 8) + Dt * v_hi);
    if constexpr (kClearForce) {
      simd::store(f + 2 * k, zero);
      simd::store(f + 2 * k + 8, zero);
    }
  }
  for (; k < end; ++k) {
    const double a = half_dt * inverse_mass[k];
    const double vx = keep * v[2 * k] + a * f[2 * k];
    const double vy = keep * v[2 * k + 1] + a * f[2 * k + 1];
    v[2 * k] = vx;
    v[2 * k + 1] = vy;
    u[2 * k] += dt * vx;
    u[2 * k + 1] += dt * vy;
    if constexpr (kClearForce) f[2 * k] = f[2 * k + 1] = 0.0;
  }
}

LATDEM_VECTOR_VERSIONS void first_half_kick_and_drift(double* __restrict u, double* __restrict v,
                                                      const double* __restrict f, const double* __restrict inverse_mass,
                                                      std::ptrdiff_t begin, std::ptrdiff_t end, double half_dt,
                                                      double keep, double dt) {
  first_kick_drift<false>(u, v, f, inverse_mass, begin, end, half_dt, keep, dt);
}

LATDEM_VECTOR_VERSIONS void first_half_kick_drift_and_clear(double* __restrict u, double* __restrict v,
                                                            double* __restrict f, const double* __restrict inverse_mass,
                                                            std::ptrdiff_t begin, std::ptrdiff_t end, double half_dt,
                                                            double keep, double dt) {
  first_kick_drift<true>(u, v, f, inverse_mass, begin, end, half_dt, keep, dt);
}

LATDEM_VECTOR_VERSIONS void second_half_kick(double* __restrict v, const double* __restrict f,
                                             const double* __restrict inverse_mass, std::ptrdiff_t begin,
                                             std::ptrdiff_t end, double half_dt, double scale) {
  using simd::v8;
  const v8 H = simd::splat(half_dt), Scale = simd::splat(scale);
  std::ptrdiff_t k = begin;
  for (; k + 8 <= end; k += 8) {
    const v8 m = simd::load(inverse_mass + k);
    const v8 a_lo = H * simd::low_pairs(m), a_hi = H * simd::high_pairs(m);
    simd::store(v + 2 * k, Scale * (simd::load(v + 2 * k) + a_lo * simd::load(f + 2 * k)));
    simd::store(v + 2 * k + 8, Scale * (simd::load(v + 2 * k + 8) + a_hi * simd::load(f + 2 * k + 8)));
  }
  for (; k < end; ++k) {
    const double a = half_dt * inverse_mass[k];
    v[2 * k] = scale * (v[2 * k] + a * f[2 * k]);
    v[2 * k + 1] = scale * (v[2 * k + 1] + a * f[2 * k + 1]);
  }
}

double* components(std::span<Vec2> a) {
  return &a.data()->x;
}
const double* components(std::span<const Vec2> a) {
  return &a.data()->x;
}

}  // namespace

void kick_first_half_and_drift(std::span<Vec2> u, std::span<Vec2> v, std::span<const Vec2> f,
                               std::span<const double> inverse_mass, double dt, double damping) {
  kick_first_half_and_drift(u, v, f, inverse_mass, dt, damping, 0, v.size());
}

void kick_first_half_and_drift(std::span<Vec2> u, std::span<Vec2> v, std::span<const Vec2> f,
                               std::span<const double> inverse_mass, double dt, double damping, std::size_t begin,
                               std::size_t end) {
  const double half_dt = 0.5 * dt;
  const double keep = 1.0 - damping * half_dt;
  for_particle_blocks(begin, end, [&](std::ptrdiff_t b, std::ptrdiff_t e) {
    first_half_kick_and_drift(components(u), components(v), components(f), inverse_mass.data(), b, e, half_dt, keep,
                              dt);
  });
}

void kick_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                      double damping) {
  kick_second_half(v, f, inverse_mass, dt, damping, 0, v.size());
}

void kick_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                      double damping, std::size_t begin, std::size_t end) {
  const double half_dt = 0.5 * dt;
  const double scale = 1.0 / (1.0 + damping * half_dt);
  for_particle_blocks(begin, end, [&](std::ptrdiff_t b, std::ptrdiff_t e) {
    second_half_kick(components(v), components(f), inverse_mass.data(), b, e, half_dt, scale);
  });
}

void kick_band_first_half_drift_and_clear_force(std::span<Vec2> u, std::span<Vec2> v, std::span<Vec2> f,
                                                std::span<const double> inverse_mass, double dt, double damping,
                                                std::size_t begin, std::size_t end) {
  const double half_dt = 0.5 * dt;
  first_half_kick_drift_and_clear(components(u), components(v), components(f), inverse_mass.data(),
                                  static_cast<std::ptrdiff_t>(begin), static_cast<std::ptrdiff_t>(end), half_dt,
                                  1.0 - damping * half_dt, dt);
}

void kick_band_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                           double damping, std::size_t begin, std::size_t end) {
  const double half_dt = 0.5 * dt;
  second_half_kick(components(v), components(f), inverse_mass.data(), static_cast<std::ptrdiff_t>(begin),
                   static_cast<std::ptrdiff_t>(end), half_dt, 1.0 / (1.0 + damping * half_dt));
}

}  // namespace latdem
