#pragma once
// The springs of a lattice as runs: a run is a sequence of springs (i, i+off)
// for i = first, first+1, ... that share one rest direction n0 and one rest
// length L. On the regular lattice every row holds three runs (along the row,
// up-right, up-left), so the force pass needs no index arrays: it reads u at
// two contiguous ranges, computes the run's forces a chunk at a time in
// vector registers, and adds them back to two contiguous ranges of f. Per
// spring it keeps only what varies (K, and the capacity with fracture).
//
// The runs are a compression of SpringArrays, exact by construction: two
// springs join a run only when their n0 and L are bitwise equal, so any
// lattice works (an irregular one just makes short runs). Spring ids are
// unchanged; `spring_of_slot` maps a run position back to its id.
#include <cstdint>
#include <span>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/dem/band_schedule.hpp"
#include "latdem/fracture/tensile_rupture.hpp"
#include "latdem/springs/spring_law_parameters.hpp"

namespace latdem {

struct SpringArrays;
enum class Kinematics;

struct SpringRun {
  NodeId first_i = 0;            ///< node i of the run's first spring
  NodeId offset = 0;             ///< j - i, the same for every spring of the run
  std::uint32_t count = 0;       ///< springs in the run
  std::uint32_t first_slot = 0;  ///< position of its first spring in the per-slot arrays
  Vec2 rest_direction;           ///< n0, unit
  double rest_length = 0.0;      ///< L, m
};

/// The laws' parameters (SpringLawParameters) per slot: K, K_s (normal_shear
/// only), the capacity (fracture only).
struct SpringRuns : SpringLawParameters {
  std::vector<SpringRun> runs;
  std::vector<SpringId> spring_of_slot;
  /// Band b's runs inside it are [band_run_begin[b], band_run_crossing[b]);
  /// those from its last row into the next band, [band_run_crossing[b], band_run_begin[b+1]).
  std::vector<std::size_t> band_run_begin;
  std::vector<std::size_t> band_run_crossing;

  [[nodiscard]] bool empty() const { return spring_of_slot.empty(); }
  [[nodiscard]] std::size_t slots() const { return spring_of_slot.size(); }
};

/// Groups the springs of each band of `schedule` into runs (the springs
/// inside the band, then those crossing into the next).
SpringRuns build_spring_runs(const SpringArrays& springs, const BandSchedule& schedule);

/// Rupture as the run pass sees it: capacities and state per slot; the state
/// per spring id (what the rest of latdem reads) is kept equal to it.
struct RunRuptureState {
  std::span<const double> capacity;       ///< per slot, N
  std::span<double> broken_slot;          ///< per slot: 1.0 broken, 0.0 intact
  std::span<std::uint8_t> broken_spring;  ///< per spring id
  std::vector<SpringBreak>* breaks = nullptr;
  std::span<const Vec2> drift_velocity;  ///< see RuptureState
  double dt = 0.0;
  /// Per run, 1 if any of its springs is broken (kept by the pass; empty:
  /// every run may hold broken springs). A run without broken springs needs
  /// no re-contact law, only the test for new breaks.
  std::span<std::uint8_t> run_has_broken;
};

/// Which ends of the springs take their forces: both, or the i (j) ends
/// alone, so that two threads can each compute the springs between their
/// particles and give each its own end's force without writing to the
/// other's (elastic central springs only). The j-ends pass counts no energy.
enum class RunEnds { both, i, j };

/// Adds the forces of runs [run_begin, run_end) to f; returns their elastic
/// energy (J) when want_energy. With `rupture`, a spring whose tension
/// reaches its capacity breaks before its force is applied (as in
/// compute_spring_forces) and its break is appended to rupture->breaks.
/// The forces on each particle are added in run order.
double add_spring_run_forces(const SpringRuns& runs, Kinematics kinematics, std::span<const Vec2> u, std::span<Vec2> f,
                             RunRuptureState* rupture, std::size_t run_begin, std::size_t run_end, bool want_energy,
                             RunEnds ends = RunEnds::both);

/// The per-slot copy of a per-spring flag array (broken state), for RunRuptureState.
void gather_slots(const SpringRuns& runs, std::span<const std::uint8_t> per_spring, std::vector<double>& per_slot);
/// run_has_broken for a per-slot broken state.
void runs_with_broken(const SpringRuns& runs, std::span<const double> broken_slot, std::vector<std::uint8_t>& per_run);

}  // namespace latdem
