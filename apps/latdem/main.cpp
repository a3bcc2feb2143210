// latdem: the command line. Thin wiring of CLI11 onto the I/O library.
// Exit status: 0 success, 2 bad input (case file, --set, command line), 1 any other failure.
#include <fmt/format.h>
#include <omp.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "latdem_io/case/case_description.hpp"
#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/plausibility.hpp"
#include "latdem_io/case/toml_reader.hpp"
#include "latdem_io/output/lammps_export.hpp"
#include "latdem_io/output/output_files.hpp"
#include "latdem_io/run/calibration.hpp"
#include "latdem_io/run/checkpoint.hpp"
#include "latdem_io/run/ranks.hpp"
#include "latdem_io/run/run_case.hpp"
#include "latdem_io/run/study.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "latdem_io/setup/fem_partition.hpp"
#include "latdem_io/setup/memory_estimate.hpp"
#include "latdem_io/setup/rank_holdings.hpp"
#ifdef LATDEM_WITH_MPI
#include "latdem_mpi/distributed_run.hpp"
#include "latdem_mpi/mpi_session.hpp"
#endif

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitBlowUp = 3;

/// SIGINT / SIGTERM: finish the step, write a checkpoint, exit 0.
std::atomic<bool> g_stop_requested{false};
extern "C" void request_stop(int) {
  g_stop_requested.store(true);
}

/// The setup block of `run`, `check` and `export`: what was built, before anything runs.
std::string setup_text(const latdem::io::CaseSpec& spec, const latdem::io::BuiltCase& built) {
  std::string out = fmt::format("case        {}\n", spec.source.string());
  if (!spec.title.empty()) out += fmt::format("title       {}\n", spec.title);
  if (spec.lattice_kind == latdem::io::LatticeKind::random) {
    out += fmt::format("lattice     random, mean spacing L = {:.6g} m, seed {}\n", built.spacing, spec.lattice_seed);
  } else if (spec.lattice_kind == latdem::io::LatticeKind::mesh) {
    if (spec.mesh) {
      out += fmt::format("lattice     mesh {}, mean edge {:.6g} m\n", spec.mesh_file.string(),
                         spec.mesh->mean_edge_length);
      // The physical groups a case can name as node sets, with their sizes.
      std::vector<std::string> groups;
      for (const auto& [name, nodes] : spec.mesh->node_groups)
        groups.push_back(fmt::format("{} ({})", name, nodes.size()));
      out += fmt::format("groups      {}\n",
                         groups.empty() ? std::string("none") : fmt::format("{}", fmt::join(groups, ", ")));
    } else {
      out += fmt::format("lattice     mesh by Gmsh, element size {:.6g} m\n", built.spacing);
    }
  } else if (!built.hex_rows) {
    out += fmt::format("lattice     hex, L = {:.6g} m at {:.6g} degrees, clipped to the {}\n", built.spacing,
                       spec.lattice_angle, spec.domain ? "domain" : "plate");
  } else {
    const latdem::LatticeGeometry& g = built.hex_rows->geometry;
    out += fmt::format("lattice     nx = {}, L = {:.6g} m, {} rows\n", g.subdivisions, g.spacing, g.rows);
  }
  const char* kinematics = latdem::io::case_name(latdem::io::kKinematicsNames, spec.kinematics);
  if (spec.solver == latdem::io::Solver::fem) {
    out += fmt::format("counts      {} nodes, {} linear triangles, {} degrees of freedom\n", built.counts.nodes,
                       built.counts.triangles, 2 * built.counts.nodes);
    out += fmt::format("solver      FEM, constant-strain triangles, lumped mass ({} kinematics)\n", kinematics);
  } else {
    out += fmt::format("counts      {} particles, {} springs, {} degrees of freedom, {} triangles\n",
                       built.counts.nodes, built.counts.springs, 2 * built.counts.nodes, built.counts.triangles);
    out += fmt::format("springs     {} ({} kinematics){}\n", latdem::spring_model_name(spec.spring_model), kinematics,
                       !spec.spring_model_defaulted ? ""
                       : latdem::io::is_triangulated(spec)
                           ? "; springs.model not given: the default on this lattice (k1 fits the hex plate only)"
                           : "; springs.model not given: the default on the hex plate");
  }
  out += latdem::io::material_text(spec);
  if (spec.solver == latdem::io::Solver::statics) {
    out += fmt::format("end time    t = {:.6g} s: the walls and loads are taken there\n", built.static_end_time);
  } else {
    out += fmt::format("time step   dt = {:.6g} s, stability bound {:.6g} s ({:.3g} of it), {} steps to t = {:.6g} s\n",
                       built.setup.dt, built.dt_bound, built.setup.dt / built.dt_bound, built.steps,
                       static_cast<double>(built.steps) * built.setup.dt);
    out += fmt::format("            the bound from {}\n", built.dt_bound_from);
  }
  for (const auto& p : built.probes)
    out += fmt::format("probe       {} = node {} at ({:.6g}, {:.6g}) m\n", p.name, p.node, p.position.x, p.position.y);
  return out;
}

