#include "py_simulation.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/output/atomic_file.hpp"
#include "latdem_io/output/fracture_output.hpp"
#include "latdem_io/output/output_files.hpp"
#include "latdem_io/run/run_case.hpp"
#include "py_ranks.hpp"
#include "py_values.hpp"

namespace latdem::python {

namespace fs = std::filesystem;

namespace {

/// "a, b, c": the names a lookup could have meant, for its error.
template <class Range, class Name>
std::string names_of(const Range& items, Name name) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + name(item);
  return out;
}

std::string node_set_names(const std::map<std::string, NodeSet>& sets) {
  return names_of(sets, [](const auto& entry) { return entry.first; });
}

/// How many steps run with the GIL released before Ctrl-C is looked at:
/// a few milliseconds on the paper's plate.
constexpr std::int64_t kStepsBetweenSignalChecks = 64;

/// The checkpoint a run resumes from: a checkpoint file, or the newest good
/// one of a run folder; refused unless the case is the one that wrote it.
io::Checkpoint read_resume(const fs::path& from, std::uint64_t case_hash) {
  if (fs::is_directory(from)) return io::load_newest_checkpoint(from, case_hash).checkpoint;
  std::ifstream in(from, std::ios::binary);
  if (!in) throw py::value_error("resume: cannot read '" + from.string() + "'");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  io::Checkpoint c;
  try {
    c = io::decode_checkpoint(bytes.data(), bytes.size());
  } catch (const std::runtime_error& e) {
    throw py::value_error("resume: '" + from.string() + "': " + e.what());
  }
  if (c.case_hash != case_hash)
    throw py::value_error("resume: '" + from.string() +
                          "' was written by another case (its resolved case differs from this one's)");
  return c;
}

}  // namespace

PySimulation::PySimulation(const PyCase& c, const std::optional<std::string>& out,
                           const std::optional<std::string>& resume)
    : ranks_(run_ranks()) {
  // Each rank holds its part of the state alone; what a script changes or
  // saves of it from outside the run is not shared among them yet.
  if (ranks_->ranks() > 1 && (resume || !c.load_hooks.empty())) {
    throw py::value_error(std::string(resume ? "resume" : "add_load") + ": not in a run over MPI ranks yet (" +
                          std::to_string(ranks_->ranks()) + " here): run it without mpirun");
  }
  // As `latdem run --out` does: the folder given is the run's output.dir
  // (resolved-case.toml says so, and the checkpoints' case hash covers it).
  io::CaseSpec spec = c.spec;
  if (resume && fs::is_directory(*resume)) {
    spec.output_dir = *resume;
  } else if (out) {
    spec.output_dir = *out;
  }
  // Building a lattice of millions takes seconds: other Python threads run meanwhile.
  io::BuiltCase built = [&] {
    py::gil_scoped_release release;
    return ranks_->build(spec);
  }();
  history_every_ = built.history_every;
  planned_steps_ = built.steps;
  dt_ = built.setup.dt;
  if (resume) {
    const std::string resolved = io::resolved_case_toml(spec, built);
    resume_ = read_resume(*resume, io::fnv1a64(resolved.data(), resolved.size()));
    // A run folder's checkpoint continues that folder's files.
    if (fs::is_directory(*resume)) {
      if (out && fs::weakly_canonical(*out) != fs::weakly_canonical(*resume))
        throw py::value_error("resume from a run folder continues its files: leave out `out`, or give the same folder");
      dir_ = *resume;
    } else if (out) {
      dir_ = *out;
    }
  } else if (out) {
    dir_ = *out;
    ranks_->prepare_output_dir(dir_);
  }
  // The hooks' loads go after the case's, their first pieces in place before
  // the simulation sums its forces at the start.
  const std::int64_t start = resume_ ? resume_->simulation.steps : 0;
  for (const LoadHook& h : c.load_hooks) {
    const auto set = built.node_sets.find(h.nodes);
    if (set == built.node_sets.end()) {
      throw py::value_error("add_load: no node set named '" + h.nodes +
                            "'; the case's: " + node_set_names(built.node_sets));
    }
    Hook hook{h.factor, built.setup.loads.size(), 0, std::nullopt};
    NodalLoad load{h.name, set->second, h.force, hook_table(hook, start), {}, {}, 0};
    built.setup.loads.push_back(std::move(load));
    hooks_.push_back(std::move(hook));
  }
  io::RunOptions ranks_part;
  (void)ranks_->distribute(spec, built, ranks_part);  // the setup block's lines about the ranks: the CLI's
  writes_files_ = ranks_part.writes_files;
  run_ = std::make_unique<io::CaseRun>(spec, std::move(built),
                                       io::CaseRun::Options{.dir = dir_,
                                                            .keep_history = true,
                                                            .resume = resume_ ? &*resume_ : nullptr,
                                                            .domain = ranks_part.domain,
                                                            .writes_shared_files = writes_files_});
  breaks_delivered_ = sim().breaks().size();
}

