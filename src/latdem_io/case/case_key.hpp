#pragma once
// One key of the case file as the schema describes it (case_schema.hpp): a
// header of its own so that the case parts (parts/), which each describe
// their own keys, need not include the schema that lists them all.
#include <string_view>

namespace latdem::io {

struct CaseKey {
  std::string_view table;     ///< dotted table path: "" (top level), "lattice", "walls[]", "domain.parts[]"
  std::string_view name;      ///< the key as the case file spells it
  std::string_view type;      ///< "number", "string", "table", "array of tables", ...
  std::string_view unit;      ///< SI unit, "-" for none
  std::string_view fallback;  ///< "required", or the default
  std::string_view allowed;   ///< the values accepted, in words
  std::string_view meaning;
};

}  // namespace latdem::io
