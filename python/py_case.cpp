#include "py_case.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "latdem_io/case_error.hpp"
#include "latdem_io/case_table.hpp"
#include "py_simulation.hpp"
#include "py_values.hpp"

namespace latdem::python {

PyCase PyCase::parse(std::string text, std::string name, std::vector<std::string> overrides) {
  PyCase c;
  c.spec = io::parse_case(text, name, overrides);
  c.text = std::move(text);
  c.name = std::move(name);
  c.overrides = std::move(overrides);
  return c;
}

namespace {

PyCase load_file(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::CaseError(path, "", "cannot open the case file");
  std::stringstream text;
  text << in.rdbuf();
  return PyCase::parse(text.str(), path, overrides);
}

py::object get_key(const PyCase& c, const std::string& key) {
  const toml::table root = io::case_table(c.text, c.name, c.overrides);
  const toml::node* node = io::find_case_key(root, key);
  if (node == nullptr)
    throw py::key_error("'" + key + "' is not set in " + c.name +
                        "; the loader's default applies (`latdem keys` lists the keys and their defaults)");
  return to_python(*node);
}

/// Sets a key as `--set key=value` would, checked at once: on a CaseError
/// the case is as it was.
void set_key(PyCase& c, const std::string& key, py::handle value) {
  // Setting a key again replaces its earlier assignment, so `overrides` stays one line per key.
  std::vector<std::string> overrides;
  for (const std::string& o : c.overrides)
    if (!o.starts_with(key + "=")) overrides.push_back(o);
  overrides.push_back(key + "=" + toml_literal(value, key));
  io::CaseSpec spec = io::parse_case(c.text, c.name, overrides);
  c.spec = std::move(spec);
  c.overrides = std::move(overrides);
}

}  // namespace

void bind_case(py::module_& m) {
  py::class_<PyCase>(m, "Case", "A case as loaded and checked: its file or dict, with the overrides set on it since.")
      .def_property_readonly("title", [](const PyCase& c) { return c.spec.title; })
      .def("__repr__",
           [](const PyCase& c) {
             return "<latdem.Case " + c.name +
                    (c.overrides.empty() ? "" : " with " + std::to_string(c.overrides.size()) + " overrides") + ">";
           })
      .def_property_readonly(
          "name", [](const PyCase& c) { return c.name; }, "What messages call the case.")
      .def_property_readonly(
          "overrides", [](const PyCase& c) { return c.overrides; },
          "The --set assignments applied to the text, in order.")
      .def("__getitem__", &get_key, py::arg("key"),
           "The value of a key path (\"material.poisson_ratio\", \"walls[0].ux\"); KeyError when the case does not "
           "set it.")
      .def("__setitem__", &set_key, py::arg("key"), py::arg("value"),
           "Sets a key path as --set does, checked at once (CaseError; the case is then unchanged).")
      .def("__contains__",
           [](const PyCase& c, const std::string& key) {
             const toml::table root = io::case_table(c.text, c.name, c.overrides);
             return io::find_case_key(root, key) != nullptr;
           })
      .def(
          "to_dict", [](const PyCase& c) { return to_python(io::case_table(c.text, c.name, c.overrides)); },
          "The case's keys as set (file and overrides), as nested dicts and lists.")
      .def(
          "to_toml", [](const PyCase& c) { return toml_text(to_python(io::case_table(c.text, c.name, c.overrides))); },
          "The case's keys as set, as case-file text.")
      .def(
          "copy", [](const PyCase& c) { return c; }, "An independent copy (its own overrides and loads).")
      .def(
          "add_load",
          [](PyCase& c, const std::string& nodes, std::pair<double, double> force, py::object factor,
             const std::string& name) {
            if (!std::isfinite(force.first) || !std::isfinite(force.second))
              throw py::value_error("add_load: force must be finite, N on each particle");
            if (!PyCallable_Check(factor.ptr())) throw py::type_error("add_load: factor must be a function of t (s)");
            c.load_hooks.push_back({name, nodes, {force.first, force.second}, std::move(factor)});
          },
          py::arg("nodes"), py::arg("force"), py::arg("factor"), py::arg("name") = "python_load",
          "A force (fx, fy) N on each particle of a node set, times factor(t): factor is called once per "
          "history interval, at its end time, and the factor is linear in between.")
      .def("build", &build_simulation, py::arg("out") = py::none(), py::arg("resume") = py::none(),
           "The lattice, its springs and the Simulation at t = 0, or at a checkpoint (`resume`: a checkpoint file "
           "or a run folder). With `out`, a folder, the run writes the command line's files there. Raises "
           "CaseError as `latdem run` exits 2.");

  m.def("load_case", &load_file, py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
        "Loads a case file; overrides are `--set` assignments, \"key.path=value\".");
  m.def("parse_case", &PyCase::parse, py::arg("text"), py::arg("name") = "case.toml",
        py::arg("overrides") = std::vector<std::string>{}, "A case from TOML text (`name` is what messages call it).");
  m.def(
      "case_from_dict",
      [](const py::dict& keys, const std::string& name, const std::vector<std::string>& overrides) {
        return PyCase::parse(toml_text(keys), name, overrides);
      },
      py::arg("keys"), py::arg("name") = "<dict>", py::arg("overrides") = std::vector<std::string>{},
      "A case from nested dicts with the case file's tables and keys; its lines in messages are those of "
      "Case.to_toml().");
}

}  // namespace latdem::python
