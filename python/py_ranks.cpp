#include "py_ranks.hpp"

#ifdef LATDEM_WITH_MPI
#include "latdem_mpi/distributed_run.hpp"
#include "latdem_mpi/mpi_session.hpp"
#endif

namespace latdem::python {

std::unique_ptr<io::Ranks> run_ranks() {
#ifdef LATDEM_WITH_MPI
  // Finalised by its destructor at exit, after Python has let go of every run.
  static const mpi::Session session;
  // Every rank returns the breaks and the summary: on an irregular lattice's windows each places them.
  if (session.active()) return std::make_unique<mpi::DistributedRun>(session, io::BreakPlaces::every_rank);
#endif
  return std::make_unique<io::Ranks>();
}

}  // namespace latdem::python
