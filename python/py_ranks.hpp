#pragma once
// The ranks a run from Python is shared among: where the module was built
// with MPI and mpirun started this Python, those of mpirun's job (the
// command line's run over ranks, latdem_mpi/distributed_run.hpp), else this
// process alone.
#include <memory>

#include "latdem_io/run/ranks.hpp"

namespace latdem::python {

/// For one run: MPI is initialised at the first call under mpirun, and
/// finalised when Python exits.
[[nodiscard]] std::unique_ptr<io::Ranks> run_ranks();

}  // namespace latdem::python
