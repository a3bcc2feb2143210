#include "latdem_io/case/toml_reader.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "latdem_io/case/case_schema.hpp"

namespace latdem::io {

std::string SourceNames::where(const toml::node* node, std::string_view key_path) const {
  // An override replaces the node, so a node with a key path that was set on
  // the command line is reported as coming from there.
  const auto within = [](std::string_view inner, std::string_view outer) {
    return inner == outer || (inner.size() > outer.size() && inner.substr(0, outer.size()) == outer &&
                              (inner[outer.size()] == '.' || inner[outer.size()] == '['));
  };
  // The last override of a key is the one in force.
  for (auto o = overrides_.rbegin(); o != overrides_.rend(); ++o) {
    const auto& [path, text] = *o;
    // The override set this key, or one inside it (and so created it).
    if (within(key_path, path) || (node != nullptr && node->source().begin.line == 0 && within(path, key_path))) {
      return "--set " + text;
    }
  }
  if (node != nullptr && node->source().begin.line > 0) {
    return fmt::format("{}:{}", file_, node->source().begin.line);
  }
  return file_;
}

std::optional<double> as_number(const toml::node& node) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) return f->get();
  return std::nullopt;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::optional<std::string> nearest_name(std::string_view wrong, const std::vector<std::string>& valid) {
  const auto common_prefix = [&](std::string_view v) {
    std::size_t k = 0;
    while (k < v.size() && k < wrong.size() && v[k] == wrong[k]) ++k;
    return k;
  };
  std::optional<std::string> best;
  std::size_t best_d = std::max<std::size_t>(3, wrong.size() / 2) + 1;
  std::size_t best_prefix = 0;
  for (const auto& v : valid) {
    if (v == wrong) continue;
    const std::size_t d = edit_distance(wrong, v);
    // Ties go to the name that starts like the typo (titel: title, not time).
    if (d < best_d || (d == best_d && best && common_prefix(v) > best_prefix)) {
      best_d = d;
      best_prefix = common_prefix(v);
      best = v;
    }
  }
  if (best) return best;
  // A shortened name (youngs: youngs_modulus) is far from the whole one in
  // edits but says which key was meant: the shortest key it begins.
  if (wrong.size() >= 3) {
    for (const auto& v : valid) {
      if (v.size() > wrong.size() && v.starts_with(wrong) && (!best || v.size() < best->size())) best = v;
    }
  }
  return best;
}

std::string suggestion(std::string_view wrong, const std::vector<std::string>& valid) {
  const auto best = nearest_name(wrong, valid);
  return best ? fmt::format(" (did you mean '{}'?)", *best) : std::string();
}

std::string TableReader::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, const std::string& message) const {
  const toml::node* n = key.empty() ? static_cast<const toml::node*>(&table_) : table_.get(key);
  if (n == nullptr) n = &table_;
  throw CaseError(sources_.where(n, key_path(key)), key_path(key), message);
}

bool TableReader::has(std::string_view key) {
  read_.emplace(key);
  return table_.contains(key);
}

const toml::node* TableReader::node(std::string_view key) {
  read_.emplace(key);
  return table_.get(key);
}

namespace {

/// A reader's path as the schema names its table: "walls[1]" -> "walls[]".
std::string schema_table(std::string_view path) {
  std::string out;
  for (std::size_t k = 0; k < path.size(); ++k) {
    out += path[k];
    if (path[k] == '[') {
      while (k + 1 < path.size() && path[k + 1] != ']') ++k;
    }
  }
  return out;
}

}  // namespace

const toml::node* TableReader::required(std::string_view key, std::string_view expected) {
  const toml::node* n = node(key);
  if (n == nullptr) {
    // A required key that is missing beside an unknown key that resembles
    // it is a typo: say so, at the typo's line. A key the table allows
    // (read later: `nodes` beside a missing `name`) is no typo.
    const std::vector<CaseKey> allowed = table_keys(schema_table(path_));
    const auto is_allowed = [&](std::string_view k) {
      return std::any_of(allowed.begin(), allowed.end(), [&](const CaseKey& a) { return a.name == k; });
    };
    for (auto&& [k, v] : table_) {
      if (read_.contains(k.str()) || is_allowed(k.str())) continue;
      if (nearest_name(k.str(), {std::string(key)})) {
        throw CaseError(sources_.where(&v, key_path(k.str())), key_path(k.str()),
                        fmt::format("unknown key '{}' (did you mean '{}'?)", k.str(), key));
      }
    }
    fail("", fmt::format("missing key '{}' ({})", key_path(key), expected));
  }
  return n;
}

