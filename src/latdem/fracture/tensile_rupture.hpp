#pragma once
// Brittle rupture of a connection element (docs/model.md section 5, the paper's
// Eqs. 25-27): a spring breaks, once and for ever, when its tensile force
// reaches its capacity R = sigma_0 A_eff. A broken spring carries no tension
// but pushes back as a spring whenever its ends are pressed together
// (h <= 0): re-contact, never regaining tensile strength.
#include <cstdint>

#include <span>
#include <vector>

#include "latdem/core/ids.hpp"
#include "latdem/core/lanes.hpp"
#include "latdem/core/vec2.hpp"
#include "latdem/springs/spring_laws.hpp"

namespace latdem {

class TriangleDamage;

/// Whether a spring breaks: its tensile force has reached its capacity
/// (over T = double or simd::v8, core/lanes.hpp: a bool or a lane mask).
template <class T>
struct TensileRupture {
  T capacity;  ///< R, N
  [[nodiscard]] constexpr auto breaks(T tensile_force) const { return lanes::at_least(tensile_force, capacity); }
};
template <class T>
TensileRupture(T) -> TensileRupture<T>;

/// A spring's normal law across rupture: intact (broken = 0), K h; broken
/// (broken = 1), re-contact, K h in compression and nothing in tension,
/// written as K h - broken K max(h, 0), exact in both states, so that eight
/// springs of either state share one expression (core/lanes.hpp).
template <class T>
struct RupturedSpring {
  T stiffness;  ///< K, N/m
  T broken;     ///< 0 intact, 1 broken
  [[nodiscard]] constexpr T force(T h) const { return stiffness * h - broken * (stiffness * lanes::positive_part(h)); }
  [[nodiscard]] constexpr T energy(T h) const {
    const T stretch = lanes::positive_part(h);
    return LinearSpring<T>{stiffness}.energy(h) - broken * ((0.5 * stiffness) * stretch * stretch);
  }
};
template <class T>
RupturedSpring(T, T) -> RupturedSpring<T>;

/// A shear spring across rupture: K_s g intact, nothing once its element broke.
template <class T>
struct RupturedShear {
  T stiffness;  ///< K_s, N/m
  T broken;     ///< 0 intact, 1 broken
  [[nodiscard]] constexpr T force(T g) const { return stiffness * g - broken * (stiffness * g); }
  [[nodiscard]] constexpr T energy(T g) const {
    const LinearSpring<T> intact{stiffness};
    return intact.energy(g) - broken * intact.energy(g);
  }
};
template <class T>
RupturedShear(T, T) -> RupturedShear<T>;

/// One spring's break, as the force pass found it.
struct SpringBreak {
  double time = 0.0;         ///< s
  std::uint32_t spring = 0;  ///< spring id
  double force = 0.0;        ///< tensile force when it broke, N (>= its capacity)
  double energy = 0.0;       ///< elastic energy it held, released by the break, J
};

/// What the force pass needs to break springs: their capacities, their
/// state (1 = broken), and where to record breaks.
struct RuptureState {
  std::span<const double> capacity;            ///< N, one per spring
  std::span<std::uint8_t> broken;              ///< one per spring, 0 or 1
  std::vector<SpringBreak>* breaks = nullptr;  ///< appended in spring order
  /// The velocities of the drift that led to these positions and its step,
  /// to recover each breaking spring's elongation one step earlier.
  std::span<const Vec2> drift_velocity;
  double dt = 0.0;
  /// Softening springs (SpringArrays::critical_elongation given): the
  /// largest elongation each has reached, m, which the pass raises, and the
  /// energy their damage dissipated in this pass, J, which it adds to.
  std::span<double> peak_elongation;
  double softening_dissipation = 0.0;
  /// Softening triangle springs (dem/triangle_damage.hpp): each spring's
  /// tension scale sqrt(1 - D) for this pass's forces and for the last
  /// step's, which the pass reads (the damage changes between passes).
  std::span<const double> tension_scale;
  std::span<const double> tension_scale_before;
  /// The same in the force layout's slot order, where the damage keeps them so (empty: not).
  std::span<const double> tension_scale_in_slots;
  std::span<const double> tension_scale_before_in_slots;
  /// Their damage itself, for the triangles' elements' copy of it (dem/element_damage.hpp).
  const TriangleDamage* damage = nullptr;
};

/// The energy a spring that breaks within a step takes with it, J, such that
/// the energy balance of velocity Verlet closes. The integrator applies the
/// intact force at the step's start and none at its end, i.e. the spring's
/// work over the step is the trapezoid (1/2) K h0 (h1 - h0); counting the
/// released energy as (1/2) K h1^2 would create (1/2) K h1 (h1 - h0) from
/// nothing at every break. (1/2) K h0 h1 is what the spring held, less that.
constexpr double released_energy(double stiffness, double h_before, double h_after) {
  return 0.5 * stiffness * h_before * h_after;
}

/// u_j - u_i one step back, from undoing the drift that led to u: u - dt v
/// (v the drift's velocities), for released_energy's h_before.
inline Vec2 end_difference_before_drift(const Vec2* u, std::span<const Vec2> drift_velocity, double dt, NodeId i,
                                        NodeId j) {
  return (u[j] - dt * drift_velocity[j]) - (u[i] - dt * drift_velocity[i]);
}

/// a of a softening triangle spring's edge of elongation h (triangle_damage.hpp):
/// its tension scale where it is stretched, 1 where it is not.
inline double tension_factor(double h, double scale) {
  return h > 0.0 ? scale : 1.0;
}

}  // namespace latdem
