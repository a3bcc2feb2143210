#pragma once
// Typed, checked access to one TOML table of a case file. Every key read is
// remembered, so finish() can refuse the keys nobody asked for, with the
// nearest valid name suggested: a typo never passes silently.
#include <toml++/toml.h>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem_io/case/case_error.hpp"

namespace latdem::io {

/// Where a node came from: "case.toml:12", or "--set key=value" for an override.
class SourceNames {
 public:
  explicit SourceNames(std::string file) : file_(std::move(file)) {}
  void add_override(std::string key_path, std::string text) {
    overrides_.emplace_back(std::move(key_path), std::move(text));
  }
  [[nodiscard]] std::string where(const toml::node* node, std::string_view key_path) const;
  [[nodiscard]] const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<std::pair<std::string, std::string>> overrides_;
};

class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, const SourceNames& sources)
      : table_(table), path_(std::move(path)), sources_(sources) {}

  [[nodiscard]] bool has(std::string_view key);
  [[nodiscard]] const toml::node* node(std::string_view key);

  double number(std::string_view key);
  std::optional<double> optional_number(std::string_view key);
  std::int64_t integer(std::string_view key);
  std::optional<std::int64_t> optional_integer(std::string_view key);
  std::string string(std::string_view key);
  std::optional<std::string> optional_string(std::string_view key);
  std::optional<bool> optional_boolean(std::string_view key);
  Vec2 point(std::string_view key);
  std::optional<Vec2> optional_point(std::string_view key);
  /// One of `allowed`; the error lists them.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed, std::string_view fallback);
  const toml::table& table(std::string_view key);
  const toml::table* optional_table(std::string_view key);
  const toml::array* optional_array(std::string_view key);

  /// Refuses any key not read, and any expected key set in `also_valid` is
  /// offered as a suggestion too.
  void finish(const std::vector<std::string>& also_valid = {});

  /// Error at a key of this table (or at the table itself for an empty key).
  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[nodiscard]] std::string key_path(std::string_view key) const;
  [[nodiscard]] const SourceNames& sources() const { return sources_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  const toml::node* required(std::string_view key, std::string_view expected);
  double finite(const toml::node& node, std::string_view key);

  const toml::table& table_;
  std::string path_;
  const SourceNames& sources_;
  std::set<std::string, std::less<>> read_;
};

/// A number, checked finite, from any TOML node (integers are accepted as numbers).
std::optional<double> as_number(const toml::node& node);
/// Edit distance, for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);
/// The valid name nearest to `wrong` within a few edits, else the shortest
/// valid name that `wrong` (3 characters or more) begins, if any.
std::optional<std::string> nearest_name(std::string_view wrong, const std::vector<std::string>& valid);
/// " (did you mean 'x'?)" or "".
std::string suggestion(std::string_view wrong, const std::vector<std::string>& valid);
std::string type_name(const toml::node& node);

}  // namespace latdem::io