std::int64_t PySimulation::interval_end(std::int64_t n) const {
  const std::int64_t next = (n / history_every_ + 1) * history_every_;
  return n < planned_steps_ && next > planned_steps_ ? planned_steps_ : next;
}

TimeFunction PySimulation::hook_table(Hook& h, std::int64_t n) const {
  const auto sample = [&](std::int64_t step) {
    const double t = static_cast<double>(step) * dt_;  // as Simulation::time() is
    const double v = py::cast<double>(h.factor(t));
    if (!std::isfinite(v))
      throw py::value_error("add_load: factor(" + py::repr(py::float_(t)).cast<std::string>() +
                            ") = " + py::repr(py::float_(v)).cast<std::string>() + " is not finite");
    return v;
  };
  const std::int64_t end = interval_end(n);
  const double v0 = h.end_value && h.valid_until == n ? *h.end_value : sample(n);
  const double v1 = sample(end);
  h.valid_until = end;
  h.end_value = v1;
  return TimeFunction::table({static_cast<double>(n) * dt_, static_cast<double>(end) * dt_}, {v0, v1});
}

void PySimulation::refresh_hooks() {
  const std::int64_t n = sim().steps_done();
  for (Hook& h : hooks_)
    if (n >= h.valid_until) sim().set_load_factor(h.load, hook_table(h, n));
}

BreakRecord PySimulation::break_record(const SpringBreak& b) const {
  // A rank holding its window names the spring and its ends by the whole lattice's ids, as breaks.csv does
  // (on an irregular lattice's windows rank 0 alone holds their places: the others' are NaN).
  const io::WholeLattice whole = io::whole_lattice(run_->built());
  const io::SpringPlace at = io::spring_place(run_->simulation(), whole, b.spring);
  return {b.time,  b.spring, static_cast<NodeId>(at.i), static_cast<NodeId>(at.j), at.midpoint.x, at.midpoint.y,
          b.force, b.energy};
}

void PySimulation::deliver_breaks(const py::object& self) {
  const auto& breaks = sim().breaks();
  while (breaks_delivered_ < breaks.size()) {
    const BreakRecord b = break_record(breaks[breaks_delivered_++]);
    if (!break_callback_.is_none()) break_callback_(self, b);
  }
}

