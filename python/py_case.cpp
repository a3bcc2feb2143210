#include "py_case.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_table.hpp"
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

// ---- key paths ---------------------------------------------------------------

/// A key path as tokens, names and "[N]": "walls[1].ux" -> walls, [1], ux.
/// Whitespace is dropped, as --set drops it. Never throws: the loader
/// judges the path; the tokens only say which assignments a path covers.
std::vector<std::string> path_tokens(std::string_view path) {
  std::vector<std::string> tokens;
  std::string name;
  const auto flush = [&] {
    if (!name.empty()) tokens.push_back(std::move(name));
    name.clear();
  };
  for (std::size_t k = 0; k < path.size(); ++k) {
    const char ch = path[k];
    if (std::isspace(static_cast<unsigned char>(ch))) continue;
    if (ch == '.') {
      flush();
    } else if (ch == '[') {
      flush();
      std::string index;
      for (++k; k < path.size() && path[k] != ']'; ++k)
        if (!std::isspace(static_cast<unsigned char>(path[k]))) index += path[k];
      const auto digit = index.find_first_not_of('0');  // [01] is [1]
      tokens.push_back("[" + (digit == std::string::npos ? (index.empty() ? "" : "0") : index.substr(digit)) + "]");
    } else {
      name += ch;
    }
  }
  flush();
  return tokens;
}

/// The key path of a --set assignment: what comes before its first '='.
std::vector<std::string> assignment_tokens(const std::string& assignment) {
  return path_tokens(std::string_view(assignment).substr(0, assignment.find('=')));
}

bool starts_with(const std::vector<std::string>& path, const std::vector<std::string>& prefix) {
  return prefix.size() <= path.size() && std::equal(prefix.begin(), prefix.end(), path.begin());
}

std::string path_text(const std::vector<std::string>& tokens) {
  std::string out;
  for (const std::string& t : tokens) out += (out.empty() || t.front() == '[' ? "" : ".") + t;
  return out;
}

/// The N of a token "[N]"; none for a name (or a malformed index, which the loader refuses).
std::optional<std::size_t> index_of(const std::string& token) {
  const std::string digits = token.size() >= 3 && token.front() == '[' ? token.substr(1, token.size() - 2) : "";
  if (digits.empty() || digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](unsigned char ch) { return std::isdigit(ch); }))
    return std::nullopt;
  return std::stoul(digits);
}

// ---- setting -----------------------------------------------------------------

/// Applies `assignment` ("key=value", exactly as --set takes it) to the case,
/// checked at once: on a CaseError the case is as it was. An earlier
/// assignment to the same key, or to a key inside it, is replaced: the new
/// value replaces that whole node, so `overrides` keeps one line per key.
void assign(PyCase& c, const std::string& assignment) {
  const std::vector<std::string> key = assignment_tokens(assignment);
  std::vector<std::string> overrides;
  for (const std::string& o : c.overrides)
    if (key.empty() || !starts_with(assignment_tokens(o), key)) overrides.push_back(o);
  overrides.push_back(assignment);
  io::CaseSpec spec = io::parse_case(c.text, c.name, overrides);
  c.spec = std::move(spec);
  c.overrides = std::move(overrides);
}

void set_key(PyCase& c, const std::string& key, py::handle value) {
  assign(c, key + "=" + toml_literal(value, key));
}

void set_text(PyCase& c, const std::string& key_or_assignment, const std::optional<std::string>& value) {
  assign(c, value ? key_or_assignment + "=" + *value : key_or_assignment);
}

// ---- deleting ----------------------------------------------------------------

/// Removes the node at `key` (tokens) from `root`; the path is known to exist.
void erase_at(toml::table& root, const std::vector<std::string>& key) {
  toml::node* node = &root;
  for (std::size_t k = 0; k + 1 < key.size(); ++k) {
    if (const auto i = index_of(key[k]))
      node = node->as_array()->get(*i);
    else
      node = node->as_table()->get(key[k]);
  }
  if (const auto i = index_of(key.back())) {
    toml::array& array = *node->as_array();
    const bool table = array.get(*i)->is_table();
    array.erase(array.begin() + static_cast<std::ptrdiff_t>(*i));
    // An array of tables without entries is no key: no [[header]] can write it.
    if (table && array.empty()) erase_at(root, {key.begin(), key.end() - 1});
  } else {
    node->as_table()->erase(key.back());
  }
}