/// Writes a block in one piece, so that runs side by side (scripts, `&`)
/// never interleave inside it.
void print_block(std::FILE* stream, const std::string& text) {
  std::fputs(text.c_str(), stream);
  std::fflush(stream);
}

/// Notices go to stderr, with -q too: they say the results may not be what
/// the user thinks they are.
void print_notices(const latdem::io::BuiltCase& built) {
  std::string out;
  for (const auto& notice : built.notices) out += fmt::format("latdem: notice: {}\n", notice);
  if (!out.empty()) print_block(stderr, out);
}

/// How many steps this invocation ran, and from where: a resumed run did
/// not run the steps before its checkpoint.
std::string steps_run_text(const nlohmann::json& summary) {
  const auto last = summary["steps"].get<long long>();
  if (summary["solver"] == "static")
    return summary.contains("fracture") && !summary["fracture"].is_null()
               ? fmt::format("{} events of sequentially linear analysis", last)
               : fmt::format("the static equilibrium at t = {:.6g} s", summary["end_time"].get<double>());
  if (summary["resumed_from_step"].is_null()) return fmt::format("{} steps", last);
  const auto first = summary["resumed_from_step"].get<long long>();
  return fmt::format("{} steps ({} to {}, resumed from step {})", last - first, first + 1, last, first);
}

/// The probes' and walls' final values and the fracture count, on one line.
std::string result_values_text(const nlohmann::json& summary) {
  std::vector<std::string> parts;
  for (const auto& [name, probe] : summary["probes"].items())
    parts.push_back(fmt::format("{}: ux = {:.6e} m, uy = {:.6e} m", name, probe["final"]["ux"].get<double>(),
                                probe["final"]["uy"].get<double>()));
  for (const auto& [name, wall] : summary["walls"].items())
    parts.push_back(fmt::format("{}: Rx = {:.6e} N, Ry = {:.6e} N", name, wall["final_reaction"]["Rx"].get<double>(),
                                wall["final_reaction"]["Ry"].get<double>()));
  if (summary.contains("fracture"))
    parts.push_back(fmt::format("{} broken springs", summary["fracture"]["broken_springs"].get<long long>()));
  return fmt::format("{}", fmt::join(parts, "; "));
}

