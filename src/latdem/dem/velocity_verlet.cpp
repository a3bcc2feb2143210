#include "latdem/dem/velocity_verlet.hpp"

namespace latdem {

void kick_first_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                     double damping) {
  const double half_dt = 0.5 * dt;
  const double keep = 1.0 - damping * half_dt;
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = keep * v[n] + (half_dt * inverse_mass[n]) * f[n];
}

void drift(std::span<Vec2> u, std::span<const Vec2> v, double dt) {
  for (std::size_t n = 0; n < u.size(); ++n) u[n] += dt * v[n];
}

void kick_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                      double damping) {
  const double half_dt = 0.5 * dt;
  const double scale = 1.0 / (1.0 + damping * half_dt);
  for (std::size_t n = 0; n < v.size(); ++n) v[n] = scale * (v[n] + (half_dt * inverse_mass[n]) * f[n]);
}

}  // namespace latdem
