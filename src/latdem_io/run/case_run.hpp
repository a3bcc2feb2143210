#pragma once
// A built case being run, with everything the run keeps beside the engine's
// state: the history rows, the time averages of the probes and reactions,
// the fracture and crack records, the VTU snapshots, checkpoints and the
// summary. The command line (run_case.hpp) and the Python module both step
// it, so a run from either gives the same rows, files and summary, bit for
// bit. With no folder it writes nothing and keeps the history in memory.
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

struct Checkpoint;

/// The run's state stopped being finite or bounded (exit status 3).
class BlowUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// history.csv's columns: step and time, each probe's displacement, each
/// wall's reaction, the energy accounts, and with rupture its three.
std::vector<std::string> history_columns(const BuiltCase& built, const Simulation& sim);

class CaseRun {
 public:
  struct Options {
    /// The result folder (prepared by prepare_output_dir); empty: no files.
    std::filesystem::path dir;
    /// Keep every history row in memory (history_rows()), and in checkpoints.
    bool keep_history = false;
    /// Continue from this checkpoint instead of t = 0 (the folder's files are cut back to it).
    const Checkpoint* resume = nullptr;
    /// The part of the lattice this process steps in a run over MPI ranks; null: all of it.
    std::shared_ptr<StepDomain> domain;
    /// Whether this process writes the folder's files (all but rank 0 of a
    /// run over MPI ranks write only their pieces of the snapshots).
    bool writes_shared_files = true;
    /// Sequentially linear analysis factorises the stiffness from scratch
    /// each event instead of updating it: the same events to round-off,
    /// slower (bench/statics.py measures what the update saves).
    bool refactor_each_event = false;
  };

  /// `built.setup` moves into the simulation; the spec is copied.
  CaseRun(const CaseSpec& spec, BuiltCase built, const Options& options);
  ~CaseRun();
  CaseRun(const CaseRun&) = delete;
  CaseRun& operator=(const CaseRun&) = delete;

  /// One step and its bookkeeping: averages, breaks, the bound check, and on
  /// history steps (every history_every-th, and the planned last) a history
  /// row; VTU snapshots at their steps. Throws BlowUpError (writing
  /// blowup.json and a last snapshot into the folder) when the state is no
  /// longer finite or bounded.
  void step();

  [[nodiscard]] Simulation& simulation() { return sim_; }
  [[nodiscard]] const Simulation& simulation() const { return sim_; }
  [[nodiscard]] const BuiltCase& built() const { return built_; }
  [[nodiscard]] std::int64_t planned_steps() const { return built_.steps; }
  [[nodiscard]] const std::vector<std::string>& history_columns() const { return columns_; }
  /// solver = "static": the wall time its solves took, s (its "run": the
  /// equilibrium in build_case, the events of a sequentially linear one here).
  [[nodiscard]] double static_solve_seconds() const { return static_seconds_; }
  /// Sequentially linear analysis: its steps are its events (step() breaks
  /// one spring), and it writes no checkpoint.
  [[nodiscard]] bool steps_are_events() const { return sla_ != nullptr; }
  /// Sequentially linear analysis: how often the stiffness was factorised
  /// from scratch, and updated by a break instead.
  [[nodiscard]] std::size_t factorisations() const;
  [[nodiscard]] std::size_t factor_updates() const;
  /// The history rows so far, row after row (keep_history only).
  [[nodiscard]] const std::vector<double>& history_rows() const { return rows_; }

  /// The full state, the folder's files made durable first; over MPI ranks,
  /// what rank 0 writes and this rank's piece (Checkpoint::piece).
  [[nodiscard]] Checkpoint checkpoint();
  /// Why the run has failed and may end now ([stop]: its load fell below a
  /// fraction of its peak, N springs broke, cracks span the specimen), or
  /// nothing. Looked at by step(); the same on every MPI rank.
  [[nodiscard]] const std::optional<std::string>& stop_reason() const { return stop_reason_; }
  /// Ends a run that a [stop] ended before its planned last step: the
  /// history row and VTU snapshot of the last step, where it had none.
  void finish_early();

  /// The summary (summary.json's content) now; with a folder it also
  /// writes crack.csv for a run with rupture.
  [[nodiscard]] nlohmann::json summary(const std::string& status, double seconds);

 private:
  void write_history_row();
  /// solver = "static": the lattice's equilibrium at the planned end time
  /// (static_equilibrium.hpp) as the run's last state, at rest: its forces,
  /// reactions and elastic energy, the walls' and loads' work equal to it
  /// (Clapeyron: brought in slowly, they do the work the lattice stores),
  /// the history row and the snapshot of the end; the time averages are
  /// the end's values. build_case solves it (refusing walls that leave
  /// the lattice free before anything is written); the constructor calls
  /// this: a static run's steps are done once it is built.
  void solve_static();
  /// solver = "static" with [fracture]: sequentially linear analysis
  /// (docs/statics.md), whose steps are its events. begin_ factorises the
  /// stiffness at the end time's load (factor 1); each next_event scales the
  /// load to the least capacity over tension among the intact springs,
  /// records that branch's peak (a history row, its step the event's number,
  /// its time the load path's length in end times), breaks the spring there
  /// and solves again (an update of the factor), or sets stop_reason_ where
  /// a [stop] is met or the lattice is apart.
  void begin_sequentially_linear();
  void next_event();
  /// Sets stop_reason_ when a [stop] condition is met (history_step: a step with a row).
  void look_for_failure(bool history_step);
  /// Whether the specimen is in two rigid pieces or more, each of >= 1 % of its triangles.
  [[nodiscard]] bool specimen_in_pieces() const;

  CaseSpec spec_;
  BuiltCase built_;
  std::string resolved_;  ///< of built_ before its setup moves into sim_
  Simulation sim_;
  std::filesystem::path dir_;        ///< where the shared files go; empty on ranks that write none
  std::filesystem::path piece_dir_;  ///< where this process's snapshot pieces go
  std::shared_ptr<StepDomain> domain_;
  bool keep_history_;
  bool refactor_each_event_;
  const Checkpoint* resume_;
  std::uint64_t case_hash_ = 0;
  std::vector<std::string> columns_;
  std::vector<double> rows_, row_, observed_;
  std::int64_t last_row_step_ = -1;
  std::optional<std::string> stop_reason_;
  std::size_t stop_wall_ = 0;                   ///< [stop]'s load wall, an index of sim_.walls()
  std::vector<std::uint8_t> initially_broken_;  ///< stop.crack_spans: the springs broken at t = 0
  std::size_t breaks_looked_at_ = 0;            ///< stop.crack_spans: the breaks when it last looked
  struct SequentiallyLinear;
  std::unique_ptr<SequentiallyLinear> sla_;
  double static_seconds_ = 0.0;  ///< solver = "static": the wall time of its solves, s
  struct Records;                ///< averages, history file, fracture, snapshots
  std::unique_ptr<Records> records_;
};

}  // namespace latdem::io
