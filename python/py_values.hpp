#pragma once
// Values between Python and latdem's formats: TOML (case keys, dict cases,
// --set literals), JSON (summaries), and read-only numpy views of the
// engine's arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "latdem/core/vec2.hpp"

namespace latdem::python {

namespace py = pybind11;

py::object to_python(const nlohmann::json& value);
py::object to_python(const toml::node& value);

/// A Python value (bool, int, float, str, list/tuple, dict as an inline
/// table, numpy scalar or array) as a TOML value literal, floats written to
/// round-trip; TypeError naming `key` otherwise.
std::string toml_literal(py::handle value, const std::string& key);

/// A dict as case-file text: scalars as `key = value`, dicts as [tables],
/// lists of dicts as [[arrays of tables]].
std::string toml_text(const py::dict& table);

/// A read-only numpy view of `count` rows of `columns` values of T at
/// `data`, kept alive by `owner`.
template <class T>
py::array read_only_view(const T* data, std::size_t count, std::size_t columns, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(columns * sizeof(T))};
  if (columns > 1) {
    shape.push_back(static_cast<py::ssize_t>(columns));
    strides.push_back(static_cast<py::ssize_t>(sizeof(T)));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

static_assert(sizeof(Vec2) == 2 * sizeof(double), "the arrays view Vec2 as two doubles");

/// A read-only (n, 2) view of Vec2s, kept alive by `owner`.
inline py::array vectors(std::span<const Vec2> v, py::handle owner) {
  return read_only_view(&v.data()->x, v.size(), 2, owner);
}

/// A read-only (n,) view, kept alive by `owner`.
template <class T>
py::array values(std::span<const T> v, py::handle owner) {
  return read_only_view(v.data(), v.size(), 1, owner);
}
template <class T>
py::array values(const std::vector<T>& v, py::handle owner) {
  return values(std::span<const T>(v), owner);
}

/// Row-major rows of `columns.size()` values as {column: array}, copied.
py::dict columns_of(const std::vector<std::string>& columns, const std::vector<double>& rows);

}  // namespace latdem::python
