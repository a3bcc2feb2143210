// Micro-benchmarks of the kernels of one step (docs/performance.md):
//   SpringForces/<kinematics>/<particles>   latdem::compute_spring_forces (the
//       serial spring pass) on the Section 4 plate's lattice (aspect 4:1, k1
//       springs) refined to about 1e4, 1e5 and 1e6 particles, with small
//       random displacements
//   LatticeForces/<kinematics>/<particles>/<threads>   latdem::compute_lattice_forces
//       over the spring runs (spring_runs.hpp), the vector pass of the step, on
//       1 and 2 OpenMP threads (it goes parallel above 50000 springs); the
//       step itself runs the same kernel band by band (bench/scaling)
//   KickFirstHalfAndDrift, KickSecondHalf /<particles>/<threads>   the
//       velocity-Verlet kernels over the whole arrays (parallel from kThreadsPayFromParticles
//       particles; the step runs them band by band)
//   RandomLatticeForces/small/<particles>, TriangleElementForces/small/<particles>
//       the same random plate (Poisson disc + Delaunay, triangle_springs,
//       about 1e5 and 1e6 particles) by the step's pass (the indexed springs,
//       then the couplings, then the scatter) and by the triangle-element
//       kernel (triangle_elements.hpp), on one thread
//   Triad/<elements>/<threads>               a[i] = b[i] + s c[i] (STREAM's triad)
//       on arrays from cache size to far beyond it: the memory bandwidth the
//       kernels above can hope for, measured in the same run
// Counters: particles/s or elements/s, and bytes/s counting each array a
// kernel reads or writes once per element (no write-allocate), the way STREAM
// counts the triad (24 bytes per element); G = 1e9.
#include <benchmark/benchmark.h>

#include <omp.h>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "latdem/dem/force_layout.hpp"
#include "latdem/dem/lattice_forces.hpp"
#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/spring_runs.hpp"
#include "latdem/dem/triangle_elements.hpp"
#include "latdem/dem/velocity_verlet.hpp"
#include "latdem/lattice/hex_lattice.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "latdem/material/material.hpp"

namespace {

using latdem::Kinematics;
using latdem::Vec2;

/// The plate of cases/plate-elastic.toml with nx chosen for about `particles` particles.
latdem::HexLattice plate_lattice(std::int64_t particles) {
  int nx = 8;
  while (latdem::lattice_counts(latdem::lattice_geometry_from_subdivisions(0.4, 0.1, nx)).nodes <
         static_cast<std::uint64_t>(particles))
    nx = std::max(nx + 1, static_cast<int>(nx * 1.01));
  return latdem::build_hex_lattice(latdem::lattice_geometry_from_subdivisions(0.4, 0.1, nx));
}

struct Plate {
  latdem::LatticeModel model;
  latdem::ForceLayout layout;  ///< the runs the step reads
  std::vector<Vec2> u, v, f;
};

/// The Section 4 plate's material (cases/plate-elastic.toml).
latdem::Material plate_material() {
  latdem::Material material;
  material.youngs_modulus = 17.1e9;
  material.poisson_ratio = 0.33;
  material.density = 2500.0;
  material.thickness = 0.01;
  return material;
}

Plate make_plate(std::int64_t particles, Kinematics kinematics) {
  const latdem::HexLattice lattice = plate_lattice(particles);
  const latdem::Material material = plate_material();
  Plate p;
  p.model = latdem::build_lattice_model(lattice, material,
                                        {latdem::SpringModel::k1, kinematics, latdem::BoundaryTreatment::paper});
  const std::size_t n = p.model.node_count();
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> jitter(-1e-4 * lattice.geometry.spacing, 1e-4 * lattice.geometry.spacing);
  p.u.resize(n);
  p.v.resize(n);
  p.f.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.u[k] = {jitter(random), jitter(random)};
    p.v[k] = {jitter(random), jitter(random)};
  }
  latdem::compute_spring_forces(p.model.springs, kinematics, p.u, p.f);
  p.layout.runs = latdem::build_spring_runs(p.model.springs, p.model.schedule);
  return p;
}

