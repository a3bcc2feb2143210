#pragma once
// Runs a built case and writes its result folder: history.csv, summary.json,
// resolved-case.toml, and VTU snapshots with PVD collections.
#include <atomic>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "latdem_io/run/case_run.hpp"

namespace latdem::io {

struct RunProgress {
  std::int64_t step = 0;
  std::int64_t steps = 0;
  double seconds = 0.0;  ///< wall time so far
};

struct Checkpoint;

struct RunOptions {
  /// Called about every 0.25 s of wall time (and at the end); may be empty.
  std::function<void(const RunProgress&)> progress;
  /// Checkpoint every so many steps (0: never) and/or every so many seconds of wall time (0: never).
  std::int64_t checkpoint_every = 0;
  double checkpoint_seconds = 0.0;
  /// Continue from this checkpoint instead of t = 0 (the folder's files are cut back to it).
  const Checkpoint* resume = nullptr;
  /// Set (by a signal handler) to stop after the current step with a checkpoint.
  const std::atomic<bool>* stop_requested = nullptr;
  /// A run over MPI ranks (latdem_mpi): the part of the lattice this rank
  /// steps; null: one process.
  std::shared_ptr<StepDomain> domain;
  /// Whether this process writes the result folder (rank 0 of a distributed run).
  bool writes_files = true;
  /// Rank 0's value of a decision every rank must take alike (stop, a
  /// checkpoint by wall time); empty: this process's own.
  std::function<bool(bool)> agree;
};

/// Checks that `dir` may receive results: it does not exist, is empty, or
/// holds an earlier latdem run (a resolved-case.toml), whose result files are
/// replaced. Anything else would overwrite a user's files: CaseError. The
/// folder is created, and its writability checked, here.
void prepare_output_dir(const std::filesystem::path& dir);

/// The same rule for any kind of result folder: `marker` is the file that
/// shows latdem made it, `outputs` the names it replaces.
void prepare_output_dir(const std::filesystem::path& dir, const std::string& marker,
                        const std::vector<std::string>& outputs);

/// Runs the case to its last step and writes every output; returns the summary it wrote.
nlohmann::json run_case(const CaseSpec& spec, BuiltCase built, const RunOptions& options = {});

/// Names of the files a run writes in its folder (for replacing an earlier run).
const std::vector<std::string>& run_output_names();

}  // namespace latdem::io