double TableReader::finite(const toml::node& n, std::string_view key) {
  const auto value = as_number(n);
  if (!value) fail(key, fmt::format("expected a number, got {}", type_name(n)));
  if (!std::isfinite(*value)) fail(key, fmt::format("must be a finite number, got {}", *value));
  return *value;
}

double TableReader::number(std::string_view key) {
  return finite(*required(key, "a number"), key);
}

std::optional<double> TableReader::optional_number(std::string_view key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  return finite(*n, key);
}

std::int64_t TableReader::integer(std::string_view key) {
  const toml::node* n = required(key, "an integer");
  if (const auto* i = n->as_integer()) return i->get();
  fail(key, fmt::format("expected an integer, got {}", type_name(*n)));
}

std::optional<std::int64_t> TableReader::optional_integer(std::string_view key) {
  if (node(key) == nullptr) return std::nullopt;
  return integer(key);
}

std::string TableReader::string(std::string_view key) {
  const toml::node* n = required(key, "a string");
  if (const auto* s = n->as_string()) return s->get();
  fail(key, fmt::format("expected a string, got {}", type_name(*n)));
}

std::optional<std::string> TableReader::optional_string(std::string_view key) {
  if (node(key) == nullptr) return std::nullopt;
  return string(key);
}

std::optional<bool> TableReader::optional_boolean(std::string_view key) {
  const toml::node* n = node(key);
  if (n == nullptr) return std::nullopt;
  if (const auto* b = n->as_boolean()) return b->get();
  fail(key, fmt::format("expected true or false, got {}", type_name(*n)));
}

Vec2 TableReader::point(std::string_view key) {
  const toml::node* n = required(key, "an array [x, y]");
  const auto* a = n->as_array();
  if (a == nullptr || a->size() != 2)
    fail(key, fmt::format("expected an array of two numbers [x, y], got {}", type_name(*n)));
  return {finite(*a->get(0), key), finite(*a->get(1), key)};
}

std::optional<Vec2> TableReader::optional_point(std::string_view key) {
  if (node(key) == nullptr) return std::nullopt;
  return point(key);
}

std::string TableReader::choice(std::string_view key, const std::vector<std::string>& allowed,
                                std::string_view fallback) {
  const toml::node* n = node(key);
  if (n == nullptr) {
    if (fallback.empty())
      fail("", fmt::format("missing key '{}' (one of: {})", key_path(key), fmt::join(allowed, ", ")));
    return std::string(fallback);
  }
  const auto* s = n->as_string();
  if (s == nullptr)
    fail(key, fmt::format("expected a string, one of: {}; got {}", fmt::join(allowed, ", "), type_name(*n)));
  if (std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end()) {
    fail(key,
         fmt::format("'{}' is not one of: {}{}", s->get(), fmt::join(allowed, ", "), suggestion(s->get(), allowed)));
  }
  return s->get();
}

const toml::table& TableReader::table(std::string_view key) {
  const toml::node* n = required(key, "a table");
  if (const auto* t = n->as_table()) return *t;
  fail(key, fmt::format("expected a table, got {}", type_name(*n)));
}

const toml::table* TableReader::optional_table(std::string_view key) {
  if (node(key) == nullptr) return nullptr;
  return &table(key);
}

const toml::array* TableReader::optional_array(std::string_view key) {
  const toml::node* n = node(key);
  if (n == nullptr) return nullptr;
  if (const auto* a = n->as_array()) return a;
  fail(key, fmt::format("expected an array, got {}", type_name(*n)));
}

void TableReader::finish(const std::vector<std::string>& also_valid) {
  std::vector<std::string> valid(read_.begin(), read_.end());
  valid.insert(valid.end(), also_valid.begin(), also_valid.end());
  for (auto&& [k, v] : table_) {
    if (read_.contains(k.str())) continue;
    throw CaseError(sources_.where(&v, key_path(k.str())), key_path(k.str()),
                    fmt::format("unknown key '{}'{}", k.str(), suggestion(k.str(), valid)));
  }
}

}  // namespace latdem::io