void PySimulation::step(std::int64_t n, const py::object& self) {
  if (n < 0) throw py::value_error("step(n): n must be >= 0");
  const bool watch_breaks = !break_callback_.is_none();
  // [stop] ends the stepping once, where it is met; stepping on after it is the caller's choice.
  const bool stopped_before = run_->stop_reason().has_value();
  const auto stops_now = [&] { return !stopped_before && run_->stop_reason().has_value(); };
  while (n > 0 && !stops_now()) {
    refresh_hooks();
    std::int64_t chunk = std::min(n, kStepsBetweenSignalChecks);
    for (const Hook& h : hooks_) chunk = std::min(chunk, h.valid_until - sim().steps_done());
    std::int64_t done = 0;
    {
      py::gil_scoped_release release;
      const auto start = std::chrono::steady_clock::now();
      const std::size_t breaks_before = sim().breaks().size();
      // Stops after a step that broke springs, so the callback sees the state they broke in.
      while (done < chunk && !(watch_breaks && sim().breaks().size() > breaks_before) && !stops_now()) {
        run_->step();
        ++done;
      }
      if (stops_now()) run_->finish_early();
      seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    n -= done;
    deliver_breaks(self);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
}

void PySimulation::run(std::optional<double> until, std::optional<std::int64_t> every, const py::object& callback,
                       const py::object& self) {
  std::int64_t end = planned_steps_;
  if (until) {
    if (!(*until >= 0.0) || !std::isfinite(*until)) throw py::value_error("run(until=t): t must be finite and >= 0");
    end = static_cast<std::int64_t>(std::ceil(*until / dt_));
  }
  if (every && *every < 1) throw py::value_error("run(every=n): n must be >= 1");
  if (!callback.is_none() && !every) throw py::value_error("run(callback=f) needs every=n (steps)");
  const bool stopped_before = run_->stop_reason().has_value();
  while (sim().steps_done() < end && (stopped_before || !run_->stop_reason())) {
    const std::int64_t n = every ? std::min(*every, end - sim().steps_done()) : end - sim().steps_done();
    step(n, self);
    if (!callback.is_none()) callback(self);
  }
  // A run folder is complete at the planned end or a [stop], as the command line leaves it.
  if (!dir_.empty() && (sim().steps_done() >= planned_steps_ || run_->stop_reason())) (void)summary();
}

void PySimulation::set_velocity(const std::string& nodes, std::pair<double, double> velocity) {
  if (!std::isfinite(velocity.first) || !std::isfinite(velocity.second))
    throw py::value_error("set_velocity: the velocity must be finite");
  const NodeSet& set = node_set(nodes);
  const auto v = sim().mutable_velocity();
  for (const NodeId n : set) {
    const Vec2 free = sim().free_components(n);
    v[n] = {free.x != 0.0 ? velocity.first : v[n].x, free.y != 0.0 ? velocity.second : v[n].y};
  }
  sim().refresh();
}

const NodeSet& PySimulation::node_set(const std::string& name) const {
  const auto& sets = run_->built().node_sets;
  const auto found = sets.find(name);
  if (found != sets.end()) return found->second;
  throw py::key_error("no node set named '" + name + "'; the case's: " + node_set_names(sets));
}

std::size_t PySimulation::wall_index(const std::string& name) const {
  const auto& walls = run_->simulation().walls();
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].name == name) return w;
  throw py::key_error("no wall named '" + name +
                      "'; the case's walls: " + names_of(walls, [](const RigidWall& w) { return w.name; }));
}

py::dict PySimulation::summary() {
  const std::string status = run_->stop_reason()                    ? "stopped"
                             : sim().steps_done() >= planned_steps_ ? "completed"
                                                                    : "partial";
  const nlohmann::json s = run_->summary(status, seconds_);
  if (!dir_.empty() && writes_files_) io::write_file_atomically(dir_ / io::output_files::summary, s.dump(2) + "\n");
  return to_python(s).cast<py::dict>();
}

std::string PySimulation::save_checkpoint(const std::optional<std::string>& path) {
  if (ranks_->ranks() > 1)
    throw py::value_error("save_checkpoint(): not in a run over MPI ranks yet: run it without mpirun");
  const io::Checkpoint c = run_->checkpoint();
  if (path) {
    const std::vector<std::uint8_t> bytes = io::encode_checkpoint(c);
    io::write_file_atomically(*path, std::string(bytes.begin(), bytes.end()));
    return *path;
  }
  if (dir_.empty()) throw py::value_error("save_checkpoint(): give a path; this run writes no folder (build(out=...))");
  return io::write_checkpoint(dir_, c).string();
}

std::unique_ptr<PySimulation> build_simulation(const PyCase& c, const std::optional<std::string>& out,
                                               const std::optional<std::string>& resume) {
  return std::make_unique<PySimulation>(c, out, resume);
}

