#pragma once
// How fast a crack's front crossed the specimen, from its breaks alone.
//
// The tracker's tip speed (CrackTracker) fits a tip's last 16 points, so a
// tip that never advanced 15 times in a row - a crack that runs a short
// ligament, or one that grows by nucleation ahead of itself on a random
// lattice, joining as it goes - has none, although its breaks cross the
// specimen. The front speed asks less of the crack: the front's reach is
// the largest distance of any of its breaks so far from its first one (the
// cracks it absorbed included), and its speed is the least-squares slope of
// that reach against time over the breaks between 10 % and 90 % of the final
// reach (the nucleation and the arrest left out). For one tip running
// straight it is that tip's speed; for a crack growing at both ends, the
// faster end's; for a front that links cracks nucleated ahead of it, the
// apparent speed of the damage front, which may exceed a tip's.
#include <optional>

#include "latdem/fracture/crack_tracker.hpp"

namespace latdem {

struct CrackFrontSpeed {
  CrackId crack = kNoCrack;  ///< the crack whose front it is (an active one)
  double speed = 0.0;        ///< m/s, the slope of the reach against time
  double reach = 0.0;        ///< m, the final reach from the first break
  double duration = 0.0;     ///< s, from its first break to the one that reached 90 % of the reach
  std::size_t breaks = 0;    ///< the breaks the fit went through
};

/// The front speed of crack `id` (active) and those it absorbed; nothing
/// when its reach is below `shortest_reach` (m) or fewer than 3 breaks at
/// distinct times fall between 10 % and 90 % of it.
std::optional<CrackFrontSpeed> crack_front_speed(const CrackTracker& tracker, CrackId id, double shortest_reach);

/// The crack of the longest reach (ties: the lowest id), or kNoCrack without breaks.
CrackId longest_reaching_crack(const CrackTracker& tracker);

}  // namespace latdem
