#pragma once
// The elastic law of a connection element, written once over the number
// type (double or simd::v8, core/lanes.hpp) and called by every force pass:
// the reference pass one spring at a time (dem/spring_forces.cpp), the run
// pass and the indexed pass eight at a time (dem/spring_runs.cpp,
// dem/indexed_springs.cpp). Their rupture laws are in
// fracture/tensile_rupture.hpp and fracture/linear_softening.hpp.
namespace latdem {

/// Linear spring F = K h, energy K h^2 / 2 (Eq. 4). h is the elongation
/// (normal law) or the tangential relative displacement (shear law), m.
template <class T>
struct LinearSpring {
  T stiffness;  ///< K, N/m
  [[nodiscard]] constexpr T force(T h) const { return stiffness * h; }
  [[nodiscard]] constexpr T energy(T h) const { return (0.5 * stiffness) * h * h; }
};
template <class T>
LinearSpring(T) -> LinearSpring<T>;

}  // namespace latdem
