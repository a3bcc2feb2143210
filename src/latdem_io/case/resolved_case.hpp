#pragma once
// resolved-case.toml: the case as actually run, every default filled in and
// the derived numbers (L, rows, dt, steps) beside it, so a result folder
// alone says how it was made and can be run again.
#include <string>

#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {

/// The resolved case as TOML text. Running it again gives the same run.
std::string resolved_case_toml(const CaseSpec& spec, const BuiltCase& built);

}  // namespace latdem::io
