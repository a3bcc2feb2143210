// Times the static solver (solver = "static", docs/statics.md) at scale and
// sequentially linear analysis (SLA) with the factor updated by each break
// against factorised from scratch. One measurement a process, so that its
// peak memory is its own; bench/statics.sh runs the table.
//
//   latdem_bench_statics elastic SPACING
//       cases/plate-with-hole.toml (random lattice, triangle_springs) at that
//       lattice spacing, solved statically: particles, the solve's seconds
//       (assembly, CHOLMOD's analysis and factorisation, the solve), nonzeros
//       of L, the process's peak RSS.
//   latdem_bench_statics sla CASE EVENTS [update|refactor] [KEY=VALUE ...]
//       the case solved statically with [fracture] for EVENTS events (its
//       stop.breaks), the factor updated by each break or factorised afresh:
//       seconds, events, factorisations, the peak load, peak RSS.
//
// Prints one line of key=value pairs on stdout.
#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/run/case_run.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double peak_rss_gib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB
}

int elastic(const std::string& spacing) {
  const std::vector<std::string> overrides = {"solver=static", "time.damping=0", "lattice.spacing=" + spacing};
  const auto start = Clock::now();
  const latdem::io::CaseSpec spec = latdem::io::load_case(LATDEM_SOURCE_DIR "/cases/plate-with-hole.toml", overrides);
  latdem::io::BuiltCase built = latdem::io::build_case(spec);
  const double setup = seconds_since(start);
  fmt::print("case=plate-with-hole spacing={} particles={} solve_s={:.3f} setup_s={:.3f} peak_rss_gib={:.3f}\n",
             spacing, built.counts.nodes, built.static_solve_seconds, setup - built.static_solve_seconds,
             peak_rss_gib());
  return 0;
}

int sla(const std::string& case_file, const std::string& events, bool refactor, std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), {"solver=static", "time.damping=0", "stop.breaks=" + events});
  const latdem::io::CaseSpec spec = latdem::io::load_case(case_file, overrides);
  const auto start = Clock::now();
  latdem::io::BuiltCase built = latdem::io::build_case(spec);
  const double setup = seconds_since(start);
  const std::uint64_t particles = built.counts.nodes;
  const auto sla_start = Clock::now();
  latdem::io::CaseRun::Options options;
  options.keep_history = true;
  options.refactor_each_event = refactor;
  latdem::io::CaseRun run(spec, std::move(built), options);
  while (!run.stop_reason() && run.simulation().steps_done() < run.planned_steps()) run.step();
  const double seconds = seconds_since(sla_start);
  // The peak load: the largest |reaction| of any wall over the events.
  const std::vector<std::string>& columns = run.history_columns();
  const std::vector<double>& rows = run.history_rows();
  double peak = 0.0;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (!columns[c].ends_with("_Ry") && !columns[c].ends_with("_Rx")) continue;
    for (std::size_t k = c; k < rows.size(); k += columns.size()) peak = std::max(peak, std::abs(rows[k]));
  }
  fmt::print(
      "case={} mode={} particles={} events={} factorisations={} updates={} sla_s={:.3f} per_event_ms={:.2f} "
      "setup_s={:.3f} peak_load_N={:.6g} peak_rss_gib={:.3f} stop=\"{}\"\n",
      case_file, refactor ? "refactor" : "update", particles, run.simulation().steps_done(), run.factorisations(),
      run.factor_updates(), seconds,
      1e3 * seconds / static_cast<double>(std::max<std::int64_t>(1, run.simulation().steps_done())), setup, peak,
      peak_rss_gib(), run.stop_reason().value_or(""));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.size() == 2 && args[0] == "elastic") return elastic(args[1]);
  if (args.size() >= 3 && args[0] == "sla") {
    const bool refactor = args.size() >= 4 && args[3] == "refactor";
    const std::size_t first_key = args.size() >= 4 && (args[3] == "refactor" || args[3] == "update") ? 4 : 3;
    return sla(args[1], args[2], refactor,
               std::vector<std::string>(args.begin() + static_cast<long>(first_key), args.end()));
  }
  fmt::print(stderr,
             "usage: latdem_bench_statics elastic SPACING\n"
             "       latdem_bench_statics sla CASE EVENTS [update|refactor] [KEY=VALUE ...]\n");
  return 2;
}
