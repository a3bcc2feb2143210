#pragma once
// The ranks a run is shared among, and what a run asks of them before and
// after it steps: how each builds the case, which checkpoint a resume takes,
// the part of the lattice each steps, who prepares the result folder, and
// what the run says about them. The command line and the Python module ask
// the same questions whether or not they were built with MPI; this class
// answers them for one process, latdem_mpi's DistributedRun for the ranks of
// an MPI job.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "latdem_io/run/checkpoint.hpp"
#include "latdem_io/run/run_case.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

class Ranks {
 public:
  virtual ~Ranks() = default;

  [[nodiscard]] virtual int rank() const { return 0; }
  [[nodiscard]] virtual int ranks() const { return 1; }
  /// The case as this rank builds it.
  [[nodiscard]] virtual BuiltCase build(const CaseSpec& spec) const { return build_case(spec); }
  /// The newest good checkpoint of the run folder `dir` (std::runtime_error when there is none).
  [[nodiscard]] virtual LoadedCheckpoint load_checkpoint(const std::filesystem::path& dir, std::uint64_t case_hash,
                                                         const BuiltCase& built) const;
  /// Gives this rank its part of the run in `options` (its domain, whether
  /// it writes the shared files, the ranks' agreement) and `built` the
  /// notices of a run over ranks; returns the setup block's lines about the
  /// ranks (none for one process).
  [[nodiscard]] virtual std::string distribute(const CaseSpec& spec, BuiltCase& built, RunOptions& options);
  /// Prepares the result folder of a run that does not resume (prepare_output_dir).
  virtual void prepare_output_dir(const std::filesystem::path& dir) const;
  /// After the run: a line on where the ranks' time went (none for one process).
  [[nodiscard]] virtual std::string time_report(const nlohmann::json& summary);
};

}  // namespace latdem::io
