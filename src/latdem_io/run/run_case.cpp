#include "latdem_io/run/run_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <system_error>

#include "latdem/dem/step_domain.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/output/atomic_file.hpp"
#include "latdem_io/output/output_files.hpp"
#include "latdem_io/run/checkpoint.hpp"

namespace latdem::io {

namespace fs = std::filesystem;

const std::vector<std::string>& run_output_names() {
  static const std::vector<std::string> names(output_files::all.begin(), output_files::all.end());
  return names;
}

void prepare_output_dir(const fs::path& dir) {
  prepare_output_dir(dir, std::string(output_files::resolved_case), run_output_names());
}

void prepare_output_dir(const fs::path& dir, const std::string& marker, const std::vector<std::string>& outputs) {
  std::error_code ec;
  const std::string where = "--out / output.dir";
  const std::string probe_name = ".latdem-write-test";
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw CaseError(where, dotted_name(keys::dir), fmt::format("'{}' exists and is not a folder", dir.string()));
    // Its marker says a latdem run wrote it; so does holding nothing but
    // the write probe and outputs' temporaries: what a run killed between
    // clearing the folder (the marker last, below) and writing its marker
    // again leaves. Anything else without the marker may be the user's.
    const auto latdem_name = [&](const std::string& name) {
      if (name == probe_name) return true;
      return std::any_of(outputs.begin(), outputs.end(), [&](const std::string& o) { return name == o + ".tmp"; });
    };
    const auto only_latdem_names = [&] {
      for (const auto& e : fs::directory_iterator(dir, ec))
        if (!latdem_name(e.path().filename().string())) return false;
      return true;
    };
    if (!fs::exists(dir / marker, ec) && !only_latdem_names()) {
      throw CaseError(where, dotted_name(keys::dir),
                      fmt::format("'{}' holds files that no latdem run wrote; choose another folder with --out, "
                                  "or empty it",
                                  dir.string()));
    }
    // The marker last, so that a run killed while it clears keeps the folder marked as latdem's.
    for (const auto& name : outputs)
      if (name != marker) fs::remove_all(dir / name, ec);
    for (const auto& name : outputs) fs::remove_all(dir / (name + ".tmp"), ec);
    fs::remove(dir / marker, ec);
  } else {
    fs::create_directories(dir, ec);
    if (ec)
      throw CaseError(where, dotted_name(keys::dir), fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  }
  const fs::path probe = dir / probe_name;
  {
    std::ofstream out(probe);
    if (!out) throw CaseError(where, dotted_name(keys::dir), fmt::format("cannot write into '{}'", dir.string()));
  }
  fs::remove(probe, ec);
}

nlohmann::json run_case(const CaseSpec& spec, BuiltCase built, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  CaseRun run(spec, std::move(built),
              {.dir = spec.output_dir,
               .keep_history = false,
               .resume = options.resume,
               .domain = options.domain,
               .writes_shared_files = options.writes_files});
  const Simulation& sim = run.simulation();
  const auto agree = [&](bool mine) { return options.agree ? options.agree(mine) : mine; };
  const auto start = Clock::now();
  auto last_report = start;
  auto last_checkpoint = start;
  const std::int64_t steps = run.planned_steps();
  std::string status = "completed";
  for (std::int64_t n = sim.steps_done() + 1; n <= steps; ++n) {
    run.step();
    if (run.stop_reason()) {
      run.finish_early();
      status = "stopped";
      break;
    }
    // Over MPI ranks the stop is an agreement among them, looked at every 64 steps.
    const bool stop =
        (!options.agree || (n & 63) == 0) && agree(options.stop_requested != nullptr && options.stop_requested->load());
    const bool by_time =
        options.checkpoint_seconds > 0 && (n & 63) == 0 &&
        agree(std::chrono::duration<double>(Clock::now() - last_checkpoint).count() > options.checkpoint_seconds);
    if (stop && run.steps_are_events()) {
      // Sequentially linear analysis keeps no checkpoint: what ran is in the files.
      run.finish_early();
      status = "interrupted";
      break;
    }
    if (n < steps && !run.steps_are_events() &&
        (stop || (options.checkpoint_every > 0 && n % options.checkpoint_every == 0) || by_time)) {
      const Checkpoint c = run.checkpoint();
      // Over MPI ranks: every rank's piece, then (once all are in) rank 0's checkpoint naming them.
      if (c.piece) write_checkpoint_piece(spec.output_dir, c);
      if (options.domain) options.domain->barrier();
      if (options.writes_files) write_checkpoint(spec.output_dir, c);
      last_checkpoint = Clock::now();
      if (stop) {
        status = "interrupted";
        break;
      }
    }
    if (options.progress && (n & 255) == 0) {
      const auto now = Clock::now();
      if (now - last_report > std::chrono::milliseconds(250)) {
        last_report = now;
        options.progress({n, steps, std::chrono::duration<double>(now - start).count()});
      }
    }
  }
  // A static case's solves were its run, done when it was built.
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count() + run.static_solve_seconds();
  if (options.progress && status != "interrupted") options.progress({steps, steps, seconds});

  const nlohmann::json summary = run.summary(status, seconds);
  if (options.writes_files) write_file_atomically(spec.output_dir / output_files::summary, summary.dump(2) + "\n");
  return summary;
}

}  // namespace latdem::io
