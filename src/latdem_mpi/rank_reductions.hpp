#pragma once
// The reductions a window build (build_case_window) and the ranks' agreement
// on a checkpoint ask of the ranks, over an MPI communicator.
#include <mpi.h>

#include "latdem_io/setup/case_setup.hpp"

namespace latdem::mpi {

[[nodiscard]] io::RankReductions rank_reductions(MPI_Comm comm);

}  // namespace latdem::mpi
