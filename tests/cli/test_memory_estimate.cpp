// What a run is estimated to hold before it allocates anything (the figure a
// too large lattice is refused by, and `latdem check --ranks N` says) is what
// it then holds: summary.json's peak resident set against its estimate, on
// specimens, sizes and laws the estimate's bytes a particle were not
// measured on (memory_estimate.cpp: the plates at 3e5 and 1e6 particles).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace fs = std::filesystem;
using latdem::test::run_latdem;
using latdem::test::TempDir;

namespace {

struct Specimen {
  const char* name;
  const char* arguments;   ///< the case and its overrides
  bool snapshots = false;  ///< VTU snapshots (the first step's and the last)
};

class MemoryEstimate : public ::testing::TestWithParam<Specimen> {};

// Each 4e4-1.2e5 particles: large enough that the model, not the program,
// is most of what a run holds, and a few seconds a run.
const Specimen kSpecimens[] = {
    {"HexK1", "cases/plate-elastic.toml --set lattice.subdivisions=600 --set time.steps=20"},
    {"HexK1WithSnapshots", "cases/plate-elastic.toml --set lattice.subdivisions=600 --set time.steps=20", true},
    {"RandomTriangleSpringsWithSnapshots",
     "cases/plate-elastic-random.toml --set lattice.spacing=6.5e-4 --set time.end_time=1e-6", true},
    {"RandomTriangleSprings", "cases/plate-elastic-random.toml --set lattice.spacing=6.5e-4 --set time.end_time=1e-6"},
    {"SofteningBar", "cases/direct-tension-softening.toml --set lattice.spacing=3e-4 --set time.end_time=1e-6"},
    {"BrittleDisc",
     "cases/brazilian-disc.toml --set lattice.spacing=5e-4 --set time.end_time=1e-6 "
     "--set fracture.tensile_strength=3e6"},
    {"HexNotchedBeamBrittle",
     "cases/notched-beam-3pb-fracture.toml --set lattice.spacing=1e-3 --set time.end_time=2e-6"},
    {"GmshMesh", "cases/notched-beam-3pb-mesh.toml --set lattice.element_size=1.5e-3 --set time.end_time=2e-6"},
    {"Fem", "cases/plate-elastic-random.toml --set lattice.spacing=6.5e-4 --set time.end_time=1e-6 --set solver=fem"},
    {"StaticSolve",
     "cases/plate-elastic.toml --set lattice.subdivisions=600 --set time.steps=20 --set solver=static "
     "--set time.damping=0"},
    {"SequentiallyLinear",
     "cases/notched-beam-3pb-fracture.toml --set lattice.spacing=1e-3 --set solver=static "
     "--set time.damping=0 --set stop.breaks=20"},
};

}  // namespace

TEST_P(MemoryEstimate, IsWhatTheRunHoldsAtItsPeak) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory and quarantine are not what a run holds";
#endif
  const Specimen& s = GetParam();
  TempDir out(std::string("memory-") + s.name);
  const auto r = run_latdem(std::string("run ") + s.arguments + " --threads 1 --set output.vtu=" +
                                (s.snapshots ? "true" : "false") + " --out '" + out.path().string() + "'",
                            LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  std::ifstream in(out.path() / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const auto peak = summary["memory"]["peak_resident_bytes"].get<double>();
  const auto estimate = summary["memory"]["estimated_bytes"].get<double>();
  // Not below what it takes by more than 10 % (a refusal by it must not let
  // a run that cannot fit start), nor so far above it that it refuses runs
  // that would fit.
  EXPECT_LE(peak, 1.10 * estimate) << s.name << ": " << peak / 1e6 << " MB held, " << estimate / 1e6 << " MB estimated";
  EXPECT_GE(peak, 0.70 * estimate) << s.name << ": " << peak / 1e6 << " MB held, " << estimate / 1e6 << " MB estimated";
}

INSTANTIATE_TEST_SUITE_P(Specimens, MemoryEstimate, ::testing::ValuesIn(kSpecimens),
                         [](const ::testing::TestParamInfo<Specimen>& p) { return std::string(p.param.name); });
