// Times a full Simulation::step (the fused sweep: kick, drift, walls, forces,
// kick, band by band) on the Section 4 plate (cases/plate-elastic.toml,
// dt = "auto") refined to about 1e4, 1e5, 1e6 and 4e6 particles, with small
// and finite kinematics, on 1 and on all OpenMP threads, and
// compares it with the memory bandwidth of a STREAM-like triad measured in the
// same run on as many threads (docs/performance.md explains the byte count).
//
//   latdem_bench_scaling [--sizes 1e4,1e5,1e6,4e6] [--kinematics small,finite]
//                        [--threads 1,2] [--step fused,passes] [--min-time SECONDS]
//                        [--triad-mib MIB] [--lattice hex,hex-triangles,random,random-breakable]
//
// --lattice random runs the same plate on a random lattice
// (build_random_lattice, springs.model = "triangle_springs" with its edge
// couplings, the consistent boundary) of about the same particle count, the
// walls on its left and right edges as on the regular one; hex-triangles
// the regular lattice with that law (springs.model = "triangle_springs"),
// so that one law is timed on both lattices. With hex and random, the
// table ends with the ratios random / hex (and random / hex-triangles) of
// particle-steps/s. random-breakable is the random plate whose springs can
// break (capacities too high to be reached): what the rupture test costs.
//
// --step passes times the same step as separate passes over the whole arrays
// (SimulationSetup::fused_step = false): what the fused sweep saves.
//
// Prints a Markdown table on stdout (and each row on stderr as it is measured).
// A timed batch during which other processes used CPU is left out (column
// "clean batches"); a row is flagged when every batch was disturbed.
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "latdem/dem/simulation.hpp"
#include "latdem/dem/stability.hpp"
#include "latdem/lattice/random_lattice.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// CPU seconds the other processes of the machine have used so far: all CPU
/// time in /proc/stat minus this process's. On a machine whose cores are
/// shared, another process slows this one down while it still shows 100 %
/// CPU, so a timed batch during which this grows is thrown away.
double others_cpu_seconds() {
  std::FILE* f = std::fopen("/proc/stat", "r");
  if (f == nullptr) return 0.0;
  unsigned long long user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0;
  const int got =
      std::fscanf(f, "cpu %llu %llu %llu %llu %llu %llu %llu", &user, &nice, &system, &idle, &iowait, &irq, &softirq);
  std::fclose(f);
  if (got != 7) return 0.0;
  const double all =
      static_cast<double>(user + nice + system + irq + softirq) / static_cast<double>(sysconf(_SC_CLK_TCK));
  rusage self{};
  getrusage(RUSAGE_SELF, &self);
  const double mine = static_cast<double>(self.ru_utime.tv_sec + self.ru_stime.tv_sec) +
                      1e-6 * static_cast<double>(self.ru_utime.tv_usec + self.ru_stime.tv_usec);
  return all - mine;
}

/// Bytes the step's arrays hold per particle (LatticeModel, SpringArrays, the force layout, Simulation state).
double held_bytes_per_particle(const latdem::Simulation& sim) {
  const auto& m = sim.model();
  const double n = static_cast<double>(m.node_count());
  const auto& s = m.springs;
  const double model = static_cast<double>(m.reference_position.size() * sizeof(latdem::Vec2) +
                                           m.mass.size() * sizeof(double) + m.inverse_mass.size() * sizeof(double));
  const double spring_arrays =
      static_cast<double>(s.node_i.size() * sizeof(latdem::NodeId) + s.node_j.size() * sizeof(latdem::NodeId) +
                          s.rest_direction.size() * sizeof(latdem::Vec2) + s.rest_length.size() * sizeof(double) +
                          s.stiffness_normal.size() * sizeof(double) + s.stiffness_shear.size() * sizeof(double));
  // The force pass's own copy: the springs as runs, their stiffness and id per slot.
  const auto& r = sim.layout().runs;
  const double runs = static_cast<double>(
      r.runs.size() * sizeof(latdem::SpringRun) + r.stiffness_normal.size() * sizeof(double) +
      r.stiffness_shear.size() * sizeof(double) + r.spring_of_slot.size() * sizeof(latdem::SpringId));
  // Or the indexed pass's copy (irregular lattices), and the couplings.
  const auto& x = sim.layout().indexed;
  const auto bytes = [](const auto& v) { return static_cast<double>(v.size() * sizeof(v[0])); };
  const double indexed = bytes(x.node_i) + bytes(x.node_j) + bytes(x.rest) + bytes(x.rest_length) +
                         bytes(x.stiffness_normal) + bytes(x.capacity) + bytes(x.spring_of_slot) +
                         bytes(x.triangle_edges) + bytes(x.coupling) + bytes(m.couplings.springs) +
                         bytes(m.couplings.coupling);
  // Or the triangles' elements (their corners, directions, stiffnesses,
  // scatter rows; where springs can break, each edge's spring and the
  // recorders, and the pass's state beside them: a float onset an edge and
  // a mask a block).
  double elements = 0.0;
  for (const auto& e : sim.layout().elements) {
    elements += bytes(e.corner) + bytes(e.direction) + bytes(e.stiffness) + bytes(e.rest_length) + bytes(e.row_node) +
                bytes(e.row_entry) + bytes(e.row_chunk) + bytes(e.spring) + bytes(e.recorder);
    if (e.breakable()) elements += bytes(e.spring) + bytes(e.recorder);  // the state: as many floats and masks
  }
  const double state = 4.0 * n * static_cast<double>(sizeof(latdem::Vec2));  // u, v, f and the free-component mask
  return (model + spring_arrays + runs + indexed + elements + state) / n;
}

