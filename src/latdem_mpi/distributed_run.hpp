#pragma once
// A case run over the ranks of an MPI job (docs/parallel.md), for the command
// line and the Python module alike: each rank builds its window of the
// lattice where the case allows it, a resume takes the checkpoint the ranks
// agree on, each rank steps its slab through an MpiDomain, rank 0 prepares
// the result folder and writes the shared files, and the run says what the
// ranks hold before it and where their time went after it. On one rank it
// is the run of one process.
#include <memory>

#include "latdem_io/run/ranks.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "latdem_mpi/mpi_session.hpp"

namespace latdem::mpi {

class MpiDomain;

class DistributedRun : public io::Ranks {
 public:
  /// The ranks of `session`'s job (MPI_COMM_WORLD); `session` outlives this.
  /// `places`: which ranks place breaks on an irregular lattice's windows
  /// (the Python module's every rank returns them).
  explicit DistributedRun(const Session& session, io::BreakPlaces places = io::BreakPlaces::rank_zero)
      : session_(&session), places_(places) {}

  [[nodiscard]] int rank() const override { return session_->rank(); }
  [[nodiscard]] int ranks() const override { return session_->size(); }
  /// Over several ranks, this rank's window of the lattice
  /// (build_case_window) where the case allows it, else the whole lattice.
  [[nodiscard]] io::BuiltCase build(const io::CaseSpec& spec) const override;
  /// A rank holding its window reads only its window's part, and the ranks
  /// agree on one checkpoint: where one finds a piece it reads damaged, all
  /// go back to the one before it, and all say what the rank that went
  /// furthest back passed over.
  [[nodiscard]] io::LoadedCheckpoint load_checkpoint(const std::filesystem::path& dir, std::uint64_t case_hash,
                                                     const io::BuiltCase& built) const override;
  /// Over several ranks: this rank's MpiDomain (a CaseError naming
  /// "mpirun -np N" where the case cannot run over ranks), rank 0 the
  /// writer of the shared files and the one whose decisions all take, the
  /// notice of a case too small for its ranks; returns the "mpi" and
  /// "memory" lines. Collective.
  [[nodiscard]] std::string distribute(const io::CaseSpec& spec, io::BuiltCase& built,
                                       io::RunOptions& options) override;
  /// Rank 0 prepares the folder; every rank throws its CaseError where it could not. Collective.
  void prepare_output_dir(const std::filesystem::path& dir) const override;
  /// The domain's time report (MpiDomain::time_report), on every rank. Collective.
  [[nodiscard]] std::string time_report(const nlohmann::json& summary) override;

 private:
  const Session* session_;
  io::BreakPlaces places_;
  std::shared_ptr<MpiDomain> domain_;  ///< over several ranks, once distributed
};

}  // namespace latdem::mpi
