// libFuzzer harness for the case-file loader: any bytes go through
// latdem::io::parse_case, and a case that parses is built with
// latdem::io::build_case when its lattice is small (or far too big for any
// machine, which build_case must refuse). A case whose .geo parse_case would
// mesh into a big lattice is skipped. A CaseError is the
// expected answer to bad input; any other exception, a sanitizer report, a
// hang or an allocation above libFuzzer's -rss_limit_mb is a finding.
// Built by tests/fuzz/CMakeLists.txt (LATDEM_FUZZ=ON, clang); run by
// scripts/fuzz.sh.
#include <toml++/toml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "latdem/lattice/hex_lattice.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/setup/case_setup.hpp"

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

/// Whether the case meshes a .geo at a lattice.element_size that gives more
/// than about kMaxNodes nodes: parse_case has Gmsh mesh it then and there,
/// before worth_building can look at the lattice, and Gmsh takes minutes for
/// a million nodes. (The .geo files the dictionary names, in tests/data/gmsh
/// and cases/meshes, span at most 1 x 0.5 m.) Read with toml++ itself, so a
/// key given any way TOML allows is seen; text that does not parse is left
/// to parse_case.
bool meshes_a_big_geo(std::string_view text) {
  try {
    const toml::table root = toml::parse(text);
    const auto size = root["lattice"]["element_size"].value<double>();
    const auto file = root["lattice"]["file"].value<std::string>();
    if (!size || !file || file->size() < 4) return false;
    std::string extension = file->substr(file->size() - 4);
    for (char& ch : extension) ch = static_cast<char>(ch >= 'A' && ch <= 'Z' ? ch - 'A' + 'a' : ch);
    const double smallest = std::sqrt(2.0 * 1.0 * 0.5 / (std::sqrt(3.0) * static_cast<double>(kMaxNodes)));
    return extension == ".geo" && *size < smallest;
  } catch (const toml::parse_error&) {
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  if (meshes_a_big_geo(text)) return 0;
  try {
    const latdem::io::CaseSpec spec = latdem::io::parse_case(text, "fuzz.toml");
    if (worth_building(spec)) (void)latdem::io::build_case(spec);
  } catch (const latdem::io::CaseError&) {
    // Bad input, reported the way the command line reports it: expected.
  }
  return 0;
}
