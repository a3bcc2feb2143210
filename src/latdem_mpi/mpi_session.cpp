#include "latdem_mpi/mpi_session.hpp"

#include <mpi.h>

#include <cstdlib>

namespace latdem::mpi {

bool launched_by_mpi() {
  // Open MPI's mpirun, and PMI / PMIx launchers (srun, hydra).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

Session::Session(int& argc, char**& argv) {
  start(&argc, &argv);
}

Session::Session() {
  start(nullptr, nullptr);
}

void Session::start(int* argc, char*** argv) {
  if (!launched_by_mpi()) return;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised == 0) {
    // The step's OpenMP threads leave the messages to the main thread.
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    owned_ = true;
  }
  active_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  if (owned_) MPI_Finalize();
}

bool Session::agree(bool mine) const {
  if (!active_) return mine;
  int value = mine ? 1 : 0;
  MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return value != 0;
}

bool Session::all(bool ok) const {
  if (!active_) return ok;
  int value = ok ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return value != 0;
}

void Session::abort(int status) const {
  if (active_) MPI_Abort(MPI_COMM_WORLD, status);
  std::exit(status);
}

}  // namespace latdem::mpi