/// The block `run` ends with; it names the case and its folder, so runs side
/// by side can be told apart.
std::string result_text(const latdem::io::CaseSpec& spec, const nlohmann::json& summary) {
  const std::string rate =
      summary["solver"] == "static"
          ? std::string()
          : fmt::format(", {:.4g} particle-steps/s", summary["particle_steps_per_second"].get<double>());
  std::string out =
      fmt::format("done        {} -> {}: {} in {:.3f} s{}\n", spec.source.string(), spec.output_dir.string(),
                  steps_run_text(summary), summary["wall_time_s"].get<double>(), rate);
  if (summary["stop_reason"].is_string())
    out += fmt::format("stopped     at step {}, t = {:.6g} s: {}\n", summary["steps"].get<long long>(),
                       summary["end_time"].get<double>(), summary["stop_reason"].get<std::string>());
  for (const auto& [name, probe] : summary["probes"].items()) {
    out += fmt::format("probe {:<6} final ux = {:.6e} m, uy = {:.6e} m; time average ux = {:.6e} m, uy = {:.6e} m\n",
                       name, probe["final"]["ux"].get<double>(), probe["final"]["uy"].get<double>(),
                       probe["time_average"]["ux"].get<double>(), probe["time_average"]["uy"].get<double>());
  }
  for (const auto& [name, wall] : summary["walls"].items()) {
    // Both components: a wall may hold x (the paper's plate), y (a support) or both.
    out += fmt::format("wall {:<7} final Rx = {:.6e} N, Ry = {:.6e} N; time average Rx = {:.6e} N, Ry = {:.6e} N\n",
                       name, wall["final_reaction"]["Rx"].get<double>(), wall["final_reaction"]["Ry"].get<double>(),
                       wall["time_average_reaction"]["Rx"].get<double>(),
                       wall["time_average_reaction"]["Ry"].get<double>());
  }
  if (summary.contains("fracture")) {
    const auto& f = summary["fracture"];
    out += fmt::format("fracture    {} broken springs\n", f["broken_springs"].get<long long>());
    if (f.contains("cracks")) {
      const auto& c = f["cracks"];
      const auto speed = [&](const char* key, const char* ratio_key) {
        return fmt::format("{:.4g} m/s = {:.3f} c_R", c[key].get<double>(), c[ratio_key].get<double>());
      };
      // "not measured: why" -> "not measured (why)".
      const auto unmeasured = [&](const char* note) {
        std::string why = c.value(note, std::string());
        if (why.starts_with("not measured: ")) why.erase(0, 14);
        return "not measured (" + why + ")";
      };
      const std::string tip = c["peak_crack_speed"].is_number()
                                  ? speed("peak_crack_speed", "peak_crack_speed_over_rayleigh")
                                  : unmeasured("peak_crack_speed_note");
      const std::string front =
          c["front_speed"].is_object()
              ? fmt::format("{:.4g} m/s = {:.3f} c_R over {:.4g} m", c["front_speed"]["speed"].get<double>(),
                            c["front_speed"]["over_rayleigh"].get<double>(), c["front_speed"]["reach"].get<double>())
              : unmeasured("front_speed_note");
      out += fmt::format(
          "cracks      {} crack(s), {} branch event(s); Rayleigh speed c_R = {:.4g} m/s\n"
          "            peak tip speed {}\n"
          "            front speed {}\n",
          c["cracks"].size(), c["branches"].size(), c["rayleigh_speed"].get<double>(), tip, front);
    }
  }
  return out;
}

/// -q: the one line a quiet run prints.
std::string quiet_result_line(const latdem::io::CaseSpec& spec, const nlohmann::json& summary) {
  const std::string stopped = summary["stop_reason"].is_string()
                                  ? fmt::format(" (stopped at t = {:.6g} s: {})", summary["end_time"].get<double>(),
                                                summary["stop_reason"].get<std::string>())
                                  : std::string();
  return fmt::format("{} -> {}: done, {}{} in {:.3f} s; {}\n", spec.source.string(), spec.output_dir.string(),
                     steps_run_text(summary), stopped, summary["wall_time_s"].get<double>(),
                     result_values_text(summary));
}

/// This process's rank and the ranks of the run (1 without mpirun), and
/// how to end them all.
int g_rank = 0;
int g_ranks = 1;
void (*g_abort_all)(int status) = nullptr;

