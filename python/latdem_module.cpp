// The Python module `latdem` (docs/python.md): cases loaded with the same
// checks and messages as the command line (a bad one raises
// latdem.CaseError naming its key, file and line), runs stepped by the
// command line's own driver with the GIL released and Ctrl-C turned into
// KeyboardInterrupt between steps, the state as numpy arrays that view the
// engine's memory, read-only, studies over both cores, and under mpirun
// runs over the job's ranks.
#include <omp.h>
#include <pybind11/pybind11.h>

#include <charconv>
#include <optional>
#include <string>

#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/run/case_run.hpp"
#include "py_case.hpp"
#include "py_ranks.hpp"
#include "py_simulation.hpp"

namespace py = pybind11;
using namespace latdem;

namespace latdem::python {
void bind_study(py::module_& m);
}

namespace {

/// "file:line" -> (file, line); anything else (a --set) -> (where, None).
std::pair<std::string, std::optional<int>> split_where(const std::string& where) {
  const auto colon = where.rfind(':');
  if (colon != std::string::npos && colon + 1 < where.size()) {
    int line = 0;
    const char* first = where.data() + colon + 1;
    const char* last = where.data() + where.size();
    const auto [end, error] = std::from_chars(first, last, line);
    if (error == std::errc() && end == last) return {where.substr(0, colon), line};
  }
  return {where, std::nullopt};
}

}  // namespace

PYBIND11_MODULE(latdem, m) {
  m.doc() = "latdem: lattice DEM of 2D solids, driven from Python (docs/python.md)";
  static py::exception<io::CaseError> case_error(m, "CaseError", PyExc_ValueError);
  static py::exception<io::BlowUpError> blow_up_error(m, "BlowUpError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const io::CaseError& e) {
      py::object error = py::reinterpret_borrow<py::object>(case_error.ptr())(e.what());
      const auto [file, line] = split_where(e.where());
      error.attr("key") = e.key();
      error.attr("where") = e.where();
      error.attr("file") = file;
      error.attr("line") = line ? py::object(py::int_(*line)) : py::none();
      error.attr("message") = e.message();
      PyErr_SetObject(case_error.ptr(), error.ptr());
    } catch (const io::BlowUpError& e) {
      PyErr_SetString(blow_up_error.ptr(), e.what());
    }
  });
  m.def(
      "set_threads",
      [](int n) {
        if (n < 1) throw py::value_error("set_threads(n): n must be >= 1");
        omp_set_num_threads(n);
      },
      py::arg("n"),
      "The OpenMP threads a step may use from now on (as --threads; the default: OMP_NUM_THREADS or the cores). "
      "The results do not depend on it.");
  m.def(
      "threads", [] { return omp_get_max_threads(); }, "The OpenMP threads a step may use.");
  m.def(
      "ranks", [] { return python::run_ranks()->ranks(); },
      "The MPI ranks a run is shared among: mpirun's -np where mpirun started this Python (and the module was "
      "built with MPI), else 1.");
  m.def(
      "rank", [] { return python::run_ranks()->rank(); },
      "This process's rank among them (0 without mpirun): rank 0 writes the result folder.");
  m.def(
      "keys",
      [] {
        py::list out;
        for (const io::CaseKey& k : io::case_keys())
          out.append(py::dict(py::arg("table") = k.table, py::arg("name") = k.name, py::arg("type") = k.type,
                              py::arg("unit") = k.unit, py::arg("default") = k.fallback, py::arg("allowed") = k.allowed,
                              py::arg("meaning") = k.meaning));
        return out;
      },
      "Every case-file key as `latdem keys` prints it: table (\"walls[]\" for an array of tables), name, type, "
      "unit, default, allowed, meaning.");
  python::bind_case(m);
  python::bind_simulation(m);
  python::bind_study(m);
}
