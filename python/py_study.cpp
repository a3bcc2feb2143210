// latdem.study: one case run for each of a list of overrides, the runs
// spread over the cores (each on one thread, so the results are those of a
// single run), their summaries returned as one table.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <thread>

#include "latdem_io/run/case_run.hpp"
#include "py_case.hpp"
#include "py_values.hpp"

namespace latdem::python {
namespace {

struct StudyResult {
  nlohmann::json summary;
  std::vector<std::string> columns;
  std::vector<double> rows;
  std::exception_ptr error;
};

/// Runs one case to its end; stops early (with a partial summary) when `stop` is set.
void run_one(const io::CaseSpec& spec, bool one_thread, bool keep_history, const std::atomic<bool>& stop,
             StudyResult& out) {
  try {
    io::BuiltCase built = io::build_case(spec);
    if (one_thread) built.setup.parallel_from_particles = std::numeric_limits<std::size_t>::max();
    io::CaseRun run(
        spec, std::move(built),
        {.dir = {}, .keep_history = keep_history, .resume = nullptr, .domain = nullptr, .writes_shared_files = true});
    const auto start = std::chrono::steady_clock::now();
    while (run.simulation().steps_done() < run.planned_steps() && !stop.load(std::memory_order_relaxed)) run.step();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const bool done = run.simulation().steps_done() >= run.planned_steps();
    out.summary = run.summary(done ? "completed" : "interrupted", seconds);
    out.columns = run.history_columns();
    out.rows = run.history_rows();
  } catch (...) {
    out.error = std::current_exception();
  }
}

/// Nested objects as dotted keys, with lists of up to 3 numbers as .0 .1 .2
/// (a position); longer lists and lists of objects stay in the summaries.
void flatten(const nlohmann::json& j, const std::string& prefix, std::map<std::string, nlohmann::json>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else if (j.is_array()) {
    if (j.size() > 3 || !std::all_of(j.begin(), j.end(), [](const auto& v) { return v.is_number(); })) return;
    for (std::size_t k = 0; k < j.size(); ++k) out[prefix + "." + std::to_string(k)] = j[k];
  } else {
    out[prefix] = j;
  }
}

py::dict study(py::object base, const std::vector<std::vector<std::string>>& overrides, unsigned threads,
               bool history) {
  const PyCase c = py::isinstance<PyCase>(base) ? base.cast<PyCase>()
                                                : py::module_::import("latdem").attr("load_case")(base).cast<PyCase>();
  if (!c.load_hooks.empty())
    throw py::value_error("study: a case with add_load hooks cannot run in a study (its runs step without Python)");
  // Every case is checked before anything runs: a bad override raises at once.
  std::vector<io::CaseSpec> specs;
  for (const auto& o : overrides) {
    std::vector<std::string> all = c.overrides;
    all.insert(all.end(), o.begin(), o.end());
    specs.push_back(PyCase::parse(c.text, c.name, all).spec);
  }
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(specs.size(), 1)));
  std::vector<StudyResult> results(specs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::atomic<unsigned> running{threads};
  {
    std::vector<std::jthread> workers;
    for (unsigned w = 0; w < threads; ++w) {
      workers.emplace_back([&] {
        for (std::size_t k; (k = next.fetch_add(1)) < specs.size() && !stop.load();)
          run_one(specs[k], threads > 1, history, stop, results[k]);
        running.fetch_sub(1);
      });
    }
    // The main thread waits with the GIL released, looking at Ctrl-C every 50 ms.
    while (running.load() > 0) {
      {
        py::gil_scoped_release release;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      if (PyErr_CheckSignals() != 0) {
        stop.store(true);
        {
          py::gil_scoped_release release;
          workers.clear();  // joins
        }
        throw py::error_already_set();
      }
    }
  }
  for (const StudyResult& r : results)
    if (r.error) std::rethrow_exception(r.error);

  std::vector<std::map<std::string, nlohmann::json>> flat(results.size());
  std::vector<std::string> keys;  // in first-seen order
  for (std::size_t k = 0; k < results.size(); ++k) {
    flatten(results[k].summary, "", flat[k]);
    for (const auto& [key, v] : flat[k])
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) keys.push_back(key);
  }
  py::dict table;
  table["overrides"] = overrides;
  for (const std::string& key : keys) {
    bool numeric = true;
    for (const auto& f : flat)
      if (const auto v = f.find(key); v != f.end() && !v->second.is_number() && !v->second.is_null()) numeric = false;
    if (numeric) {
      py::array_t<double> column(static_cast<py::ssize_t>(flat.size()));
      auto w = column.mutable_unchecked<1>();
      for (std::size_t k = 0; k < flat.size(); ++k) {
        const auto v = flat[k].find(key);
        w(static_cast<py::ssize_t>(k)) =
            v != flat[k].end() && v->second.is_number() ? v->second.get<double>() : std::nan("");
      }
      table[py::str(key)] = column;
    } else {
      py::list column;
      for (const auto& f : flat) {
        const auto v = f.find(key);
        column.append(v != f.end() ? to_python(v->second) : py::none());
      }
      table[py::str(key)] = column;
    }
  }
  py::list summaries, histories;
  for (const StudyResult& r : results) {
    summaries.append(to_python(r.summary));
    if (history) histories.append(columns_of(r.columns, r.rows));
  }
  table["summary"] = summaries;
  if (history) table["history"] = histories;
  return table;
}

}  // namespace

void bind_study(py::module_& m) {
  m.def("study", &study, py::arg("case"), py::arg("overrides"), py::arg("threads") = 0, py::arg("history") = false,
        "Runs `case` (a Case or a case file) once per list of --set overrides, on `threads` cores (0: all), each "
        "run on one thread. Returns {'overrides': ..., <summary key>: one value per run, ..., 'summary': [dict], "
        "and with history=True 'history': [{column: array}]}. Every case is checked before any runs.");
}

}  // namespace latdem::python