void set_counters(benchmark::State& state, std::size_t particles, double bytes_per_particle) {
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(particles);
  state.counters["particles_per_s"] =
      benchmark::Counter(iterations * static_cast<double>(particles), benchmark::Counter::kIsRate);
  state.counters["bytes_per_s"] = benchmark::Counter(iterations * static_cast<double>(particles) * bytes_per_particle,
                                                     benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
}

template <Kinematics kKinematics>
void SpringForces(benchmark::State& state) {
  Plate p = make_plate(state.range(0), kKinematics);
  const std::size_t n = p.model.node_count(), springs = p.model.springs.size();
  for (auto _ : state) {
    latdem::compute_spring_forces(p.model.springs, kKinematics, p.u, p.f);
    benchmark::DoNotOptimize(p.f.data());
    benchmark::ClobberMemory();
  }
  // f zeroed (16 B), u read (16), f read and written (32); per spring node_i,
  // node_j (8), n0 (16), K (8), and L (8) for finite kinematics.
  const double per_spring = kKinematics == Kinematics::small ? 32.0 : 40.0;
  const double springs_per_particle = static_cast<double>(springs) / static_cast<double>(n);
  set_counters(state, n, 64.0 + per_spring * springs_per_particle);
  state.counters["springs"] = static_cast<double>(springs);
}

template <Kinematics kKinematics>
void LatticeForces(benchmark::State& state) {
  Plate p = make_plate(state.range(0), kKinematics);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  latdem::ForceWorkspace workspace;
  const std::size_t n = p.model.node_count(), springs = p.model.springs.size();
  for (auto _ : state) {
    latdem::compute_lattice_forces(p.model, p.u, p.f, nullptr, false, &workspace, &p.layout);
    benchmark::DoNotOptimize(p.f.data());
    benchmark::ClobberMemory();
  }
  // f zeroed (16 B), u read (16), f read and written (32); per spring its K (8).
  set_counters(state, n, 64.0 + 8.0 * static_cast<double>(springs) / static_cast<double>(n));
}

/// The plate of the random lattice's rows in docs/performance.md, 0.4 x 0.1 m,
/// with about `particles` particles (the density measured on a coarser one).
struct RandomPlate {
  latdem::LatticeModel model;
  latdem::ForceLayout layout;
  std::vector<Vec2> u, f;
};

const RandomPlate& random_plate(std::int64_t particles) {
  static std::map<std::int64_t, RandomPlate> plates;
  if (const auto it = plates.find(particles); it != plates.end()) return it->second;
  const double guess = std::sqrt(0.04 / static_cast<double>(particles));
  const latdem::Triangulation probe = latdem::build_random_lattice({0.4, 0.1, 10.0 * guess, 1});
  const double spacing =
      10.0 * guess * std::sqrt(static_cast<double>(probe.node_count()) / static_cast<double>(particles));
  const latdem::Material material = plate_material();
  RandomPlate p;
  p.model = latdem::build_lattice_model(
      latdem::build_random_lattice({0.4, 0.1, spacing, 1}), material,
      {latdem::SpringModel::triangle_springs, Kinematics::small, latdem::BoundaryTreatment::consistent});
  p.layout = latdem::build_force_layout(p.model, false, false);
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> jitter(-1e-4 * spacing, 1e-4 * spacing);
  p.u.resize(p.model.node_count());
  p.f.resize(p.model.node_count());
  for (Vec2& x : p.u) x = {jitter(random), jitter(random)};
  return plates.emplace(particles, std::move(p)).first->second;
}

void RandomLatticeForces(benchmark::State& state) {
  const RandomPlate& p = random_plate(state.range(0));
  omp_set_num_threads(1);
  std::vector<Vec2> f(p.model.node_count());
  latdem::ForceWorkspace workspace;
  for (auto _ : state) {
    latdem::compute_lattice_forces(p.model, p.u, f, nullptr, false, &workspace, &p.layout);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, p.model.node_count(), 0.0);
  state.counters["triangles"] = static_cast<double>(p.model.couplings.size());
}

void TriangleElementForces(benchmark::State& state) {
  const RandomPlate& p = random_plate(state.range(0));
  const latdem::TriangleElements elements = latdem::build_triangle_elements(p.model);
  std::vector<Vec2> f(p.model.node_count());
  std::vector<double> corner;
  for (auto _ : state) {
    latdem::compute_triangle_element_forces(elements, p.u, f, corner, false);
    benchmark::DoNotOptimize(f.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, p.model.node_count(), 0.0);
  state.counters["triangles"] = static_cast<double>(elements.triangles);
}

void KickFirstHalfAndDrift(benchmark::State& state) {
  Plate p = make_plate(state.range(0), Kinematics::small);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  for (auto _ : state) {
    // A tiny dt keeps v and u from growing over millions of calls.
    latdem::kick_first_half_and_drift(p.u, p.v, p.f, p.model.inverse_mass, 1e-30, 0.0);
    benchmark::ClobberMemory();
  }
  set_counters(state, p.model.node_count(), 88.0);  // u, v, f, 1/m read; u, v written
}

void KickSecondHalf(benchmark::State& state) {
  Plate p = make_plate(state.range(0), Kinematics::small);
  omp_set_num_threads(static_cast<int>(state.range(1)));
  for (auto _ : state) {
    latdem::kick_second_half(p.v, p.f, p.model.inverse_mass, 4.5e-8, 0.0);
    benchmark::ClobberMemory();
  }
  set_counters(state, p.model.node_count(), 56.0);
}

void Triad(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 3.0;
  const int threads = static_cast<int>(state.range(1));
  const auto count = static_cast<std::ptrdiff_t>(n);
  for (auto _ : state) {
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::ptrdiff_t i = 0; i < count; ++i) pa[i] = pb[i] + s * pc[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  const auto iterations = static_cast<double>(state.iterations());
  state.counters["array_MiB"] = static_cast<double>(n * sizeof(double)) / (1 << 20);
  state.counters["bytes_per_s"] = benchmark::Counter(iterations * static_cast<double>(n) * 24.0,
                                                     benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
}

void Sizes(benchmark::internal::Benchmark* b) {
  b->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMicrosecond);
}

void SizesAndThreads(benchmark::internal::Benchmark* b) {
  b->ArgNames({"particles", "threads"})->Unit(benchmark::kMicrosecond);
  for (const std::int64_t n : {10'000, 100'000, 1'000'000})
    for (const std::int64_t t : {1, 2}) b->Args({n, t});
}

}  // namespace

BENCHMARK(SpringForces<Kinematics::small>)->Name("SpringForces/small")->Apply(Sizes);
BENCHMARK(SpringForces<Kinematics::finite>)->Name("SpringForces/finite")->Apply(Sizes);
BENCHMARK(LatticeForces<Kinematics::small>)->Name("LatticeForces/small")->Apply(SizesAndThreads)->UseRealTime();
BENCHMARK(LatticeForces<Kinematics::finite>)->Name("LatticeForces/finite")->Apply(SizesAndThreads)->UseRealTime();
BENCHMARK(RandomLatticeForces)
    ->Name("RandomLatticeForces/small")
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(TriangleElementForces)
    ->Name("TriangleElementForces/small")
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(KickFirstHalfAndDrift)->Apply(SizesAndThreads)->UseRealTime();
BENCHMARK(KickSecondHalf)->Apply(SizesAndThreads)->UseRealTime();
// 8 MiB per array (3 arrays: 24 MiB), 128 MiB and 1 GiB, on 1 and 2 threads.
BENCHMARK(Triad)
    ->ArgNames({"elements", "threads"})
    ->Args({1 << 20, 1})
    ->Args({1 << 20, 2})
    ->Args({1 << 24, 1})
    ->Args({1 << 24, 2})
    ->Args({1 << 27, 1})
    ->Args({1 << 27, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