/// Runs a command and turns what it throws into latdem's message on stderr
/// and exit status: 2 for bad input, 3 for a blow-up, 1 for any other failure.
/// Over MPI ranks, bad input and a blow-up happen on every rank alike and
/// rank 0 says so; any other failure is one rank's, which says so and ends
/// them all.
template <class Command>
int with_exit_status(Command&& command) {
  try {
    return command();
  } catch (const latdem::io::CaseError& e) {
    if (g_rank == 0) fmt::print(stderr, "latdem: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    // Where the size checks' estimates fall short (CGAL, Gmsh, the sampler):
    // the case asked for more than there is, which is the case's to change.
    if (g_rank == 0)
      fmt::print(stderr,
                 "latdem: error: out of memory: the case needs more than the {:.1f} GiB this process may use; a "
                 "coarser lattice (lattice.spacing, lattice.subdivisions or lattice.element_size) needs less\n",
                 static_cast<double>(latdem::io::usable_memory_bytes()) / (1ull << 30));
    return kExitBadInput;
  } catch (const latdem::io::BlowUpError& e) {
    if (g_rank == 0) fmt::print(stderr, "latdem: blow-up: {} (diagnostics in blowup.json)\n", e.what());
    return kExitBlowUp;
  } catch (const std::exception& e) {
    if (g_ranks > 1) {
      fmt::print(stderr, "latdem: failed on rank {} of {}: {}; stopping every rank\n", g_rank, g_ranks, e.what());
      if (g_abort_all != nullptr) g_abort_all(1);
    }
    fmt::print(stderr, "latdem: failed: {}\n", e.what());
    return 1;
  }
}

void print_progress(const latdem::io::RunProgress& p) {
  const double rate = p.seconds > 0 ? static_cast<double>(p.step) / p.seconds : 0.0;
  const double left = rate > 0 ? static_cast<double>(p.steps - p.step) / rate : 0.0;
  std::fprintf(stderr, "\r  step %lld/%lld  %5.1f%%  %.3g steps/s  %.1f s left   ", static_cast<long long>(p.step),
               static_cast<long long>(p.steps), 100.0 * static_cast<double>(p.step) / static_cast<double>(p.steps),
               rate, left);
  if (p.step == p.steps) std::fputc('\n', stderr);
  std::fflush(stderr);
}

/// The plotting scripts: beside an installed binary (PREFIX/bin/latdem finds
/// PREFIX/share/latdem/tools), else in the source tree it was built from.
std::filesystem::path tools_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / LATDEM_INSTALLED_TOOLS_DIR;
    if (std::filesystem::exists(installed / "plot_study.py", ec)) return installed;
  }
  return LATDEM_TOOLS_DIR;
}

int run_study_command(const std::string& file, const std::vector<std::string>& overrides, const std::string& out_dir,
                      unsigned jobs, bool plots) {
  return with_exit_status([&] {
    latdem::io::StudySpec spec = latdem::io::load_study(file, overrides);
    if (!out_dir.empty()) spec.output_dir = out_dir;
    std::vector<latdem::io::StudyRun> plan = latdem::io::plan_study(spec);
    print_block(stdout, latdem::io::study_plan_text(spec, plan, jobs));
    latdem::io::run_study(spec, std::move(plan), jobs);
    fmt::print("tables      {}/table.csv, {}/table.md\n", spec.output_dir.string(), spec.output_dir.string());
    if (plots) {
      // The figures come from matplotlib (Debian's python3-matplotlib).
      const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const std::string command =
          fmt::format("'{}' '{}/plot_study.py' '{}'", python, tools_dir().string(), spec.output_dir.string());
      if (std::system(command.c_str()) != 0) {
        fmt::print(stderr, "latdem: failed: plotting the study ({}) failed\n", command);
        return 1;
      }
    }
    return 0;
  });
}

int run_export_lammps_command(const std::string& file, const std::vector<std::string>& overrides,
                              const std::string& dir) {
  return with_exit_status([&] {
    // The case is built exactly as `run` builds it.
    const latdem::io::CaseSpec spec = latdem::io::load_case(file, overrides);
    const latdem::io::BuiltCase built = latdem::io::build_case(spec);
    print_block(stdout, setup_text(spec, built));
    print_notices(built);
    const latdem::io::LammpsExport e = latdem::io::export_lammps(spec, built, dir);
    fmt::print("data file   {}: {} atoms of {} type(s){}, {} harmonic bonds of {} type(s)", e.data_file.string(),
               e.atoms, e.atom_types, e.per_atom_masses ? " with per-atom masses" : "", e.bonds, e.bond_types);
    if (e.angles > 0) fmt::print(", {} class2 angles of {} type(s)", e.angles, e.angle_types);
    fmt::print("\n");
    fmt::print("input       {}: {} steps in {} run command(s), history every {} steps\n", e.input_file.string(),
               built.steps, e.runs, built.history_every);
    fmt::print("run it      cd '{}' && lmp -in in.latdem   (writes lammps-history.txt)\n", dir);
    for (const auto& note : e.notes) fmt::print("note        {}\n", note);
    return 0;
  });
}