/// Best triad bandwidth a[i] = b[i] + s c[i] on `threads` OpenMP threads over
/// `reps` undisturbed sweeps (at most 4 reps tries), bytes/s (24 bytes per
/// element, as STREAM counts it).
double triad_bandwidth(std::size_t mib_per_array, int threads, int reps) {
  const std::size_t n = mib_per_array * (1u << 20) / sizeof(double);
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double best = 1e300, best_any = 1e300;
  const auto count = static_cast<std::ptrdiff_t>(n);
  for (int r = 0, good = 0; good < reps && r < 4 * reps; ++r) {
    const double others0 = others_cpu_seconds();
    const auto start = Clock::now();
    double* __restrict pa = a.data();
    const double* __restrict pb = b.data();
    const double* __restrict pc = c.data();
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::ptrdiff_t i = 0; i < count; ++i) pa[i] = pb[i] + 3.0 * pc[i];
    const double t = seconds_since(start);
    best_any = std::min(best_any, t);
    if (others_cpu_seconds() - others0 > 0.02 * t) continue;
    ++good;
    best = std::min(best, t);
  }
  volatile double sink = a[n / 2];
  (void)sink;
  return 24.0 * static_cast<double>(n) / (best < 1e300 ? best : best_any);
}

/// nx of the 400 x 100 mm plate with the fewest particles >= target.
int subdivisions_for(double target) {
  int nx = 8;
  while (static_cast<double>(latdem::lattice_counts(latdem::lattice_geometry_from_subdivisions(0.4, 0.1, nx)).nodes) <
         target)
    ++nx;
  return nx;
}

/// Bytes one step moves between memory and the cores per particle
/// (docs/performance.md): the fused step sweeps the lattice once, band by
/// band, and each band's arrays stay in the cache from its first kick to its
/// second: u, v and f read and written (96), 1/m read (8), and per spring
/// its stiffness (8; the runs hold the rest). The same for both kinematics.
/// The step by passes (--step passes) goes over the whole arrays three
/// times instead: kick and drift (u, v, f, 1/m read, u, v written: 88), the
/// force pass (f cleared 16, u read 16, f read and written 32), the second
/// kick (v, f, 1/m read, v written: 56), and K per spring.
double bytes_per_particle_step(double springs_per_particle, bool fused) {
  return (fused ? 96.0 + 8.0 : 88.0 + 64.0 + 56.0) + 8.0 * springs_per_particle;
}

/// The spacing of a random lattice over the plate with about `target` particles.
double random_spacing_for(double length, double height, double target) {
  double lo = 1e-6, hi = std::min(length, height) / 2;
  for (int k = 0; k < 60; ++k) {
    const double mid = std::sqrt(lo * hi);
    const auto nodes = static_cast<double>(latdem::random_lattice_node_estimate({length, height, mid, 1}));
    (nodes > target ? lo : hi) = mid;
  }
  return hi;
}

