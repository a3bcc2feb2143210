#pragma once
// What the readers and the writer of the case's sections share: the
// loader's (case_loader.cpp) and the resolved-case writer's
// (resolved_case.cpp) helpers that the case parts (parts/) call too, so that
// a part reads and writes its arrays of tables as the rest of the case does,
// with the same messages, rather than with copies of them.
#include <fmt/format.h>
#include <toml++/toml.h>
#include <string>
#include <string_view>
#include <vector>

#include "latdem_io/case/case_key.hpp"
#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/case/toml_reader.hpp"

namespace latdem::io {

// ---- reading (defined in case_loader.cpp) -----------------------------------

/// Whether `name` may name a wall, load, probe or node set: letters, digits, '_' and '-'.
bool is_identifier(std::string_view name);

/// Where key `key` of table r was given: its line, or the --set that changed it.
KeyOrigin origin_of(TableReader& r, std::string_view key);

/// Refuses `value` of key `key` unless it is > 0.
void require_positive(TableReader& r, std::string_view key, double value);

/// The length key of a lattice without rows (lattice.spacing or
/// lattice.element_size) from the [lattice] reader r: required (`missing`
/// says why), positive, at most half the specimen's (`shape`'s) smaller
/// side. It is also c.spacing, and where the lattice's errors point.
double read_lattice_length(TableReader& r, CaseSpec& c, std::string_view key, const char* missing, const char* shape);

/// Calls `fn` with a reader of each table of the array of tables `key`
/// ([[walls]]), then refuses the keys `fn` did not read.
template <class Fn>
void for_each_table_in_array(TableReader& root, std::string_view key, Fn&& fn) {
  const toml::array* array = root.optional_array(key);
  if (array == nullptr) return;
  for (std::size_t k = 0; k < array->size(); ++k) {
    const auto* t = array->get(k)->as_table();
    const std::string path = fmt::format("{}[{}]", root.key_path(key), k);
    if (t == nullptr)
      throw CaseError(root.sources().where(array->get(k), path), path,
                      "expected a table ([[" + std::string(key) + "]])");
    TableReader r(*t, path, root.sources());
    fn(r);
    r.finish();
  }
}

/// The name every wall, load and probe has: an identifier, unique among its kind.
template <class Spec>
void read_entry_name(TableReader& r, const CaseKey& name_key, const std::vector<Spec>& earlier, Spec& spec,
                     std::string_view what) {
  spec.name = r.string(name_key.name);
  if (!is_identifier(spec.name)) r.fail(name_key.name, "a name may hold only letters, digits, '_' and '-'");
  for (const auto& e : earlier)
    if (e.name == spec.name) r.fail(name_key.name, fmt::format("two {} are named '{}'", what, spec.name));
  spec.origin = origin_of(r, name_key.name);
}

/// The node set key `key` names, refused unless the case knows it (a
/// built-in set, a mesh's physical group or one of [node_sets]); `fallback`,
/// if any, when the key is not given.
std::string read_node_set_ref(TableReader& r, std::string_view key, const CaseSpec& c, std::string_view fallback = {});

/// The node set of a wall, load or initial velocity (its `nodes`) and where
/// it was given (its `nodes_origin`), from key `key`.
template <class Spec>
void read_entry_nodes(TableReader& r, const CaseKey& key, const CaseSpec& c, Spec& spec) {
  spec.nodes = read_node_set_ref(r, key.name, c);
  spec.nodes_origin = origin_of(r, key.name);
}

/// A piecewise linear function of time from rows [t, value]: at least two,
/// times >= 0 and strictly increasing (a wall's table, a load's factor).
TimeFunction read_table_function(TableReader& r, std::string_view key, const toml::array& rows);

// ---- writing (defined in resolved_case.cpp) ---------------------------------

/// [x, y].
toml::array toml_point(Vec2 p);
/// Rows [t, v] of a table function.
toml::array toml_rows(const std::vector<double>& t, const std::vector<double>& v);

/// The array of tables `key` ([[walls]]) in `root`, the table `table_of`
/// makes of each of `entries` in their order; none: no key at all.
template <class Spec, class Fn>
void write_array_of_tables(toml::table& root, const CaseKey& key, const std::vector<Spec>& entries, Fn&& table_of) {
  if (entries.empty()) return;
  toml::array tables;
  for (const Spec& e : entries) tables.push_back(table_of(e));
  root.insert(key.name, std::move(tables));
}

}  // namespace latdem::io
