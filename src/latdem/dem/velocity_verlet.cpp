#include "latdem/dem/velocity_verlet.hpp"

#include <cstddef>

namespace latdem {
namespace {

/// Runs body(n) for n in [0, count): on the OpenMP threads when the arrays
/// are large enough to pay for a parallel region, else in a plain loop (an
/// outlined region costs microseconds a step on small lattices).
template <class Body>
inline void for_each_particle(std::size_t count, Body&& body) {
  constexpr std::size_t kParallelFrom = 20000;
  const auto n = static_cast<std::ptrdiff_t>(count);
  if (count >= kParallelFrom) {
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t k = 0; k < n; ++k) body(k);
  } else {
    for (std::ptrdiff_t k = 0; k < n; ++k) body(k);
  }
}

}  // namespace

void kick_first_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                     double damping) {
  const double half_dt = 0.5 * dt;
  const double keep = 1.0 - damping * half_dt;
  for_each_particle(v.size(), [&](std::ptrdiff_t k) { v[k] = keep * v[k] + (half_dt * inverse_mass[k]) * f[k]; });
}

void drift(std::span<Vec2> u, std::span<const Vec2> v, double dt) {
  for_each_particle(u.size(), [&](std::ptrdiff_t k) { u[k] += dt * v[k]; });
}

void kick_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                      double damping) {
  const double half_dt = 0.5 * dt;
  const double scale = 1.0 / (1.0 + damping * half_dt);
  for_each_particle(v.size(), [&](std::ptrdiff_t k) { v[k] = scale * (v[k] + (half_dt * inverse_mass[k]) * f[k]); });
}

}  // namespace latdem
