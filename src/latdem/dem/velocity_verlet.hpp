#pragma once
// Velocity Verlet as two half kicks with the force pass between (the
// integrator knows nothing of springs). Optional mass-proportional viscous
// damping c (1/s), force -c m v, taken semi-implicitly so that c = 0 gives
// plain velocity Verlet and any c >= 0 stays stable:
//   v_{n+1/2} = v_n (1 - c dt/2) + (dt/2) f_n / m
//   u_{n+1}   = u_n + dt v_{n+1/2}
//   v_{n+1}   = (v_{n+1/2} + (dt/2) f_{n+1} / m) / (1 + c dt/2)
#include <cstddef>
#include <span>

#include "latdem/core/threads.hpp"
#include "latdem/core/vec2.hpp"

namespace latdem {

/// The first half kick, v_{n+1/2}, then the drift, u_{n+1}, in one sweep
/// over the arrays or over particles [begin, end) of them (one process's),
/// on the OpenMP threads when they are enough to pay (core/threads.hpp).
void kick_first_half_and_drift(std::span<Vec2> u, std::span<Vec2> v, std::span<const Vec2> f,
                               std::span<const double> inverse_mass, double dt, double damping);
void kick_first_half_and_drift(std::span<Vec2> u, std::span<Vec2> v, std::span<const Vec2> f,
                               std::span<const double> inverse_mass, double dt, double damping, std::size_t begin,
                               std::size_t end);
/// The second half kick, v_{n+1}, likewise.
void kick_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                      double damping);
void kick_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                      double damping, std::size_t begin, std::size_t end);

/// One band's particles [begin, end), on the calling thread (the fused step
/// of Simulation works band by band, on threads of its own): the first half
/// kick and drift, then f = 0 there (its last use); the second half kick.
void kick_band_first_half_drift_and_clear_force(std::span<Vec2> u, std::span<Vec2> v, std::span<Vec2> f,
                                                std::span<const double> inverse_mass, double dt, double damping,
                                                std::size_t begin, std::size_t end);
void kick_band_second_half(std::span<Vec2> v, std::span<const Vec2> f, std::span<const double> inverse_mass, double dt,
                           double damping, std::size_t begin, std::size_t end);

}  // namespace latdem
