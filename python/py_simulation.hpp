#pragma once
// A run in Python: the command line's run driver (io::CaseRun), stepped with
// the GIL released, its load hooks sampled per history interval and its
// breaks handed to a callback as they happen. Under mpirun it runs over the
// job's ranks as `mpirun latdem run` does (py_ranks.hpp).
#include <pybind11/pybind11.h>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "latdem_io/run/case_run.hpp"
#include "latdem_io/run/checkpoint.hpp"
#include "latdem_io/run/ranks.hpp"
#include "py_case.hpp"

namespace latdem::python {

namespace py = pybind11;

/// One break as breaks.csv writes it: when, which spring, between which
/// particles, where (the spring's reference midpoint), its force and energy.
struct BreakRecord {
  double time = 0.0;
  SpringId spring = 0;
  NodeId node_i = 0, node_j = 0;
  double x = 0.0, y = 0.0;
  double force = 0.0, energy = 0.0;
};

class PySimulation {
 public:
  PySimulation(const PyCase& c, const std::optional<std::string>& out, const std::optional<std::string>& resume);

  /// n steps; Ctrl-C stops them between steps (KeyboardInterrupt), the
  /// state that of the last step done.
  void step(std::int64_t n, const py::object& self);
  /// To the case's end or to the first step at or after `until`;
  /// callback(self) after every `every` steps.
  void run(std::optional<double> until, std::optional<std::int64_t> every, const py::object& callback,
           const py::object& self);
  void set_velocity(const std::string& nodes, std::pair<double, double> velocity);
  void set_break_callback(py::object callback) { break_callback_ = std::move(callback); }

  [[nodiscard]] const NodeSet& node_set(const std::string& name) const;
  [[nodiscard]] std::size_t wall_index(const std::string& name) const;
  [[nodiscard]] BreakRecord break_record(const SpringBreak& b) const;
  [[nodiscard]] py::dict summary();
  [[nodiscard]] std::string save_checkpoint(const std::optional<std::string>& path);

  Simulation& sim() { return run_->simulation(); }
  io::CaseRun& run() { return *run_; }
  [[nodiscard]] const io::Ranks& ranks() const { return *ranks_; }

 private:
  struct Hook {
    py::object factor;
    std::size_t load = 0;             ///< index among the simulation's loads
    std::int64_t valid_until = 0;     ///< the step its present table reaches
    std::optional<double> end_value;  ///< factor at valid_until's time
  };
  /// The step that ends the history interval starting at step n.
  [[nodiscard]] std::int64_t interval_end(std::int64_t n) const;
  /// The factor of hook h from step n to its interval's end.
  TimeFunction hook_table(Hook& h, std::int64_t n) const;
  void refresh_hooks();
  void deliver_breaks(const py::object& self);

  std::unique_ptr<io::Ranks> ranks_;      ///< outlives run_, which may step a domain of them
  std::optional<io::Checkpoint> resume_;  ///< outlives run_, which points to it
  std::unique_ptr<io::CaseRun> run_;
  std::filesystem::path dir_;
  bool writes_files_ = true;  ///< rank 0's, over MPI ranks
  std::int64_t history_every_ = 1, planned_steps_ = 0;
  double dt_ = 0.0;
  std::vector<Hook> hooks_;
  py::object break_callback_ = py::none();
  std::size_t breaks_delivered_ = 0;
  double seconds_ = 0.0;  ///< wall time spent stepping
};

/// Case.build.
std::unique_ptr<PySimulation> build_simulation(const PyCase& c, const std::optional<std::string>& out,
                                               const std::optional<std::string>& resume);

void bind_simulation(py::module_& m);

}  // namespace latdem::python
