#pragma once
// A case in Python: its TOML text (less the lines of keys deleted since),
// the overrides set on it since, as --set lines, the case the loader made of
// both (checked, as the command line checks it), and the loads a script
// drives from Python.
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "latdem_io/case/case_spec.hpp"

namespace latdem::python {

namespace py = pybind11;

/// A load whose factor of time is a Python function, sampled at the start
/// and end of every history interval and linear between them: the same
/// force as a [[loads]] table through those samples.
struct LoadHook {
  std::string name;
  std::string nodes;  ///< node set
  Vec2 force;         ///< N on each particle, times the factor
  py::object factor;  ///< factor(t) -> float
};

struct PyCase {
  std::string text;  ///< the TOML the case came from, deleted keys' lines blanked
  std::string name;  ///< what messages call it: the file's path, or "<dict>"
  std::vector<std::string> overrides;
  io::CaseSpec spec;
  std::vector<LoadHook> load_hooks;

  /// Throws io::CaseError, as the command line's loader.
  static PyCase parse(std::string text, std::string name, std::vector<std::string> overrides);
};

void bind_case(py::module_& m);

}  // namespace latdem::python
