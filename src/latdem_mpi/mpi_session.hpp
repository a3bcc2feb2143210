#pragma once
// MPI for the command line and the Python module: initialised only in a
// process that mpirun (or another MPI launcher) started, so that `latdem run`
// alone starts as fast as ever; finalised at the end.
namespace latdem::mpi {

class Session {
 public:
  Session(int& argc, char**& argv);
  /// Without the command line (the Python module): MPI that another library
  /// (mpi4py) initialised is used as it is, and left to it to finalise.
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Whether a launcher started this process (and MPI is initialised).
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] int rank() const { return rank_; }
  [[nodiscard]] int size() const { return size_; }
  /// Rank 0's `mine`, on every rank (collective).
  [[nodiscard]] bool agree(bool mine) const;
  /// Whether every rank's `ok` is true (collective).
  [[nodiscard]] bool all(bool ok) const;
  /// Ends every rank of the job with `status`.
  [[noreturn]] void abort(int status) const;

 private:
  void start(int* argc, char*** argv);

  bool active_ = false;
  bool owned_ = false;  ///< initialised here, so finalised here
  int rank_ = 0, size_ = 1;
};

/// Whether the environment says an MPI launcher started this process.
bool launched_by_mpi();

}  // namespace latdem::mpi
