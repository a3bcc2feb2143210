#include "py_values.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

namespace latdem::python {

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& v : value) out.append(to_python(v));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [k, v] : value.items()) out[py::str(k)] = to_python(v);
      return out;
    }
    default:
      return py::none();
  }
}

py::object to_python(const toml::node& value) {
  if (const auto* t = value.as_table()) {
    py::dict out;
    for (const auto& [k, v] : *t) out[py::str(std::string(k.str()))] = to_python(v);
    return out;
  }
  if (const auto* a = value.as_array()) {
    py::list out;
    for (const auto& v : *a) out.append(to_python(v));
    return out;
  }
  if (const auto* v = value.as_integer()) return py::int_(v->get());
  if (const auto* v = value.as_floating_point()) return py::float_(v->get());
  if (const auto* v = value.as_boolean()) return py::bool_(v->get());
  if (const auto* v = value.as_string()) return py::str(v->get());
  std::ostringstream text;  // dates and times: as TOML writes them
  value.visit([&](const auto& v) {
    if constexpr (toml::is_date<decltype(v)> || toml::is_time<decltype(v)> || toml::is_date_time<decltype(v)>)
      text << v;
  });
  return py::str(text.str());
}

namespace {

/// A key as TOML writes it: bare when it can be, else quoted.
std::string toml_key(const std::string& key) {
  const bool bare = !key.empty() && key.find_first_not_of(
                                        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                        "0123456789_-") == std::string::npos;
  return bare ? key : toml_literal(py::str(key), key);
}

bool is_table_array(py::handle value) {
  if (!py::isinstance<py::list>(value) && !py::isinstance<py::tuple>(value)) return false;
  const py::sequence items = py::reinterpret_borrow<py::sequence>(value);
  if (items.size() == 0) return false;
  for (const py::handle item : items)
    if (!py::isinstance<py::dict>(item)) return false;
  return true;
}

void write_table(std::ostringstream& out, const std::string& path, const py::dict& table) {
  const auto key_of = [](py::handle k) {
    if (!py::isinstance<py::str>(k))
      throw py::type_error("case dict keys must be strings, got " + py::repr(k).cast<std::string>());
    return k.cast<std::string>();
  };
  const auto full = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  for (const auto& [k, v] : table) {
    const std::string key = key_of(k);
    if (py::isinstance<py::dict>(v) || is_table_array(v)) continue;
    out << toml_key(key) << " = " << toml_literal(v, full(key)) << "\n";
  }
  for (const auto& [k, v] : table) {
    const std::string key = key_of(k);
    if (py::isinstance<py::dict>(v)) {
      out << "\n[" << full(toml_key(key)) << "]\n";
      write_table(out, full(toml_key(key)), v.cast<py::dict>());
    } else if (is_table_array(v)) {
      for (const py::handle item : py::reinterpret_borrow<py::sequence>(v)) {
        out << "\n[[" << full(toml_key(key)) << "]]\n";
        write_table(out, full(toml_key(key)), item.cast<py::dict>());
      }
    }
  }
}

}  // namespace

std::string toml_literal(py::handle value, const std::string& key) {
  // bool before int: Python's bool is an int.
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) {
    long long n = 0;
    try {
      n = value.cast<long long>();
    } catch (const py::cast_error&) {
      throw py::value_error("'" + key + "': " + py::str(value).cast<std::string>() +
                            " is outside TOML's integers (64 bits)");
    }
    return std::to_string(n);
  }
  if (py::isinstance<py::float_>(value)) {
    const double d = value.cast<double>();
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return py::repr(py::float_(d)).cast<std::string>();  // the shortest text that reads back as d
  }
  if (py::isinstance<py::str>(value)) {
    // A "basic" string, as case files write them (not 'literal', not multi-line).
    std::ostringstream out;
    out << toml::toml_formatter(toml::value<std::string>(value.cast<std::string>()),
                                toml::format_flags::allow_unicode_strings);
    return out.str();
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    std::string out = "[";
    std::size_t k = 0;
    for (const py::handle item : py::reinterpret_borrow<py::sequence>(value)) {
      if (k > 0) out += ", ";
      out += toml_literal(item, key + "[" + std::to_string(k++) + "]");
    }
    return out + "]";
  }
  if (py::isinstance<py::dict>(value)) {
    std::string out = "{";
    std::size_t k = 0;
    for (const auto& [name, item] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(name))
        throw py::type_error("'" + key + "': a table's keys must be strings, got " +
                             py::repr(name).cast<std::string>());
      const std::string n = name.cast<std::string>();
      out += (k++ > 0 ? ", " : " ") + toml_key(n) + " = " + toml_literal(item, key + "." + n);
    }
    return out + " }";
  }
  // numpy scalars and arrays: as the Python values they hold (np.int64 an int, an array a list).
  if (py::hasattr(value, "tolist")) return toml_literal(value.attr("tolist")(), key);
  // Other numbers: as the float they stand for.
  if (py::hasattr(value, "__float__")) return toml_literal(py::float_(py::reinterpret_borrow<py::object>(value)), key);
  throw py::type_error("'" + key + "': a case value must be a bool, int, float, str, list, tuple or dict, got " +
                       py::str(py::type::of(value)).cast<std::string>() +
                       (value.is_none() ? " (del case[key] removes a key)" : ""));
}

std::string toml_text(const py::dict& table) {
  std::ostringstream out;
  write_table(out, "", table);
  return out.str();
}

py::dict columns_of(const std::vector<std::string>& columns, const std::vector<double>& rows) {
  py::dict out;
  const std::size_t n = columns.empty() ? 0 : rows.size() / columns.size();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    py::array_t<double> column(static_cast<py::ssize_t>(n));
    auto w = column.mutable_unchecked<1>();
    for (std::size_t r = 0; r < n; ++r) w(static_cast<py::ssize_t>(r)) = rows[r * columns.size() + c];
    out[py::str(columns[c])] = column;
  }
  return out;
}

}  // namespace latdem::python
