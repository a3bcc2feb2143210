#pragma once
// What each MPI rank of a run will hold, said before the run (latdem check
// --ranks N): the bands it steps, the particles it owns, the particles,
// springs and triangles it holds (its window with the halo rows, or the
// whole lattice where windows do not take the case yet) and the memory
// those take (estimated_memory_bytes, the figure the build refuses by).
#include <cstdint>
#include <string>
#include <vector>

#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

struct RankHolding {
  std::size_t first_band = 0, end_band = 0;  ///< the bands it steps, [first, end)
  std::uint64_t own_particles = 0;
  LatticeCounts held;  ///< what it builds and keeps
  std::uint64_t bytes = 0;
};

/// The holdings of ranks 0 … ranks - 1 of a run of `built` (the whole
/// lattice, as `latdem check` builds it). Throws CaseError (key --ranks)
/// where the case cannot run over that many ranks, saying why.
std::vector<RankHolding> rank_holdings(const CaseSpec& spec, const BuiltCase& built, int ranks);

/// `latdem check`'s lines for them.
std::string rank_holdings_text(const CaseSpec& spec, const std::vector<RankHolding>& holdings);

}  // namespace latdem::io
