#include "latdem_io/run_case.hpp"

#include <chrono>
#include <omp.h>
#include <fmt/format.h>
#include <fstream>
#include <system_error>

#include "latdem/dem/spring_forces.hpp"
#include "latdem_io/case_error.hpp"
#include "latdem_io/fracture_output.hpp"
#include "latdem_io/history_csv.hpp"
#include "latdem_io/resolved_case.hpp"
#include "latdem_io/vtu_writer.hpp"

namespace latdem::io {
namespace {

namespace fs = std::filesystem;

void write_text_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
  }
  fs::rename(tmp, path);
}

/// Time averages over [0, t] by the trapezoidal rule, step by step.
class TimeAverage {
 public:
  explicit TimeAverage(std::size_t n) : integral_(n, 0.0), last_(n, 0.0) {}
  void start(const std::vector<double>& values) { last_ = values; }
  void add(const std::vector<double>& values, double dt) {
    for (std::size_t k = 0; k < values.size(); ++k) integral_[k] += 0.5 * dt * (last_[k] + values[k]);
    last_ = values;
  }
  [[nodiscard]] double average(std::size_t k, double duration) const { return integral_[k] / duration; }

 private:
  std::vector<double> integral_, last_;
};

/// Probe displacements and wall reactions, in that order: the quantities
/// averaged over time. Fills `v` in place: it is called every step.
void observe(const Simulation& sim, const BuiltCase& b, std::vector<double>& v) {
  v.clear();
  for (const Probe& p : b.probes) {
    v.push_back(sim.displacement()[p.node].x);
    v.push_back(sim.displacement()[p.node].y);
  }
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    v.push_back(sim.wall_reaction(w).x);
    v.push_back(sim.wall_reaction(w).y);
  }
}

class SnapshotWriter {
 public:
  SnapshotWriter(const fs::path& dir, const Simulation& sim)
      : dir_(dir),
        particles_(dir / "particles.pvd"),
        springs_(dir / "springs.pvd"),
        position_(sim.model().node_count()),
        spring_force_(sim.model().springs.size()),
        elongation_(sim.model().springs.size()),
        broken_(sim.model().springs.size(), 0) {
    fs::create_directories(dir / "vtu");
  }

  void write(const Simulation& sim) {
    const LatticeModel& m = sim.model();
    const auto u = sim.displacement();
    for (std::size_t n = 0; n < position_.size(); ++n) position_[n] = m.reference_position[n] + u[n];
    const SpringArrays& s = m.springs;
    const auto broken = sim.broken();
    for (std::size_t e = 0; e < s.size(); ++e) {
      const bool is_broken = !broken.empty() && broken[e] != 0;
      broken_[e] = is_broken ? 1 : 0;
      // Axial force, positive in tension.
      const Vec2 f = spring_force_on_i(s, m.kinematics, u, e, is_broken);
      const Vec2 current = s.rest_length[e] * s.rest_direction[e] + u[s.node_j[e]] - u[s.node_i[e]];
      spring_force_[e] = dot(f, (1.0 / norm(current)) * current);
      elongation_[e] = m.kinematics == Kinematics::small ? dot(s.rest_direction[e], u[s.node_j[e]] - u[s.node_i[e]])
                                                         : norm(current) - s.rest_length[e];
    }
    const std::string stem = fmt::format("{:06d}", count_++);
    VtuPieces particles;
    particles.points = position_;
    particles.point_vectors = {{"displacement", u}, {"velocity", sim.velocity()}};
    particles.point_scalars = {{"mass", m.mass}};
    write_vtu(dir_ / "vtu" / ("particles_" + stem + ".vtu"), particles);
    particles_.add(sim.time(), "vtu/particles_" + stem + ".vtu");
    if (s.size() == 0) return;  // the FEM has elements, not springs
    VtuPieces springs;
    springs.points = position_;
    springs.line_i = s.node_i;
    springs.line_j = s.node_j;
    springs.point_vectors = {{"displacement", u}};
    springs.cell_scalars = {{"force", spring_force_}, {"elongation", elongation_}};
    springs.cell_ints = {{"broken", broken_}};
    write_vtu(dir_ / "vtu" / ("springs_" + stem + ".vtu"), springs);
    springs_.add(sim.time(), "vtu/springs_" + stem + ".vtu");
  }

