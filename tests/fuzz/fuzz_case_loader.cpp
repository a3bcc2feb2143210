// libFuzzer harness for the case-file loader: any bytes go through
// latdem::io::parse_case, and a case that parses is built with
// latdem::io::build_case when its lattice is small (or far too big for any
// machine, which build_case must refuse). A CaseError is the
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
/// builder's checks, not allocating what the case asks for. Small, so that
/// the fuzzer runs fast: a random lattice of 20000 nodes takes about 2 s
/// under the sanitizers, one of 4000 a few tenths (the cases/ seeds
/// that are larger build once their spacing is mutated up).
constexpr std::uint64_t kMaxNodes = 4000;
/// Lattices above this many nodes (160 PB at build_case's 160 bytes a node)
/// fit no machine: build_case must refuse them before allocating anything, so
/// they are built too, to test that refusal.
constexpr double kRefusedNodes = 1e15;

/// Whether to call build_case: for lattices of at most kMaxNodes, counted
/// with latdem::lattice_counts, and for those of more than kRefusedNodes.
/// The size is first estimated in floating point, so that no value a case
/// gives overflows a cast here: lattice_geometry_from_* cast H/L and the rows
/// to int, and only build_case's own checks keep huge values from them.
bool worth_building(const latdem::io::CaseSpec& spec) {
  if (!spec.subdivisions && !spec.spacing) return true;  // build_case must refuse this itself
  const double spacing = spec.subdivisions ? spec.length / *spec.subdivisions : *spec.spacing;
  const double nx = spec.subdivisions ? *spec.subdivisions : spec.length / spacing;
  const double rows_that_fit = spec.height / (spacing * 0.8660254037844386) + 1;
  const double estimate = (spec.rows ? *spec.rows : rows_that_fit) * (nx + 1);
  if (estimate > kRefusedNodes) return true;  // inf too
  if (!(estimate <= 1e6)) return false;       // too big to build, and nan
  // lattice.rows given, but B / (L sqrt(3)/2) huge: build_case must not cast it.
  if (rows_that_fit > 1e6) return estimate <= static_cast<double>(kMaxNodes);
  latdem::LatticeGeometry g =
      spec.subdivisions ? latdem::lattice_geometry_from_subdivisions(spec.length, spec.height, *spec.subdivisions)
                        : latdem::lattice_geometry_from_spacing(spec.length, spec.height, *spec.spacing);
  if (spec.rows) g.rows = *spec.rows;
  if (g.subdivisions < 2 || g.rows < 2) return true;  // build_case must refuse this itself
  return latdem::lattice_counts(g).nodes <= kMaxNodes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const latdem::io::CaseSpec spec = latdem::io::parse_case(text, "fuzz.toml");
    if (worth_building(spec)) (void)latdem::io::build_case(spec);
  } catch (const latdem::io::CaseError&) {
    // Bad input, reported the way the command line reports it: expected.
  }
  return 0;
}
