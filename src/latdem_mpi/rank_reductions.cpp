#include "latdem_mpi/rank_reductions.hpp"

#include <limits>
#include <stdexcept>
#include <vector>

namespace latdem::mpi {

io::RankReductions rank_reductions(MPI_Comm comm) {
  io::RankReductions r;
  MPI_Comm_rank(comm, &r.rank);
  MPI_Comm_size(comm, &r.ranks);
  r.max = [comm](double mine) {
    MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_DOUBLE, MPI_MAX, comm);
    return mine;
  };
  const auto reduce = [comm](MPI_Op op) {
    return [comm, op](std::uint64_t mine) {
      MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_UINT64_T, op, comm);
      return mine;
    };
  };
  r.min = reduce(MPI_MIN);
  r.sum = reduce(MPI_SUM);
  r.sum_below = [comm, rank = r.rank](std::uint64_t mine) {
    std::uint64_t below = 0;
    MPI_Exscan(&mine, &below, 1, MPI_UINT64_T, MPI_SUM, comm);
    return rank == 0 ? 0 : below;  // MPI leaves rank 0's undefined
  };
  r.broadcast = [comm, rank = r.rank](const std::string& mine, int root) {
    int size = rank == root ? static_cast<int>(mine.size()) : 0;
    MPI_Bcast(&size, 1, MPI_INT, root, comm);
    std::string text = rank == root ? mine : std::string(static_cast<std::size_t>(size), '\0');
    MPI_Bcast(text.data(), size, MPI_CHAR, root, comm);
    return text;
  };
  r.all_gather = [comm, ranks = r.ranks](std::span<const double> mine, std::vector<double>& all) {
    const auto count = [](std::size_t n) {
      if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw std::length_error("an MPI all-gather of more than 2^31 doubles");
      return static_cast<int>(n);
    };
    int own = count(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(ranks)), displacements(static_cast<std::size_t>(ranks));
    MPI_Allgather(&own, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    std::size_t total = 0;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      displacements[k] = count(total);
      total += static_cast<std::size_t>(counts[k]);
    }
    all.resize(total);
    MPI_Allgatherv(mine.data(), own, MPI_DOUBLE, all.data(), counts.data(), displacements.data(), MPI_DOUBLE, comm);
  };
  return r;
}

}  // namespace latdem::mpi