/// The case's plate on a random lattice of about `target` particles:
/// triangle_springs (with couplings), the consistent boundary, AB clamped,
/// CD pushed as in the case, dt at the case's safety factor of the bound.
latdem::SimulationSetup random_plate(const latdem::io::CaseSpec& spec, double target, std::size_t& springs,
                                     bool breakable) {
  const double spacing = random_spacing_for(spec.length, spec.height, target);
  const latdem::Triangulation t = latdem::build_random_lattice({spec.length, spec.height, spacing, 1});
  springs = t.spring_count();
  latdem::SimulationSetup setup;
  setup.model = latdem::build_lattice_model(
      t, spec.material,
      {latdem::SpringModel::triangle_springs, spec.kinematics, latdem::BoundaryTreatment::consistent});
  latdem::NodeSet left, right;
  for (latdem::NodeId n = 0; n < t.node_count(); ++n) {
    if (t.position[n].x == 0.0) left.push_back(n);
    if (t.position[n].x == spec.length) right.push_back(n);
  }
  setup.walls = {{"AB", left, latdem::TimeFunction::constant(0.0), latdem::TimeFunction::constant(0.0)},
                 {"CD", right, latdem::TimeFunction::ramp(-1.0, -2.0e-3), latdem::TimeFunction::constant(0.0)}};
  setup.dt = spec.dt_safety * latdem::critical_time_step(setup.model);
  if (breakable) setup.model.springs.capacity.assign(springs, 1e30);
  return setup;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string s; std::getline(in, s, ',');) parts.push_back(s);
  return parts;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes = {1e4, 1e5, 1e6, 4e6};
  std::vector<std::string> kinematics = {"small", "finite"};
  std::vector<std::string> steps = {
      "fused"};  // "passes": the same step as separate passes (SimulationSetup::fused_step)
  std::vector<std::string> lattices = {"hex"};  // "random": the same plate on a random lattice
  std::vector<int> threads = {1};
  if (omp_get_max_threads() > 1) threads.push_back(omp_get_max_threads());
  double min_time = 1.0;
  std::size_t triad_mib = 1024;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    const bool has_value = k + 1 < argc;
    if (arg == "--sizes" && has_value) {
      sizes.clear();
      for (const auto& s : split(argv[++k])) sizes.push_back(std::stod(s));
    } else if (arg == "--kinematics" && has_value) {
      kinematics = split(argv[++k]);
    } else if (arg == "--lattice" && has_value) {
      lattices = split(argv[++k]);
    } else if (arg == "--step" && has_value) {
      steps = split(argv[++k]);
    } else if (arg == "--threads" && has_value) {
      threads.clear();
      for (const auto& s : split(argv[++k])) threads.push_back(std::max(1, std::stoi(s)));
    } else if (arg == "--min-time" && has_value) {
      min_time = std::stod(argv[++k]);
    } else if (arg == "--triad-mib" && has_value) {
      triad_mib = static_cast<std::size_t>(std::stoul(argv[++k]));
    } else {
      fmt::print(stderr,
                 "usage: latdem_bench_scaling [--sizes 1e4,1e5,1e6,4e6] [--kinematics small,finite] [--threads 1,2] "
                 "[--step fused,passes] [--min-time S] [--triad-mib MIB] [--lattice "
                 "hex,hex-triangles,random,random-breakable]\n");
      return 2;
    }
  }

  // The host's memory bandwidth can change while the table is measured: the
  // triad before and after it, and the fractions against the better of the two.
  std::map<int, double> triad_start, triad;
  for (int t : threads) triad_start[t] = triad_bandwidth(triad_mib, t, 10);
  struct Row {
    std::string text;  // with {} for the fraction of the triad
    double moved;      // bytes/s
    int threads;
  };
  std::vector<Row> rows;
  // particle-steps/s by (lattice, step, kinematics, size, threads), for the ratio random / hex.
  std::map<std::tuple<std::string, std::string, std::string, double, int>, double> rates;

  const std::string case_file = std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml";
  for (const std::string& lattice_kind : lattices)
    for (const std::string& step_kind : steps)
      for (const std::string& kin : kinematics) {
        for (double target : sizes) {
          const int nx = subdivisions_for(target);
          std::vector<std::string> overrides = {fmt::format("lattice.subdivisions={}", nx), "springs.kinematics=" + kin,
                                                "time.dt=auto"};
          if (lattice_kind == "hex-triangles") overrides.emplace_back("springs.model=triangle_springs");
          latdem::io::CaseSpec spec = latdem::io::load_case(case_file, overrides);
          std::size_t springs = 0;
          latdem::SimulationSetup setup;
          if (lattice_kind == "random" || lattice_kind == "random-breakable") {
            // As many particles as the regular lattice of this size.
            setup = random_plate(
                spec,
                static_cast<double>(
                    latdem::lattice_counts(latdem::lattice_geometry_from_subdivisions(0.4, 0.1, nx)).nodes),
                springs, lattice_kind == "random-breakable");
          } else {
            latdem::io::BuiltCase built = latdem::io::build_case(spec);
            springs = built.lattice.spring_count();
            setup = std::move(built.setup);
            // what a run holds beside the simulation is not part of the step
          }
          const std::size_t particles = setup.model.node_count();
          setup.fused_step = step_kind != "passes";
          latdem::Simulation sim(std::move(setup));
          const double held = held_bytes_per_particle(sim);
          const double bytes = bytes_per_particle_step(static_cast<double>(springs) / static_cast<double>(particles),
                                                       step_kind != "passes");
          double one_thread = 0.0;
          for (int t : threads) {
            omp_set_num_threads(t);
            for (int s = 0; s < 3; ++s) sim.step();
            // Batches of about min_time / 3 each.
            std::int64_t batch = 1;
            for (;;) {
              const auto start = Clock::now();
              for (std::int64_t s = 0; s < batch; ++s) sim.step();
              const double elapsed = seconds_since(start);
              if (elapsed > 0.05 * min_time) {
                batch = std::max<std::int64_t>(
                    1, static_cast<std::int64_t>(static_cast<double>(batch) * (min_time / 3) / elapsed));
                break;
              }
              batch *= 2;
            }
            // Up to 12 batches: the best of the first three undisturbed ones, or,
            // if other processes disturbed every batch, the best of all (flagged).
            double best_clean = 1e300, best_any = 1e300;
            int clean = 0, batches = 0;
            for (int tries = 0; clean < 3 && tries < 12; ++tries) {
              const double others0 = others_cpu_seconds();
              const auto t0 = Clock::now();
              for (std::int64_t s = 0; s < batch; ++s) sim.step();
              const double elapsed = seconds_since(t0);
              ++batches;
              best_any = std::min(best_any, elapsed / static_cast<double>(batch));
              if (others_cpu_seconds() - others0 > 0.02 * elapsed) continue;
              ++clean;
              best_clean = std::min(best_clean, elapsed / static_cast<double>(batch));
            }
            const double per_step = clean > 0 ? best_clean : best_any;
            if (t == threads.front()) one_thread = per_step;
            const double rate = static_cast<double>(particles) / per_step;
            rates[{lattice_kind, step_kind, kin, target, t}] = rate;
            const double moved = rate * bytes;
            rows.push_back(
                {fmt::format(
                     "| {} | {} | {} | {} | {} | {:.4g} ms | {:.3g} | {:.2f} | {:.0f} | {:.2f} | {{}} | {:.0f} B | "
                     "{}/{}{} |",
                     (lattice_kind == "hex" ? std::string() : lattice_kind + " ") +
                         (step_kind == "passes" ? kin + " (passes)" : kin),
                     t, particles, springs, nx, per_step * 1e3, rate, one_thread / per_step, bytes, moved / 1e9, held,
                     clean, batches, clean == 0 ? " (disturbed)" : ""),
                 moved, t});
            fmt::print(
                stderr, "{}\n",
                fmt::format(fmt::runtime(rows.back().text), fmt::format("{:.0f} %", 100.0 * moved / triad_start[t])));
          }
        }
      }
  fmt::print("triad a = b + s c, 3 arrays of {} MiB, best of 10 sweeps undisturbed by other processes:\n", triad_mib);
  for (int t : threads) {
    const double end = triad_bandwidth(triad_mib, t, 10);
    triad[t] = std::max(triad_start[t], end);
    fmt::print("  {} thread(s): {:.2f} GB/s before the table, {:.2f} GB/s after it\n", t, triad_start[t] / 1e9,
               end / 1e9);
  }
  fmt::print(
      "\"of triad\": of the better of the two on as many threads; speed-up: time/step on {} thread(s) / this\n\n",
      threads.front());
  fmt::print(
      "| kinematics | threads | particles | springs | nx | time/step | particle-steps/s | speed-up | "
      "bytes/particle-step | GB/s | of triad | held bytes/particle | clean batches |\n");
  fmt::print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    fmt::print("{}\n", fmt::format(fmt::runtime(r.text), fmt::format("{:.0f} %", 100.0 * r.moved / triad[r.threads])));
  }
  if (std::find(lattices.begin(), lattices.end(), "hex") != lattices.end() &&
      std::find(lattices.begin(), lattices.end(), "random") != lattices.end()) {
    // The random lattice (triangle_springs) against the regular one of the
    // same size, with its own model and (where timed) with triangle_springs.
    const bool same_law = std::find(lattices.begin(), lattices.end(), "hex-triangles") != lattices.end();
    fmt::print(
        "\n| kinematics | step | size | threads | hex particle-steps/s | random particle-steps/s | random / hex |{}\n",
        same_law ? " hex-triangles particle-steps/s | random / hex-triangles |" : "");
    fmt::print("|---|---|---:|---:|---:|---:|---:|{}\n", same_law ? "---:|---:|" : "");
    for (const std::string& step_kind : steps)
      for (const std::string& kin : kinematics)
        for (double target : sizes)
          for (int t : threads) {
            const double hex = rates[{"hex", step_kind, kin, target, t}];
            const double random = rates[{"random", step_kind, kin, target, t}];
            const double hex_triangles = rates[{"hex-triangles", step_kind, kin, target, t}];
            fmt::print("| {} | {} | {:.0e} | {} | {:.3g} | {:.3g} | {:.2f} |{}\n", kin, step_kind, target, t, hex,
                       random, random / hex,
                       same_law ? fmt::format(" {:.3g} | {:.2f} |", hex_triangles, random / hex_triangles) : "");
          }
  }
  return 0;
}