 private:
  fs::path dir_;
  PvdCollection particles_, springs_;
  std::vector<Vec2> position_;
  std::vector<double> spring_force_, elongation_;
  std::vector<std::int32_t> broken_;
  int count_ = 0;
};

}  // namespace

const std::vector<std::string>& run_output_names() {
  static const std::vector<std::string> names = {"history.csv", "summary.json", "resolved-case.toml", "particles.pvd",
                                                 "springs.pvd", "vtu",          "breaks.csv",         "particles.csv"};
  return names;
}

void prepare_output_dir(const fs::path& dir) { prepare_output_dir(dir, "resolved-case.toml", run_output_names()); }

void prepare_output_dir(const fs::path& dir, const std::string& marker, const std::vector<std::string>& outputs) {
  std::error_code ec;
  const std::string where = "--out / output.dir";
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw CaseError(where, "output.dir", fmt::format("'{}' exists and is not a folder", dir.string()));
    const bool empty = fs::is_empty(dir, ec);
    if (!empty && !fs::exists(dir / marker, ec)) {
      throw CaseError(where, "output.dir",
                      fmt::format("'{}' holds files that no latdem run wrote; choose another folder with --out, "
                                  "or empty it",
                                  dir.string()));
    }
    for (const auto& name : outputs) fs::remove_all(dir / name, ec);
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw CaseError(where, "output.dir", fmt::format("cannot create '{}': {}", dir.string(), ec.message()));
  }
  const fs::path probe = dir / ".latdem-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw CaseError(where, "output.dir", fmt::format("cannot write into '{}'", dir.string()));
  }
  fs::remove(probe, ec);
}

