#pragma once
// The force pass: one loop over connection elements that adds each spring's
// equal and opposite pair of forces to its two particles (Eq. 3). The spring
// law and the kinematics are chosen once per pass, not per spring.
#include <span>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/fracture/linear_softening.hpp"
#include "latdem/fracture/tensile_rupture.hpp"

namespace latdem {

/// Overwrites f with the sum of spring forces for displacements u (m -> N).
/// With `rupture`, a spring whose tensile force reaches its capacity breaks
/// here, before its force is applied, so the forces the pass adds are those
/// of the springs' new state and stay equal and opposite.
void compute_spring_forces(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                           std::span<Vec2> f, RuptureState* rupture = nullptr);

/// Same, and returns the elastic energy stored in the springs, J.
double compute_spring_forces_and_energy(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                                        std::span<Vec2> f, RuptureState* rupture = nullptr);

/// Which springs of a range a pass takes, by whether node_j reaches `node_limit`
/// (the first node of the next band, see band_schedule.hpp).
enum class BandPart { all, inside, crossing };

/// Adds (does not overwrite) the forces of springs [begin, end) that fall in
/// `part`; returns their energy when want_energy. The building block of the
/// banded, threaded pass in lattice_forces.cpp.
double add_spring_forces_range(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                               std::span<Vec2> f, RuptureState* rupture, std::size_t begin, std::size_t end,
                               NodeId node_limit, BandPart part, bool want_energy);

/// Elastic energy alone, J (broken springs, given by `broken`, hold energy
/// only in compression; with `peak_elongation`, softening springs hold what
/// their damage leaves).
double elastic_energy(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                      std::span<const std::uint8_t> broken = {}, std::span<const double> peak_elongation = {});
/// The same sum continued from `energy` over springs [begin, end): a sum
/// through MPI ranks in turn is one process's, bit for bit.
double elastic_energy_continued(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                                std::span<const std::uint8_t> broken, std::span<const double> peak_elongation,
                                std::size_t begin, std::size_t end, double energy);

/// Elongation h of spring e (Eq. 5 for small kinematics, |x_j - x_i| - L for finite), m.
double spring_elongation(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u, std::size_t e);
/// The tension of intact spring e by its central law (K h for the paper's), N.
double spring_tension(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u, std::size_t e);
/// The largest tension among the intact springs [first, end) (spring_tension,
/// 0 where none is in tension), N, and the largest ratio of a tension to the
/// spring's capacity with the first spring that has it (0 and `first` where
/// the springs have no capacities or none is in tension): the history's
/// peak tension, in one pass whose law and kinematics are chosen once.
struct PeakSpringTension {
  double force = 0.0;
  double ratio = 0.0;
  std::size_t spring = 0;
};
PeakSpringTension peak_spring_tension(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u,
                                      std::span<const std::uint8_t> broken, std::size_t first, std::size_t end);
/// The same for the relative displacement du = u_j - u_i of its ends, m.
double spring_elongation_for(const SpringArrays& springs, Kinematics kinematics, std::size_t e, Vec2 du);

/// Spring e's softening law (linear_softening.hpp): from its capacity R at
/// R / K to nothing at its critical elongation. Needs both arrays.
inline LinearSoftening softening_of(const SpringArrays& springs, std::size_t e) {
  return {springs.capacity[e] / springs.stiffness_normal[e], springs.critical_elongation[e]};
}

/// Elastic energy of spring e, J.
double spring_energy(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u, std::size_t e,
                     bool broken = false);

/// The force spring e exerts on its node i (the force on node j is its negative), N.
Vec2 spring_force_on_i(const SpringArrays& springs, Kinematics kinematics, std::span<const Vec2> u, std::size_t e,
                       bool broken = false);

}  // namespace latdem
