// latdem: the command line. Thin wiring of CLI11 onto the I/O library.
// Exit status: 0 success, 2 bad input (case file, --set, command line), 1 any other failure.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

#include "latdem_io/case_setup.hpp"
#include "latdem_io/run_case.hpp"

namespace {

constexpr int kExitBadInput = 2;

void print_setup(const latdem::io::CaseSpec& spec, const latdem::io::BuiltCase& built) {
  const auto& lat = built.lattice;
  const auto& g = lat.geometry;
  fmt::print("case        {}\n", spec.source.string());
  if (!spec.title.empty()) fmt::print("title       {}\n", spec.title);
  fmt::print("lattice     nx = {}, L = {:.6g} m, {} rows\n", g.subdivisions, g.spacing, g.rows);
  fmt::print("counts      {} particles, {} springs, {} degrees of freedom, {} triangles\n", lat.node_count(),
             lat.spring_count(), 2 * lat.node_count(), lat.triangle_count());
  fmt::print("springs     {} ({} kinematics)\n", latdem::spring_model_name(spec.spring_model),
             spec.kinematics == latdem::Kinematics::small ? "small" : "finite");
  fmt::print("time step   dt = {:.6g} s, stability bound {:.6g} s ({:.3g} of it), {} steps to t = {:.6g} s\n",
             built.setup.dt, built.dt_bound, built.setup.dt / built.dt_bound, built.steps,
             static_cast<double>(built.steps) * built.setup.dt);
  for (const auto& p : built.probes) {
    const auto x = lat.position[p.node];
    fmt::print("probe       {} = node {} at ({:.6g}, {:.6g}) m\n", p.name, p.node, x.x, x.y);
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"latdem: lattice discrete element method for 2D elastodynamics and brittle fracture"};
  app.set_version_flag("--version", std::string("latdem ") + LATDEM_VERSION);
  app.require_subcommand(1);

  std::string case_file;
  std::vector<std::string> overrides;
  std::string out_dir;
  bool quiet = false;

  CLI::App* run = app.add_subcommand("run", "run a case and write its result folder");
  run->add_option("case", case_file, "case file (TOML)")->required();
  // One key=value per --set, so the case file may come before or after them.
  run->add_option("--set", overrides, "override a case key, e.g. --set material.poisson_ratio=0.25 (repeatable)")
      ->expected(1)
      ->take_all();
  run->add_option("--out", out_dir, "result folder (default: output.dir of the case, or results/<case name>)");
  run->add_flag("-q,--quiet", quiet, "no progress line");

  CLI::App* check = app.add_subcommand("check", "read and check a case, print its lattice and time step, run nothing");
  check->add_option("case", case_file, "case file (TOML)")->required();
  check->add_option("--set", overrides, "override a case key (repeatable)")->expected(1)->take_all();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    latdem::io::CaseSpec spec = latdem::io::load_case(case_file, overrides);
    if (!out_dir.empty()) spec.output_dir = out_dir;
    latdem::io::BuiltCase built = latdem::io::build_case(spec);
    print_setup(spec, built);
    if (check->parsed()) return 0;

    latdem::io::prepare_output_dir(spec.output_dir);
    fmt::print("output      {}\n", spec.output_dir.string());
    std::fflush(stdout);
    latdem::io::RunOptions options;
    if (!quiet && isatty(STDERR_FILENO)) options.progress = print_progress;
    const auto summary = latdem::io::run_case(spec, std::move(built), options);
    fmt::print("done        {} steps in {:.3f} s, {:.4g} particle-steps/s\n", summary["steps"].get<long long>(),
               summary["wall_time_s"].get<double>(), summary["particle_steps_per_second"].get<double>());
    for (const auto& [name, probe] : summary["probes"].items()) {
      fmt::print("probe {}     final ux = {:.6e} m, uy = {:.6e} m; time average ux = {:.6e} m, uy = {:.6e} m\n", name,
                 probe["final"]["ux"].get<double>(), probe["final"]["uy"].get<double>(),
                 probe["time_average"]["ux"].get<double>(), probe["time_average"]["uy"].get<double>());
    }
    for (const auto& [name, wall] : summary["walls"].items()) {
      fmt::print("wall {}     final Rx = {:.6e} N; time average Rx = {:.6e} N\n", name,
                 wall["final_reaction"]["Rx"].get<double>(), wall["time_average_reaction"]["Rx"].get<double>());
    }
    return 0;
  } catch (const latdem::io::CaseError& e) {
    fmt::print(stderr, "latdem: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "latdem: failed: {}\n", e.what());
    return 1;
  }
}