namespace {

Simulation& sim_of(py::object& self) {
  return self.cast<PySimulation&>().sim();
}

}  // namespace

void bind_simulation(py::module_& m) {
  py::class_<BreakRecord>(m, "Break", "A spring break, as breaks.csv writes it.")
      .def_readonly("time", &BreakRecord::time, "s")
      .def_readonly("spring", &BreakRecord::spring)
      .def_readonly("node_i", &BreakRecord::node_i)
      .def_readonly("node_j", &BreakRecord::node_j)
      .def_readonly("x", &BreakRecord::x, "the spring's reference midpoint, m")
      .def_readonly("y", &BreakRecord::y, "m")
      .def_readonly("force", &BreakRecord::force, "N")
      .def_readonly("energy", &BreakRecord::energy, "J")
      .def("__repr__", [](const BreakRecord& b) {
        return "Break(time=" + py::repr(py::float_(b.time)).cast<std::string>() +
               ", spring=" + std::to_string(b.spring) + ", x=" + py::repr(py::float_(b.x)).cast<std::string>() +
               ", y=" + py::repr(py::float_(b.y)).cast<std::string>() + ")";
      });

  py::class_<PySimulation>(m, "Simulation", "A run: velocity-Verlet steps of the built case.")
      .def("__repr__",
           [](PySimulation& s) {
             return "<latdem.Simulation: " + std::to_string(s.sim().model().node_count()) + " particles, step " +
                    std::to_string(s.sim().steps_done()) + " of " + std::to_string(s.run().planned_steps()) +
                    ", t = " + py::repr(py::float_(s.sim().time())).cast<std::string>() + " s>";
           })
      .def(
          "step", [](py::object self, std::int64_t n) { self.cast<PySimulation&>().step(n, self); }, py::arg("n") = 1,
          "n steps (in a sequentially linear analysis, n events), the GIL released; Ctrl-C raises KeyboardInterrupt "
          "between steps.")
      .def(
          "next_event",
          [](py::object self) {
            PySimulation& s = self.cast<PySimulation&>();
            if (!s.run().steps_are_events())
              throw py::value_error(
                  "next_event(): not a sequentially linear analysis (solver = \"static\" with [fracture]); use step()");
            s.step(1, self);
          },
          "Sequentially linear analysis: the next event (the load scaled to the next break, the spring broken, "
          "solved again); the same as step(1) there.")
      .def(
          "run",
          [](py::object self, std::optional<double> until, std::optional<std::int64_t> every, py::object callback) {
            self.cast<PySimulation&>().run(until, every, callback, self);
          },
          py::arg("until") = py::none(), py::arg("every") = py::none(), py::arg("callback") = py::none(),
          "Steps to the case's end or to `until` (s); callback(sim) after every `every` steps.")
      .def("on_break", &PySimulation::set_break_callback, py::arg("callback"),
           "callback(sim, brk) after the step in which each spring breaks, brk a latdem.Break; None stops it.")
      .def("set_velocity", &PySimulation::set_velocity, py::arg("nodes"), py::arg("velocity"),
           "Sets the velocity (vx, vy) of a node set's free components, m/s.")
      .def(
          "node_set",
          [](PySimulation& s, const std::string& name) {
            const NodeSet& set = s.node_set(name);
            return py::array_t<NodeId>(static_cast<py::ssize_t>(set.size()), set.data());
          },
          py::arg("name"), "The particles of a node set (built-in or the case's), as ids.")
      .def_property_readonly("node_sets",
                             [](PySimulation& s) {
                               std::vector<std::string> names;
                               for (const auto& [k, v] : s.run().built().node_sets) names.push_back(k);
                               return names;
                             })
      .def(
          "history", [](PySimulation& s) { return columns_of(s.run().history_columns(), s.run().history_rows()); },
          "history.csv so far as {column: numpy array}: a row per history step.")
      .def_property_readonly("history_columns", [](PySimulation& s) { return s.run().history_columns(); })
      .def("summary", &PySimulation::summary,
           "summary.json's content now, as a dict (status 'completed' or 'partial'); with a folder, also written "
           "there.")
      .def("save_checkpoint", &PySimulation::save_checkpoint, py::arg("path") = py::none(),
           "Writes the full state to `path` (or the run folder's checkpoints/); Case.build(resume=...) continues "
           "it bitwise. Returns the file's path.")
      .def_property_readonly(
          "breaks",
          [](PySimulation& s) {
            std::vector<BreakRecord> rows;
            for (const SpringBreak& b : s.sim().breaks()) rows.push_back(s.break_record(b));
            return rows;
          },
          "Every break so far, in time order.")
      .def_property_readonly("time", [](PySimulation& s) { return s.sim().time(); })
      .def_property_readonly("dt", [](PySimulation& s) { return s.sim().dt(); })
      .def_property_readonly("steps_done", [](PySimulation& s) { return s.sim().steps_done(); })
      .def_property_readonly("planned_steps", [](PySimulation& s) { return s.run().planned_steps(); })
      .def_property_readonly("stop_reason", [](PySimulation& s) { return s.run().stop_reason(); })
      .def_property_readonly("particle_count", [](PySimulation& s) { return s.sim().model().node_count(); })
      .def_property_readonly("spring_count", [](PySimulation& s) { return s.sim().model().springs.size(); })
      .def_property_readonly("walls",
                             [](PySimulation& s) {
                               std::vector<std::string> names;
                               for (const auto& w : s.sim().walls()) names.push_back(w.name);
                               return names;
                             })
      .def(
          "wall_reaction",
          [](PySimulation& s, const std::string& name) {
            const Vec2 r = s.sim().wall_reaction(s.wall_index(name));
            return py::make_tuple(r.x, r.y);
          },
          py::arg("name"), "The springs' force on the wall's particles (Rx, Ry), N.")
      .def("kinetic_energy", [](PySimulation& s) { return s.sim().kinetic_energy(); })
      .def("elastic_energy", [](PySimulation& s) { return s.sim().elastic_energy(); })
      .def_property_readonly("external_work", [](PySimulation& s) { return s.sim().external_work(); })
      .def_property_readonly("fracture_energy", [](PySimulation& s) { return s.sim().fracture_energy(); })
      .def_property_readonly("broken_count", [](PySimulation& s) { return s.sim().broken_count(); })
      // Views of the engine's arrays: no copy, read-only, valid while the Simulation lives.
      .def_property_readonly("displacement", [](py::object self) { return vectors(sim_of(self).displacement(), self); })
      .def_property_readonly("velocity", [](py::object self) { return vectors(sim_of(self).velocity(), self); })
      .def_property_readonly("force", [](py::object self) { return vectors(sim_of(self).force(), self); })
      .def_property_readonly("reference_position",
                             [](py::object self) { return vectors(sim_of(self).model().reference_position, self); })
      .def_property_readonly("mass", [](py::object self) { return values(sim_of(self).model().mass, self); })
      .def_property_readonly("spring_i",
                             [](py::object self) { return values(sim_of(self).model().springs.node_i, self); })
      .def_property_readonly("spring_j",
                             [](py::object self) { return values(sim_of(self).model().springs.node_j, self); })
      .def_property_readonly(
          "stiffness", [](py::object self) { return values(sim_of(self).model().springs.stiffness_normal, self); })
      .def_property_readonly("capacity",
                             [](py::object self) { return values(sim_of(self).model().springs.capacity, self); })
      .def_property_readonly("broken", [](py::object self) { return values(sim_of(self).broken(), self); })
      .def_property_readonly("damage", [](PySimulation& s) {
        // D per spring: 1 broken, 0 intact, in between where a spring softens (a copy).
        const std::size_t n = s.sim().model().springs.size();
        py::array_t<double> d(static_cast<py::ssize_t>(n));
        auto out = d.mutable_unchecked<1>();
        for (std::size_t e = 0; e < n; ++e)
          out(static_cast<py::ssize_t>(e)) = s.sim().spring_damage(static_cast<SpringId>(e));
        return d;
      });
}

}  // namespace latdem::python
