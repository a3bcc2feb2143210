#pragma once
// Values a case may mean otherwise than it says: a modulus, strength,
// fracture energy, density or length orders of magnitude away from any real
// solid's (a unit slipped: E = 30 for 30 GPa, f_t = 3 for 3 MPa, lengths in
// mm), and runs that will take hours. Each is a notice, not an error: the
// case is legal and may be meant, but its author should hear of it before it
// runs (`run` and `check` print them on stderr, with -q too).
#include <string>
#include <vector>

#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

/// One sentence for each value of the case outside the range of real solids.
std::vector<std::string> plausibility_notices(const CaseSpec& spec);

/// What a run of the built case will take on this machine, roughly: its
/// particle-steps at the speed the step reaches on one core for its kind of
/// lattice (docs/performance.md), shared by `threads` (at 80 % efficiency).
struct RunTimeEstimate {
  double seconds = 0.0;
  double particle_steps_per_second = 0.0;  ///< the rate assumed, on all its threads
};
RunTimeEstimate estimated_run_time(const CaseSpec& spec, const BuiltCase& built, int threads);

/// The notice for a run estimated to take longer than an hour, or nothing.
std::vector<std::string> run_time_notices(const RunTimeEstimate& estimate);

/// "3.2 s", "14 min", "2.5 h", "3.1 days".
std::string duration_words(double seconds);

}  // namespace latdem::io
