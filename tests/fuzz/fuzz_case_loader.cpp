// libFuzzer harness for the case-file loader: any bytes go through
// latdem::io::parse_case, and a case that parses is built with
// latdem::io::build_case when its lattice is small. A CaseError is the
// expected answer to bad input; any other exception, a sanitizer report, a
// hang or an allocation above libFuzzer's -rss_limit_mb is a finding.
// Built by tests/fuzz/CMakeLists.txt (LATDEM_FUZZ=ON, clang); run by
// scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "latdem/lattice/hex_lattice.hpp"
#include "latdem_io/case_error.hpp"
#include "latdem_io/case_setup.hpp"
#include "latdem_io/case_spec.hpp"

namespace {

/// Lattices above this are not built: the point is the loader's and the
/// builder's checks, not allocating what the case asks for. The Section 5
/// cases (17076 particles) still build.
constexpr std::uint64_t kMaxNodes = 20000;

/// The lattice build_case would build, from the same functions it uses.
bool small_enough(const latdem::io::CaseSpec& spec) {
  if (!spec.subdivisions && !spec.spacing) return true;  // build_case must refuse this itself
  latdem::LatticeGeometry g =
      spec.subdivisions ? latdem::lattice_geometry_from_subdivisions(spec.length, spec.height, *spec.subdivisions)
                        : latdem::lattice_geometry_from_spacing(spec.length, spec.height, *spec.spacing);
  if (spec.rows) g.rows = *spec.rows;
  if (g.subdivisions < 0 || g.rows < 0) return true;  // build_case must refuse this itself
  return latdem::lattice_counts(g).nodes <= kMaxNodes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const latdem::io::CaseSpec spec = latdem::io::parse_case(text, "fuzz.toml");
    if (small_enough(spec)) (void)latdem::io::build_case(spec);
  } catch (const latdem::io::CaseError&) {
    // Bad input, reported the way the command line reports it: expected.
  }
  return 0;
}