/// The lines the node at `key_text` takes in `text`, blanked (the line
/// breaks kept, so every other line keeps its number): a [table] or
/// [[array]] entry with its header and every line to the next header, its
/// [sub.tables] likewise; a key = value pair its lines. Unchanged when the
/// text does not set the key. The caller checks that the result is the text
/// less exactly that node.
std::string blank_in_text(const std::string& text, const std::string& name, const std::string& key_text) {
  const toml::table root = io::case_table(text, name, {});
  const toml::node* target = io::find_case_key(root, key_text);
  if (target == nullptr) return text;

  std::vector<std::string_view> lines;  // without their line breaks
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    lines.push_back(std::string_view(text).substr(at, end - at));
    at = end + 1;
  }
  const auto is_header = [&](const toml::node& n) {
    const std::size_t line = n.source().begin.line;
    if (!n.is_table() || line == 0 || line > lines.size()) return false;
    const std::string_view l = lines[line - 1];
    const auto first = l.find_first_not_of(" \t");
    return first != std::string_view::npos && l[first] == '[';
  };
  // Every header line, and those of the tables at and inside the target.
  std::set<std::size_t> headers, inside;
  const auto walk = [&](const auto& self, const toml::node& n, bool in) -> void {
    in = in || &n == target;
    if (is_header(n)) (in ? inside : headers).insert(n.source().begin.line);
    if (const auto* t = n.as_table())
      for (const auto& entry : *t) self(self, entry.second, in);
    if (const auto* a = n.as_array())
      for (const auto& v : *a) self(self, v, in);
  };
  walk(walk, root, false);
  headers.insert(inside.begin(), inside.end());

  std::set<std::size_t> blank;  // line numbers, from 1
  for (const std::size_t h : inside) {
    const auto next = headers.upper_bound(h);
    const std::size_t stop = next == headers.end() ? lines.size() + 1 : *next;
    for (std::size_t l = h; l < stop; ++l) blank.insert(l);
  }
  if (!is_header(*target) && target->source().begin.line > 0)
    for (std::size_t l = target->source().begin.line; l <= target->source().end.line && l <= lines.size(); ++l)
      blank.insert(l);

  std::string out;
  for (std::size_t l = 1; l <= lines.size(); ++l) {
    if (!blank.contains(l)) out += lines[l - 1];
    if (l < lines.size()) out += '\n';
  }
  return out;
}

/// `del case[key]`: the key, a table or an array's entry, is no longer set,
/// checked at once (a required key deleted raises CaseError and the case is
/// as it was); KeyError when the case does not set it. The file's text
/// loses the key's lines (blanked: the others keep their numbers) and the
/// assignments at or inside the key go; entries after a deleted array entry
/// are renumbered in the assignments. Where that cannot say it (the key is
/// inside an inline table, or inside a table an assignment gave), the case's
/// text becomes its to_toml() less the key, the assignments folded in.
void delete_key(PyCase& c, const std::string& key_text) {
  const toml::table current = io::case_table(c.text, c.name, c.overrides);
  if (io::find_case_key(current, key_text) == nullptr)
    throw py::key_error("'" + key_text + "' is not set in " + c.name + ": there is nothing to delete");
  const std::vector<std::string> key = path_tokens(key_text);
  toml::table expected = current;
  erase_at(expected, key);

  std::optional<std::vector<std::string>> overrides = std::vector<std::string>{};
  const auto entry = index_of(key.back());
  for (const std::string& o : c.overrides) {
    std::vector<std::string> path = assignment_tokens(o);
    if (starts_with(path, key)) continue;  // at or inside the key: deleted with it
    if (starts_with(key, path)) {          // a value above the key: only a rewrite says it
      overrides.reset();
      break;
    }
    const std::size_t n = key.size() - 1;
    if (entry && path.size() > n &&
        std::equal(key.begin(), key.begin() + static_cast<std::ptrdiff_t>(n), path.begin())) {
      if (const auto j = index_of(path[n]); j && *j > *entry) {
        path[n] = "[" + std::to_string(*j - 1) + "]";  // the entries after it move up
        overrides->push_back(path_text(path) + o.substr(o.find('=')));
        continue;
      }
    }
    overrides->push_back(o);
  }

  std::string text;
  if (overrides) {
    text = blank_in_text(c.text, c.name, key_text);
    try {
      if (!(io::case_table(text, c.name, *overrides) == expected)) overrides.reset();
    } catch (const io::CaseError&) {
      overrides.reset();
    }
  }
  if (!overrides) {
    text = toml_text(to_python(expected).cast<py::dict>());
    overrides = std::vector<std::string>{};
  }
  io::CaseSpec spec = io::parse_case(text, c.name, *overrides);
  c.spec = std::move(spec);
  c.text = std::move(text);
  c.overrides = std::move(*overrides);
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
           "Sets a key path to a Python value: bool, int, float (unrounded), str (always a TOML string), list or "
           "tuple (an array), dict (an inline table: it replaces the whole table), or a numpy value or array. "
           "As --set key=<the value as TOML>, checked at once (CaseError; the case is then unchanged).")
      .def("set", &set_text, py::arg("key"), py::arg("value") = py::none(),
           "Sets a key from TOML text, exactly as --set does: set(\"key=value\") or set(\"key\", \"value\"), "
           "e.g. set(\"defects[0].centre\", \"[0.2, 0.05]\") or set(\"fracture\", '{ strength = 40e6 }'). Text "
           "that is no TOML value (k2, results/run-1) is a string, as for --set. Checked at once (CaseError).")
      .def("__delitem__", &delete_key, py::arg("key"),
           "Deletes a key, a table (\"fracture\") or an array's entry (\"defects[0]\"); the loader's default applies "
           "again. KeyError when the case does not set it; checked at once (CaseError for a required key).")
      .def_property_readonly(
          "text", [](const PyCase& c) { return c.text; },
          "The TOML text the overrides apply to: the file's, less the lines of deleted keys (blanked, so the "
          "other lines keep their numbers).")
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
