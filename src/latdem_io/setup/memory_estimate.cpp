#include "latdem_io/setup/memory_estimate.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <sys/resource.h>

namespace latdem::io {

namespace {

// Measured: /usr/bin/time's maximum resident set of `latdem run --threads 1`
// over 20 steps (the peak is the build's or the first steps', not the
// length's), less the 10.6 MB of a run of 123 particles, over the particles,
// on the 2-core VM of docs/performance.md at 2.9e5-3.6e5 and 1.0e6-1.2e6
// particles (cases/plate-elastic.toml at nx = 1000 and 1900, and
// cases/plate-elastic-random.toml at L = 0.37 and 0.20 mm). The two sizes
// agree to 3 % (bytes a particle are flat in size), save the static solve,
// whose factor fills in as n log n (2 870-2 920 B at 3e5, 3 210 B at 1e6).
// Checked on other specimens (tests/cli/test_memory_estimate.cpp): the direct
// tension bar at 6.2e5 particles (1 032 B brittle), its softening twin at
// 4.0e5 (1 561 B), the disc (clipped random lattice) at 2.4e5 (757 B).
// Each figure is the larger of its measurements, rounded up to 10 B.
constexpr std::uint64_t kProgramBytes = 11'000'000;  // the binary, its libraries and the runtime's
constexpr std::uint64_t kSpringLawBytes = 370;       // k1, k2: 366-367 B (hex, both kinematics)
constexpr std::uint64_t kNormalShearBytes = 420;     // a shear spring beside each: 415 B
constexpr std::uint64_t kCentralAreaBytes = 450;     // an area term a triangle: 447 B
// The couplings a triangle, the elements' layout beside the springs' (and,
// on an irregular lattice, the indexed pass's tables): hex 742-750 B (small),
// 799 (finite); random 776-796 (small), 824-845 (finite).
constexpr std::uint64_t kTriangleSpringsSmallBytes = 800;
constexpr std::uint64_t kTriangleSpringsFiniteBytes = 850;
// [fracture]: capacities, flags and the records a spring, the elements'
// onsets. Brittle: + 230 B on hex k1 (596 against 367), + 257-262 B with
// triangle_springs (random, finite). Softening: + 195 B on hex k1 (561);
// triangle_springs + 786-790 B (the damage a spring and a triangle edge, its
// couplings' measures, the elements' thresholds).
constexpr std::uint64_t kBrittleBytes = 270;
constexpr std::uint64_t kSofteningSpringBytes = 200;
constexpr std::uint64_t kSofteningTriangleSpringsBytes = 800;
// solver = "fem": hex 353-355 B, random 380-391 B.
constexpr std::uint64_t kFemBytes = 400;
// solver = "static": the stiffness and CHOLMOD's supernodal factor (hex 2 922
// at 2.9e5, 3 214 at 1.0e6; random 2 871 at 3.6e5).
constexpr std::uint64_t kStaticBytes = 3300;
// A sequentially linear analysis (solver = "static" with [fracture]) keeps
// the factor's update workspace and the state before each event beside the
// factor: brittle hex k1 3 800 B at 2.1e5, 4 230 at 5.2e4 (a fixed workspace
// spread thinner); softening triangle_springs (random) 4 850 B at 5.6e4.
constexpr std::uint64_t kSequentiallyLinearBrittleBytes = 1000;
constexpr std::uint64_t kSequentiallyLinearSofteningBytes = 1600;
// output.vtu = true: the snapshot writer's buffers of a piece (its points,
// springs or elements and their fields), written at the first step: hex k1
// + 206 B at 4.2e5 particles (245.7 against 159.9 MB), random
// triangle_springs + 212 B at 3.6e5, the FEM + 143 B at 4.2e5.
constexpr std::uint64_t kSnapshotBytes = 220;
constexpr std::uint64_t kFemSnapshotBytes = 150;
// lattice.kind = "mesh": Gmsh's library and its own copy of the mesh, held
// while latdem builds its lattice from it. The notched beam's .geo meshed at
// element_size 2 and 1 mm (11 914 and 46 749 particles): 75.1 and 140.8 MB,
// 1 886 B a particle more and 42 MB more to start than the same run would
// hold on a random lattice.
constexpr std::uint64_t kGmshProgramBytes = 45'000'000;
constexpr std::uint64_t kGmshBytes = 1100;

// A rank's window of an irregular lattice (build_case_window): every rank
// builds the whole triangulation first (the Delaunay strip by strip, then
// its edges), lets it go, then builds its window's model. The build's peak,
// a particle of the whole: 146-149 B measured (cases/plate-elastic-random.toml
// at 4.1e5 and 4.1e6 particles: 61 MB, and 611 MB on each of 4 ranks); a
// clipped hex lattice's is taken the same (not measured: such lattices
// mostly come as one band). Rank 0 of a case that breaks keeps the whole
// triangulation: its positions, triangles and edges, 91 B a particle.
constexpr std::uint64_t kWholeTriangulationBuildBytes = 150;
constexpr std::uint64_t kKeptTriangulationBytes = 91;

/// The model's, the passes' and the state's, the snapshots' buffers apart.
std::uint64_t held_bytes_per_particle(const CaseSpec& spec) {
  // The static solve builds no pass's layout; its factor is what it holds.
  if (spec.solver == Solver::statics) {
    if (!spec.fracture.enabled) return kStaticBytes;
    return kStaticBytes + (spec.fracture.softening == Softening::none ? kSequentiallyLinearBrittleBytes
                                                                      : kSequentiallyLinearSofteningBytes);
  }
  std::uint64_t bytes = kSpringLawBytes;
  switch (spec.spring_model) {
    case SpringModel::k1:
    case SpringModel::k2:
      break;
    case SpringModel::normal_shear:
      bytes = kNormalShearBytes;
      break;
    case SpringModel::central_area:
      bytes = kCentralAreaBytes;
      break;
    case SpringModel::triangle_springs:
      bytes = spec.kinematics == Kinematics::finite ? kTriangleSpringsFiniteBytes : kTriangleSpringsSmallBytes;
      break;
  }
  if (spec.fracture.enabled) {
    if (spec.fracture.softening == Softening::none) {
      bytes += kBrittleBytes;
    } else {
      bytes +=
          spec.spring_model == SpringModel::triangle_springs ? kSofteningTriangleSpringsBytes : kSofteningSpringBytes;
    }
  }
  return bytes;
}

/// Bytes a particle holds at its peak, the program's own and Gmsh's apart.
std::uint64_t bytes_per_particle(const CaseSpec& spec) {
  if (spec.solver == Solver::fem) return kFemBytes + (spec.write_vtu ? kFemSnapshotBytes : 0);
  return held_bytes_per_particle(spec) + (spec.write_vtu ? kSnapshotBytes : 0);
}

}  // namespace

std::uint64_t estimated_memory_bytes(std::uint64_t particles, const CaseSpec& spec) {
  const bool gmsh = spec.lattice_kind == LatticeKind::mesh;
  return kProgramBytes + (gmsh ? kGmshProgramBytes : 0) +
         (bytes_per_particle(spec) + (gmsh ? kGmshBytes : 0)) * particles;
}

std::uint64_t estimated_whole_build_bytes(std::uint64_t whole_particles, const CaseSpec& spec) {
  const bool gmsh = spec.lattice_kind == LatticeKind::mesh;
  return kProgramBytes + (gmsh ? kGmshProgramBytes + kGmshBytes * whole_particles : 0) +
         kWholeTriangulationBuildBytes * whole_particles;
}

std::uint64_t estimated_window_bytes(std::uint64_t window_particles, std::uint64_t whole_particles,
                                     const CaseSpec& spec, bool keeps_whole) {
  // The whole's build (with Gmsh's copy of the mesh), then the window's run.
  const std::uint64_t build = estimated_whole_build_bytes(whole_particles, spec);
  const std::uint64_t run = kProgramBytes + bytes_per_particle(spec) * window_particles +
                            (keeps_whole ? kKeptTriangulationBytes * whole_particles : 0);
  return std::max(build, run);
}

std::string memory_words(std::uint64_t bytes) {
  const auto b = static_cast<double>(bytes);
  return b < 1e9 ? fmt::format("{:.3g} MB", b / 1e6) : fmt::format("{:.3g} GB", b / 1e9);
}

std::uint64_t peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux: kilobytes
}

}  // namespace latdem::io