nlohmann::json run_case(const CaseSpec& spec, BuiltCase built, const RunOptions& options) {
  using Clock = std::chrono::steady_clock;
  const fs::path dir = spec.output_dir;
  const std::string resolved = resolved_case_toml(spec, built);

  const std::size_t node_count = built.lattice.node_count();
  const std::size_t spring_count = built.lattice.spring_count();
  const std::size_t triangle_count = built.lattice.triangle_count();
  const LatticeGeometry geometry = built.lattice.geometry;
  Simulation sim(std::move(built.setup));
  write_text_file(dir / "resolved-case.toml", resolved);

  std::vector<std::string> columns = {"step", "time"};
  for (const Probe& p : built.probes) {
    columns.push_back(p.name + "_ux");
    columns.push_back(p.name + "_uy");
  }
  for (const RigidWall& w : sim.walls()) {
    columns.push_back(w.name + "_Rx");
    columns.push_back(w.name + "_Ry");
  }
  for (const char* c : {"kinetic_energy", "elastic_energy", "external_work", "damping_work"}) columns.emplace_back(c);
  const bool rupture = sim.has_rupture();
  if (rupture) {
    columns.emplace_back("fracture_energy");
    columns.emplace_back("broken_springs");
    columns.emplace_back("max_tensile_stress");  // F / A_eff of the most loaded intact spring, Pa
  }
  HistoryCsv history(dir / "history.csv", columns);
  std::vector<double> observed;
  observed.reserve(2 * (built.probes.size() + sim.walls().size()));
  std::optional<FractureRecorder> fracture;
  const auto write_history = [&] {
    std::vector<double> row = {static_cast<double>(sim.steps_done()), sim.time()};
    observe(sim, built, observed);
    for (double v : observed) row.push_back(v);
    row.push_back(sim.kinetic_energy());
    row.push_back(sim.elastic_energy());
    row.push_back(sim.external_work());
    row.push_back(sim.damping_work());
    if (rupture) {
      row.push_back(sim.fracture_energy());
      row.push_back(static_cast<double>(sim.broken_count()));
      row.push_back(fracture->measure_tension(sim).stress);
    }
    history.write_row(row);
  };

  std::optional<SnapshotWriter> snapshots;
  if (spec.write_vtu) snapshots.emplace(dir, sim);
  if (rupture) fracture.emplace(dir, sim, effective_area(built.lattice.geometry.spacing, spec.thickness));

  TimeAverage averages(2 * (built.probes.size() + sim.walls().size()));
  observe(sim, built, observed);
  averages.start(observed);
  write_history();
  if (snapshots) snapshots->write(sim);

  const auto start = Clock::now();
  auto last_report = start;
  const std::int64_t steps = built.steps;
  for (std::int64_t n = 1; n <= steps; ++n) {
    const bool history_step = n % built.history_every == 0 || n == steps;
    sim.step(history_step);
    observe(sim, built, observed);
    averages.add(observed, sim.dt());
    if (fracture) fracture->after_step(sim);
    if (history_step) write_history();
    if (snapshots && ((built.snapshot_every > 0 && n % built.snapshot_every == 0) || n == steps)) snapshots->write(sim);
    if (options.progress && (n & 255) == 0) {
      const auto now = Clock::now();
      if (now - last_report > std::chrono::milliseconds(250)) {
        last_report = now;
        options.progress({n, steps, std::chrono::duration<double>(now - start).count()});
      }
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (options.progress) options.progress({steps, steps, seconds});

  nlohmann::json summary;
  summary["case"] = spec.source.string();
  summary["title"] = spec.title;
  summary["lattice"] = {{"subdivisions", geometry.subdivisions}, {"spacing", geometry.spacing},
                        {"rows", geometry.rows},                 {"particles", node_count},
                        {"springs", spring_count},               {"triangles", triangle_count},
                        {"degrees_of_freedom", 2 * node_count}};
  summary["solver"] = spec.solver == Solver::dem ? "dem" : "fem";
  summary["spring_model"] = spec.solver == Solver::dem ? nlohmann::json(std::string(spring_model_name(spec.spring_model)))
                                                       : nlohmann::json(nullptr);
  summary["kinematics"] = spec.kinematics == Kinematics::small ? "small" : "finite";
  summary["dt"] = sim.dt();
  summary["dt_bound"] = built.dt_bound;
  summary["steps"] = steps;
  summary["end_time"] = sim.time();
  summary["wall_time_s"] = seconds;
  summary["threads"] = omp_get_max_threads();
  summary["particle_steps_per_second"] = seconds > 0 ? static_cast<double>(node_count) * static_cast<double>(steps) / seconds : 0.0;
  observe(sim, built, observed);
  const std::vector<double>& last = observed;
  std::size_t k = 0;
  for (const Probe& p : built.probes) {
    const Vec2 x = sim.model().reference_position[p.node];
    summary["probes"][p.name] = {{"node", p.node},
                                 {"position", {x.x, x.y}},
                                 {"final", {{"ux", last[k]}, {"uy", last[k + 1]}}},
                                 {"time_average", {{"ux", averages.average(k, sim.time())},
                                                   {"uy", averages.average(k + 1, sim.time())}}}};
    k += 2;
  }
  for (const RigidWall& w : sim.walls()) {
    summary["walls"][w.name] = {{"particles", w.nodes.size()},
                                {"final_reaction", {{"Rx", last[k]}, {"Ry", last[k + 1]}}},
                                {"time_average_reaction", {{"Rx", averages.average(k, sim.time())},
                                                           {"Ry", averages.average(k + 1, sim.time())}}}};
    k += 2;
  }
  summary["energy"] = {{"kinetic", sim.kinetic_energy()},
                       {"elastic", sim.elastic_energy()},
                       {"external_work", sim.external_work()},
                       {"damping_work", sim.damping_work()}};
  if (fracture) {
    summary["energy"]["fracture"] = sim.fracture_energy();
    summary["fracture"] = fracture->summary(sim);
  }
  write_text_file(dir / "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace latdem::io
