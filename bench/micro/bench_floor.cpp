// The Section 4 plate's floor (docs/performance.md, "The plate's floor"):
// what this core can do at best for the two things every particle-step of
// the plate must do, each measured alone, in the vector versions latdem's
// passes run (AVX-512 here):
//   SqrtAndDivide/<lanes>      per spring of finite kinematics, the square
//       root of d . d and the division 1 / |d| (spring_runs.cpp), eight
//       springs a vector, on arrays in L1: the arithmetic no layout removes
//   StepTraffic/<particles>    the loads and stores of a fused step, 128 B per
//       particle-step (u, v, f and 1/m through the kicks, u read by the
//       springs, f written: "Bytes per particle-step" in performance.md), as
//       one stream over arrays of the plate's size, which sit in L2
//   PaperPlateStep/<kinematics>   the Section 4 plate's whole step
//       (cases/plate-elastic.toml, 4681 particles, Simulation::step, one
//       thread), in the same run
// Counters: springs/s or particles/s, and bytes/s; G = 1e9.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

#include "latdem/core/simd.hpp"
#include "latdem/core/vector_versions.hpp"
#include "latdem/dem/simulation.hpp"
#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace {

using latdem::simd::v8;

/// d2 -> (sqrt(d2), 1 / sqrt(d2)) for n values (a multiple of 8), as the finite pass forms len and inv.
LATDEM_VECTOR_VERSIONS [[gnu::noinline]] void sqrt_and_divide(const double* __restrict d2, double* __restrict len,
                                                              double* __restrict inv, std::size_t n) {
  for (std::size_t k = 0; k < n; k += 8) {
    const v8 l = latdem::simd::sqrt(latdem::simd::load(d2 + k));
    latdem::simd::store(len + k, l);
    latdem::simd::store(inv + k, 1.0 / l);
  }
}

void SqrtAndDivide(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> d2(n), len(n), inv(n);
  for (std::size_t k = 0; k < n; ++k) d2[k] = 1.0 + 1e-3 * static_cast<double>(k % 97);
  for (auto _ : state) {
    sqrt_and_divide(d2.data(), len.data(), inv.data(), n);
    benchmark::DoNotOptimize(inv.data());
    benchmark::ClobberMemory();
  }
  state.counters["springs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(n), benchmark::Counter::kIsRate);
}

/// A step's traffic per particle: read u, v, f, 1/m and write u, v (the
/// first kick and drift), read u (springs), write f, read f, v, 1/m and
/// write v (second kick): 16 doubles, 128 B. Here as one stream of the
/// same arrays (u, v, f read and written, 1/m read), four particles a
/// vector (`particles` a multiple of 4).
LATDEM_VECTOR_VERSIONS [[gnu::noinline]] void step_traffic(double* __restrict u, double* __restrict v,
                                                           double* __restrict f, const double* __restrict inverse_mass,
                                                           std::size_t particles) {
  for (std::size_t k = 0; k < 2 * particles; k += 8) {
    const v8 m = latdem::simd::pairs(latdem::simd::load4(inverse_mass + k / 2));
    const v8 vk = latdem::simd::load(v + k) + 1e-30 * m * latdem::simd::load(f + k);
    const v8 uk = latdem::simd::load(u + k) + 1e-30 * vk;
    latdem::simd::store(u + k, uk);
    latdem::simd::store(v + k, vk);
    latdem::simd::store(f + k, -1e-30 * uk);
  }
}

void StepTraffic(benchmark::State& state) {
  const auto particles = static_cast<std::size_t>(state.range(0));
  const std::size_t padded = (particles + 3) / 4 * 4;  // whole vectors of four particles
  std::vector<double> u(2 * padded, 0.0), v(2 * padded, 0.0), f(2 * padded, 1.0), m(padded, 1.0);
  for (auto _ : state) {
    step_traffic(u.data(), v.data(), f.data(), m.data(), padded);
    benchmark::ClobberMemory();
  }
  // This stream moves 56 B per particle (u, v, f read and written, 1/m
  // read); a step moves 128 B: the counter is the rate at 56 B, the floor
  // takes 128 B at that rate.
  const double per_s = static_cast<double>(state.iterations()) * static_cast<double>(particles);
  state.counters["particles_per_s"] = benchmark::Counter(per_s, benchmark::Counter::kIsRate);
  state.counters["bytes_per_s"] =
      benchmark::Counter(per_s * 56.0, benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
}

template <latdem::Kinematics kKinematics>
void PaperPlateStep(benchmark::State& state) {
  const std::string kinematics = kKinematics == latdem::Kinematics::small ? "small" : "finite";
  latdem::io::CaseSpec spec =
      latdem::io::load_case(LATDEM_SOURCE_DIR "/cases/plate-elastic.toml", {"springs.kinematics=" + kinematics});
  latdem::io::BuiltCase c = latdem::io::build_case(spec);
  omp_set_num_threads(1);
  latdem::Simulation sim(std::move(c.setup));
  // Past the first wave, so that every spring is stretched (the run's 44069 steps stay in the linear range).
  for (int k = 0; k < 2000; ++k) sim.step();
  for (auto _ : state) sim.step();
  state.counters["particles_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(sim.displacement().size()),
                         benchmark::Counter::kIsRate);
}

}  // namespace

// 4096 springs: 96 KiB in three arrays, in L2 (the loads are not what is timed: 3 per 2 operations).
BENCHMARK(SqrtAndDivide)->Arg(4096)->Unit(benchmark::kMicrosecond);
BENCHMARK(StepTraffic)->Arg(4681)->Unit(benchmark::kMicrosecond);
BENCHMARK(PaperPlateStep<latdem::Kinematics::small>)->Name("PaperPlateStep/small")->Unit(benchmark::kMicrosecond);
BENCHMARK(PaperPlateStep<latdem::Kinematics::finite>)->Name("PaperPlateStep/finite")->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
