#pragma once
// A case file's TOML as the loader reads it, before any checking: its text
// with the --set overrides applied. The Python module reads and lists keys
// from it (Case[key], Case.to_dict()); the loader checks the same table.
#include <toml++/toml.h>
#include <string>
#include <string_view>
#include <vector>

namespace latdem::io {

/// Parses `text` and applies `overrides` ("key.path=value", as --set);
/// throws CaseError for bad TOML or a bad override.
toml::table case_table(std::string_view text, const std::string& source_name,
                       const std::vector<std::string>& overrides);

/// The node at a key path ("walls[1].ux", as --set writes it), or null
/// when the case does not set it; throws CaseError for a malformed path.
const toml::node* find_case_key(const toml::table& root, const std::string& key_path);

}  // namespace latdem::io
