#pragma once
// Rots' saw-tooth (Rots, Belletti & Invernizzi 2008): a softening envelope
// (softening_curve.hpp) as a sequence of linear teeth, for sequentially
// linear analysis (docs/statics.md, "Softening by saw-tooth"). Tooth i is
// the secant law (1 - D_i) K eta of the envelope's point eta_i; at its end
// eta-bar_i the spring's damage jumps to the next tooth's D_(i+1) at fixed
// elongation, and after the last tooth it breaks (D_n = 1).
//
// The teeth: each ends where its secant meets the envelope, its peak on
// the curve (never above the onset force: the strength stays f_t), and
// jumps to the next point's secant there. The points eta_0 = h_p < eta_1 <
// ... < eta_(n-1) make every jump drop the force by the same amount,
// rho K h_p, the least rho for n teeth: so the teeth follow the curve
// within rho of its peak force everywhere, near the onset (where the
// secant falls fastest) as in the tail, and rho falls as n grows (0.34 at
// n = 10, 0.18 at 20, 0.09 at 40 for a spring whose energy is 40 times
// what it holds at its onset).
//
// The energy: jumps at fixed elongation from peaks on the curve release
// less than the curve dissipates between them (the lower sum of the
// integral of K eta^2 / 2 dD). So the teeth are those of the curve
// stretched along its softening length, delta' >= delta, the one stretch
// that makes the jumps release the spring's energy e from intact to broken
// exactly (delta' / delta = 1.52 at n = 10, 1.22 at 20, 1.10 at 40 for
// the spring above): the saw-tooth's mean force is then the curve's.
#include <span>
#include <vector>

#include "latdem/fracture/softening_curve.hpp"

namespace latdem {

/// One tooth of a spring's saw-tooth.
struct SawTooth {
  double end = 0.0;     ///< eta_i, m: its peak on the (stretched) curve, where it gives way to the next, or breaks
  double damage = 0.0;  ///< D_i, its secant's damage (0 for the intact tooth)
  /// The largest elongation at which the envelope itself has damage D_i
  /// (to round-off; D_i is that damage exactly): the dynamic law's state of
  /// the same secant (TriangleDamage), m; 0 for the intact tooth.
  double peak = 0.0;
};

/// The teeth of a spring of stiffness K (N/m) on this envelope: `teeth`
/// (>= 2) of them where it softens, fewer where one force drop reaches
/// nothing sooner, one (breaking at h_p) where it is brittle (length 0).
/// Throws std::invalid_argument for teeth < 2 on a softening envelope.
std::vector<SawTooth> saw_tooth(const SofteningEnvelope& envelope, double stiffness, int teeth);

/// What tooth i's jump releases at its end, J: K end_i^2 (D_(i+1) - D_i) / 2, D_n = 1.
double saw_tooth_jump(std::span<const SawTooth> teeth, std::size_t i, double stiffness);
/// What the teeth take from intact to broken at their jumps, J: the sum of their jumps.
double saw_tooth_energy(std::span<const SawTooth> teeth, double stiffness);

}  // namespace latdem
