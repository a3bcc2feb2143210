// Inputs the case-loader fuzzer found (tests/fuzz/regressions/README.md):
// each is now refused with exit status 2 and a key, quickly, or (a zero-width
// strength band) built at once.
#include <gtest/gtest.h>

#include <chrono>

#include "support/cli.hpp"

namespace {

struct Finding {
  std::string file;
  int status;
  std::string expected;
};

}  // namespace

TEST(FuzzRegressions, EveryFindingIsRefusedOrBuiltQuickly) {
  const std::vector<Finding> findings = {
      {"accepted-no-springs-dt-inf.toml", 2, "no spring left"},
      {"ub-rows-cast-to-int.toml", 2, "far too large"},
      {"ub-spacing-cast-to-int.toml", 2, "far too large"},
      {"ub-steps-cast-end-time.toml", 2, "more than 1e12"},
      {"ub-steps-cast-tiny-dt.toml", 2, "more than 1e12"},
      {"crash-540afb6b253d1c4deb56c5010f85c0a775cc8cee", 2, "time.end_time"},
      {"crash-7c731a69d7fc800c7108c9ad7ee14ea774910e96", 2, "time.end_time"},
      {"crash-a0262ab4cc1a0e5c785b3771c2d899606796a294", 2, "time.end_time"},
      {"slow-gaussian-alpha-zero.toml", 0, "time step"},
      {"ub-clipped-hex-origin-far.toml", 2, "spacings from the specimen's bounding box"},
      {"oom-cut-disc-huge-radius.toml", 0, "time step"},
      {"crash-cgal-domain-coordinates-1e150.toml", 2, "vertices[1] must lie within 1e50 m of the origin"},
      {"ub-nan-node-estimate-huge-plate.toml", 2, "hex lattice of about"},
      {"ub-nan-mesh-estimate-huge-plate.toml", 2, "mesh lattice of about"},
      {"timeout-geo-tiny-element-size.toml", 2, "nodes on its bounding box"},
      {"timeout-mesh-element-size-above-gmsh-max.toml", 2, "above Gmsh's largest, 1e+22 m"},
  };
  for (const Finding& f : findings) {
    const auto start = std::chrono::steady_clock::now();
    const auto r = latdem::test::run_latdem("check '" + std::string(LATDEM_SOURCE_DIR) + "/tests/fuzz/regressions/" + f.file + "'");
    EXPECT_EQ(r.exit_status, f.status) << f.file << "\n" << r.output;
    EXPECT_NE(r.output.find(f.expected), std::string::npos) << f.file << "\n" << r.output;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10)) << f.file;
  }
}