/// The terminal's width in columns (80 when it says none).
std::size_t terminal_width() {
  winsize w{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col >= 40) return w.ws_col;
  return 80;
}

/// `latdem keys [TABLE]`: the case schema (case_schema.hpp), as Markdown
/// (for docs and pipes) or as plain text wrapped to the terminal.
int run_keys_command(const std::optional<std::string>& table, bool markdown) {
  const auto text = [&](std::string_view t) {
    return markdown ? latdem::io::keys_markdown(t) : latdem::io::keys_plain(t, terminal_width());
  };
  if (!table) {
    std::string out;
    for (const std::string_view t : latdem::io::case_tables()) {
      if (!out.empty()) out += "\n";
      out += text(t);
    }
    fmt::print("{}", out);
    return 0;
  }
  const auto found = latdem::io::find_case_table(*table);
  if (!found) {
    std::vector<std::string> known;
    for (const std::string_view t : latdem::io::case_tables())
      known.emplace_back(t.empty() ? std::string("top") : std::string(t));
    std::vector<std::string> names;  // as a user would type them: walls for [[walls]]
    for (const std::string& k : known) names.push_back(k.ends_with("[]") ? k.substr(0, k.size() - 2) : k);
    fmt::print(stderr, "latdem: error: keys: no table '{}'{}; known: {}\n", *table,
               latdem::io::suggestion(*table, names), fmt::join(names, ", "));
    return kExitBadInput;
  }
  fmt::print("{}", text(*found));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#ifdef LATDEM_WITH_MPI
  // Under mpirun: every rank parses and checks the case alike; rank 0 alone
  // prints and writes the result folder.
  static latdem::mpi::Session session(argc, argv);
  g_rank = session.rank();
  g_ranks = session.size();
  g_abort_all = [](int status) { session.abort(status); };
  if (g_rank != 0 && std::freopen("/dev/null", "w", stdout) == nullptr) return 1;
  static latdem::mpi::DistributedRun run_ranks(session);
#else
  static latdem::io::Ranks run_ranks;
#endif
  // What a run asks of its ranks: one process, or those of mpirun's job.
  latdem::io::Ranks& ranks = run_ranks;
  CLI::App app{"latdem: lattice discrete element method for 2D elastodynamics and brittle fracture"};
  app.set_version_flag("--version", std::string("latdem ") + LATDEM_VERSION);
  app.require_subcommand(1);
  // Command-line errors read like latdem's other errors. Set before the
  // subcommands are added: each copies its parent's.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return fmt::format(
        "latdem: error: {}\n'latdem --help' lists the commands, 'latdem COMMAND --help' their options.\n", e.what());
  });

  std::string case_file;
  std::vector<std::string> overrides;
  std::string out_dir;
  bool quiet = false;

  CLI::App* run = app.add_subcommand("run", "run a case and write its result folder");
  run->add_option("case", case_file, "case file (TOML); not with --resume");
  // One key=value per --set, so the case file may come before or after them.
  run->add_option("--set", overrides, "override a case key, e.g. --set material.poisson_ratio=0.25 (repeatable)")
      ->expected(1)
      ->take_all();
  run->add_option("--out", out_dir, "result folder (default: output.dir of the case, or results/<case name>)");
  run->add_flag("-q,--quiet", quiet,
                "print only errors, notices and one line of results: no setup block (lattice, time step, estimate, "
                "output), no progress line, no results block");
  int threads = 0;
  run->add_option("--threads", threads,
                  "OpenMP threads for the step (default: all cores; used from 30000 particles on); results do not "
                  "depend on it")
      ->check(CLI::Range(1, 4096));
  std::string resume_dir;
  std::int64_t checkpoint_every = 0;
  double checkpoint_seconds = 300.0;
  run->add_option("--resume", resume_dir,
                  "continue the run in DIR from its newest valid checkpoint (DIR's resolved-case.toml is the case)");
  run->add_option("--checkpoint-every", checkpoint_every, "write a checkpoint every N steps (default: never by count)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 62));
  run->add_option("--checkpoint-seconds", checkpoint_seconds,
                  "write a checkpoint every S seconds of wall time (default 300; 0: never)")
      ->check(CLI::Range(0.0, 1e9));

  CLI::App* check = app.add_subcommand("check", "read and check a case, print its lattice and time step, run nothing");
  check->add_option("case", case_file, "case file (TOML)")->required();
  check->add_option("--set", overrides, "override a case key (repeatable)")->expected(1)->take_all();
  int check_ranks = 0;
  check
      ->add_option("--ranks", check_ranks,
                   "say what each of N MPI ranks will hold (bands, particles, memory) before a run over them")
      ->check(CLI::Range(1, 1 << 20));

  CLI::App* study =
      app.add_subcommand("study", "run a case for several Poisson's ratios and models, tabulate and plot");
  std::string study_file;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool no_plots = false;
  study->add_option("study", study_file, "study file (TOML)")->required();
  study->add_option("--set", overrides, "override a key of the base case in every run (repeatable)")
      ->expected(1)
      ->take_all();
  study->add_option("--out", out_dir, "study folder (default: output_dir of the study file)");
  study->add_option("-j,--jobs", jobs, "runs at a time (default: the number of cores)")->check(CLI::Range(1u, 1024u));
  study->add_flag("--no-plots", no_plots, "tables only, no figures");

  CLI::App* calibrate = app.add_subcommand(
      "calibrate",
      "run the virtual tests that define a case's E, nu, f_t and G_F on its own lattice and law, and print what they "
      "achieve beside what it gives");
  calibrate->add_option("case", case_file, "case file (TOML)")->required();
  calibrate->add_option("--set", overrides, "override a case key (repeatable)")->expected(1)->take_all();

  CLI::App* export_command = app.add_subcommand("export", "write a case as input for another code (run nothing)");
  export_command->require_subcommand(1);
  CLI::App* export_lammps = export_command->add_subcommand(
      "lammps", "write DIR/lattice.data and DIR/in.latdem, a LAMMPS run of the case (finite-kinematics bonds)");
  std::string export_dir;
  export_lammps->add_option("case", case_file, "case file (TOML)")->required();
  export_lammps->add_option("dir", export_dir, "folder for lattice.data and in.latdem")->required();
  export_lammps->add_option("--set", overrides, "override a case key (repeatable)")->expected(1)->take_all();

  CLI::App* keys_command = app.add_subcommand(
      "keys", "print the case file's keys (all tables, or TABLE's): plain text on a terminal, else Markdown tables");
  std::string keys_table;
  bool keys_table_given = false;
  keys_command->add_option("table", keys_table, "one table: top, plate, lattice, material, fracture, stop, walls, ...")
      ->each([&](const std::string&) { keys_table_given = true; });
  bool keys_markdown = false, keys_plain = false;
  keys_command->add_flag("--markdown", keys_markdown, "Markdown tables, as docs/case-files.md has them");
  keys_command->add_flag("--plain", keys_plain, "plain text wrapped to the terminal")->excludes("--markdown");

  // A mistyped command: name the nearest one (CLI11 only says the word was not expected).
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> commands;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
      commands.push_back(sub->get_name());
    if (std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
      if (g_rank == 0)
        fmt::print(stderr, "latdem: error: no command '{}'{}; the commands: {}\n'latdem --help' says what each does.\n",
                   argv[1], latdem::io::suggestion(argv[1], commands), fmt::join(commands, ", "));
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Over MPI ranks every rank parses alike: rank 0 alone says what is wrong.
    std::ostringstream elsewhere;
    const int code = g_rank == 0 ? app.exit(e) : app.exit(e, elsewhere, elsewhere);
    return code == 0 ? 0 : kExitBadInput;
  }

  if (keys_command->parsed())
    return run_keys_command(keys_table_given ? std::optional(keys_table) : std::nullopt,
                            keys_markdown || (!keys_plain && !isatty(STDOUT_FILENO)));
  if (study->parsed()) {
    // The study runs its cases side by side: one thread each.
    omp_set_num_threads(1);
    return run_study_command(study_file, overrides, out_dir, jobs, !no_plots);
  }
  if (threads > 0) omp_set_num_threads(threads);
  if (export_lammps->parsed()) return run_export_lammps_command(case_file, overrides, export_dir);
  if (calibrate->parsed()) {
    return with_exit_status([&] {
      fmt::print("{}", latdem::io::calibration_text(latdem::io::calibrate_case(case_file, overrides)));
      return 0;
    });
  }

  const bool resuming = run->parsed() && !resume_dir.empty();
  if (run->parsed() && resuming == !case_file.empty()) {
    fmt::print(stderr, "latdem: error: give either a case file or --resume DIR\n");
    return kExitBadInput;
  }
  if (resuming && (!overrides.empty() || !out_dir.empty())) {
    fmt::print(stderr, "latdem: error: --resume continues the run as it was: no --set or --out with it\n");
    return kExitBadInput;
  }

  // From here on SIGINT / SIGTERM ask the run to stop: one that arrives while
  // the case is read and the lattice built is honoured at the first step
  // (a checkpoint, exit 0), instead of killing a half-started run.
  if (run->parsed()) {
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
  }
  return with_exit_status([&] {
    std::optional<latdem::io::LoadedCheckpoint> loaded;
    std::uint64_t resolved_hash = 0;  // of the resumed run's resolved case
    latdem::io::CaseSpec spec;
    if (resuming) {
      // The run's own resolved case; its text must be the one the checkpoints were made for.
      const std::filesystem::path resolved =
          std::filesystem::path(resume_dir) / latdem::io::output_files::resolved_case;
      std::ifstream in(resolved, std::ios::binary);
      if (!in) throw latdem::io::CaseError(resolved.string(), "", "cannot open: is this a latdem result folder?");
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      spec = latdem::io::parse_case(text, resolved.string());
      spec.output_dir = resume_dir;
      resolved_hash = latdem::io::fnv1a64(text.data(), text.size());
    } else {
      spec = latdem::io::load_case(case_file, overrides);
      if (!out_dir.empty()) spec.output_dir = out_dir;
    }
    // Over MPI ranks each builds only its window of the lattice where the case allows it.
    latdem::io::BuiltCase built = check->parsed() ? latdem::io::build_case(spec) : ranks.build(spec);
    if (resuming) {
      try {
        loaded = ranks.load_checkpoint(resume_dir, resolved_hash, built);
      } catch (const latdem::io::CaseError&) {
        throw;  // the ranks' agreed refusal, already naming the folder
      } catch (const std::runtime_error& e) {
        throw latdem::io::CaseError(resume_dir, "", e.what());
      }
    }
    // -q: errors, notices and one result line, nothing else.
    std::string setup = quiet && !check->parsed() ? std::string() : setup_text(spec, built);
    // What the run will take, said before it starts: over ranks their threads add up.
    const int workers = omp_get_max_threads() * g_ranks;
    const auto estimate = latdem::io::estimated_run_time(spec, built, workers);
    if (spec.solver == latdem::io::Solver::statics && spec.fracture.enabled)
      setup += fmt::format(
          "solve       sequentially linear analysis: one break an event, at most {}, each an update of the "
          "factorisation\n",
          built.steps);
    else if (spec.solver == latdem::io::Solver::statics)
      setup += "solve       the static equilibrium at the end time: one sparse factorisation, no steps\n";
    else
      setup += fmt::format("estimate    about {} on {} core(s) ({:.3g} particle-steps a second assumed)\n",
                           latdem::io::duration_words(estimate.seconds), workers, estimate.particle_steps_per_second);
    if (spec.solver != latdem::io::Solver::statics)
      for (std::string& notice : latdem::io::run_time_notices(estimate)) built.notices.push_back(std::move(notice));
    if (check->parsed()) {
      // What the capacities mean: the strength and fracture energy they stand for.
      setup += latdem::io::fracture_text(spec, built);
      // How many MPI ranks the case can take: one a band at most (docs/parallel.md).
      if (check_ranks > 0) {
        setup += latdem::io::rank_holdings_text(spec, latdem::io::rank_holdings(spec, built, check_ranks));
      } else if (!quiet) {
        const auto refusal = latdem::distributed_step_refusal(built.setup);
        const std::size_t bands = built.setup.internal_forces ? latdem::io::fem_partition(spec, built).bands()
                                                              : built.setup.model.schedule.bands();
        setup += refusal
                     ? fmt::format("ranks       one process: {}\n", *refusal)
                     : fmt::format("ranks       up to {} over MPI (a band each; lattice.bands asks for more)\n", bands);
        // What one process will hold at its peak (the figure a too large lattice is refused by).
        const std::string memory =
            latdem::io::memory_words(latdem::io::estimated_memory_bytes(built.counts.nodes, spec));
        if (refusal) {
          setup += fmt::format("memory      about {}\n", memory);
        } else {
          const auto whole = latdem::io::window_build_refusal(spec);
          setup += whole ? fmt::format(
                               "memory      about {} on one process; over MPI each rank holds the whole "
                               "lattice (windows do not take {} yet)\n",
                               memory, *whole)
                         : fmt::format(
                               "memory      about {} on one process; over MPI each rank builds and holds "
                               "only its window of the lattice (--ranks N says each one's)\n",
                               memory);
        }
      }
      print_block(stdout, setup);
      print_notices(built);
      return 0;
    }

    // Before the folder is touched: nothing half-written.
    if (checkpoint_every > 0 && spec.solver == latdem::io::Solver::statics && spec.fracture.enabled)
      throw latdem::io::CaseError("--checkpoint-every", "",
                                  "a sequentially linear analysis (solver = \"static\" with [fracture]) writes no "
                                  "checkpoint: its events take seconds; run it without --checkpoint-every");
    latdem::io::RunOptions options;
    const std::string ranks_text = ranks.distribute(spec, built, options);
    if (!quiet) setup += ranks_text;
    quiet = quiet || g_rank != 0;
    if (!resuming) ranks.prepare_output_dir(spec.output_dir);
    if (!quiet) {
      setup += fmt::format("output      {}\n", spec.output_dir.string());
      if (loaded) {
        setup += fmt::format("resume      from step {} ({})\n", loaded->checkpoint.simulation.steps,
                             loaded->file.filename().string());
      }
      print_block(stdout, setup);
    }
    // A damaged checkpoint passed over is news with -q too.
    if (loaded) {
      for (const auto& skipped : loaded->skipped) built.notices.push_back("skipped " + skipped);
    }
    if (g_rank == 0) print_notices(built);
    if (!quiet && isatty(STDERR_FILENO)) options.progress = print_progress;
    options.checkpoint_every = checkpoint_every;
    options.checkpoint_seconds = checkpoint_seconds;
    options.resume = loaded ? &loaded->checkpoint : nullptr;
    options.stop_requested = &g_stop_requested;
    const auto summary = latdem::io::run_case(spec, std::move(built), options);
    const std::string times = ranks.time_report(summary);  // on every rank
    if (!quiet && !times.empty()) print_block(stdout, times + "\n");
    if (summary["status"] == "interrupted") {
      print_block(stdout,
                  fmt::format("{}interrupted at step {} by a signal; checkpoint written: latdem run --resume '{}'\n",
                              quiet ? spec.source.string() + " -> " + spec.output_dir.string() + ": "
                                    : std::string("stopped     "),
                              summary["steps"].get<long long>(), spec.output_dir.string()));
      return 0;
    }
    print_block(stdout, quiet ? quiet_result_line(spec, summary) : result_text(spec, summary));
    return 0;
  });
}
