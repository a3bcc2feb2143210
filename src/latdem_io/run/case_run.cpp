#include "latdem_io/run/case_run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "latdem/dem/saw_tooth_damage.hpp"
#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/static_equilibrium.hpp"
#include "latdem/dem/step_domain.hpp"
#include "latdem/dem/triangle_stress.hpp"
#include "latdem_io/case/case_error.hpp"
#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/output/atomic_file.hpp"
#include "latdem_io/output/crack_output.hpp"
#include "latdem_io/output/fracture_output.hpp"
#include "latdem_io/output/history_csv.hpp"
#include "latdem_io/output/output_files.hpp"
#include "latdem_io/output/snapshot_writer.hpp"
#include "latdem_io/output/vtu_writer.hpp"
#include "latdem_io/run/checkpoint.hpp"
#include "latdem_io/setup/memory_estimate.hpp"

namespace latdem::io {
namespace {

namespace fs = std::filesystem;

/// Time averages over [0, t] by the trapezoidal rule, step by step.
class TimeAverage {
 public:
  explicit TimeAverage(std::size_t n) : integral_(n, 0.0), last_(n, 0.0) {}
  void start(const std::vector<double>& values) { last_ = values; }
  void add(const std::vector<double>& values, double dt) {
    for (std::size_t k = 0; k < values.size(); ++k) integral_[k] += 0.5 * dt * (last_[k] + values[k]);
    last_ = values;
  }
  /// The values held over [0, duration]: their averages are they (a static state's).
  void hold(const std::vector<double>& values, double duration) {
    for (std::size_t k = 0; k < values.size(); ++k) integral_[k] = values[k] * duration;
    last_ = values;
  }
  [[nodiscard]] double average(std::size_t k, double duration) const { return integral_[k] / duration; }
  void save(DriverState& d) const {
    d.average_integral = integral_;
    d.average_last = last_;
  }
  void restore(const DriverState& d) {
    if (d.average_integral.size() != integral_.size() || d.average_last.size() != last_.size())
      throw std::runtime_error("checkpoint: averages do not fit the case");
    integral_ = d.average_integral;
    last_ = d.average_last;
  }

 private:
  std::vector<double> integral_, last_;
};

/// Probe displacements and wall reactions, in that order: the quantities
/// averaged over time. Fills `v` in place: it is called every step. Over
/// MPI ranks a probe's u comes from the domain, whichever rank holds it.
void observe(const Simulation& sim, const BuiltCase& b, const StepDomain* domain, std::vector<double>& v) {
  v.clear();
  for (std::size_t k = 0; k < b.probes.size(); ++k) {
    const Vec2 u = domain != nullptr ? domain->watched_displacement(k) : sim.displacement()[b.probes[k].node];
    v.push_back(u.x);
    v.push_back(u.y);
  }
  for (std::size_t w = 0; w < sim.walls().size(); ++w) {
    v.push_back(sim.wall_reaction(w).x);
    v.push_back(sim.wall_reaction(w).y);
  }
}

/// Stops a run whose state is no longer finite or has left the plate's
/// neighbourhood: writes blowup.json (and a last snapshot) and throws.
/// Over MPI ranks each looks at its own particles; if any finds one astray,
/// the one of lowest id is reported, as one process would, from its rank's values.
void check_bounded(Simulation& sim, double length_scale, const fs::path& dir, SnapshotWriter* snapshots,
                   StepDomain* domain) {
  const double limit = 10.0 * length_scale;
  const auto u = sim.displacement();
  const auto v = sim.velocity();
  const auto bounded = [&](std::size_t n) {
    return std::isfinite(u[n].x) && std::isfinite(u[n].y) && std::isfinite(v[n].x) && std::isfinite(v[n].y) &&
           std::abs(u[n].x) <= limit && std::abs(u[n].y) <= limit;
  };
  const NodeId offset = domain != nullptr ? domain->node_offset() : 0;
  std::size_t begin = 0, end = u.size();
  if (domain != nullptr) std::tie(begin, end) = domain->owned_nodes(domain->rank());
  std::size_t astray = end;
  for (std::size_t n = begin; n < end && astray == end; ++n)
    if (!bounded(n - offset)) astray = n;
  if (domain != nullptr && !domain->any(astray != end)) return;
  if (domain == nullptr && astray == end) return;
  std::uint64_t n = astray;
  // The particle's values, from the rank that holds it.
  std::array<double, 6> values{};
  if (domain != nullptr) {
    n = domain->min(astray != end ? astray : ~0ull);
    const bool mine = n >= begin && n < end;
    const std::size_t local = mine ? n - offset : 0;
    const Vec2 x = sim.model().reference_position[local];
    const std::array<double, 6> own = {x.x, x.y, u[local].x, u[local].y, v[local].x, v[local].y};
    const auto min = [&](std::uint64_t bits) { return domain->min(bits); };
    for (std::size_t k = 0; k < 6; ++k) values[k] = from_holder(min, mine, own[k]);
  } else {
    const Vec2 x = sim.model().reference_position[n];
    values = {x.x, x.y, u[n].x, u[n].y, v[n].x, v[n].y};
  }
  const bool finite =
      std::isfinite(values[2]) && std::isfinite(values[3]) && std::isfinite(values[4]) && std::isfinite(values[5]);
  const std::string what = fmt::format(
      "the run blew up at step {} (t = {:.6g} s): particle {} at ({:.6g}, {:.6g}) m has u = ({:.3g}, {:.3g}) m, "
      "v = ({:.3g}, {:.3g}) m/s{}; dt = {:.4g} s",
      sim.steps_done(), sim.time(), n, values[0], values[1], values[2], values[3], values[4], values[5],
      finite ? fmt::format(", beyond 10 x (plate length + height) = {:.3g} m", limit) : ", not finite", sim.dt());
  nlohmann::json j = {{"status", "blew_up"}, {"step", sim.steps_done()},           {"time", sim.time()},
                      {"particle", n},       {"position", {values[0], values[1]}}, {"message", what}};
  // JSON has no NaN: non-finite values are written as strings.
  const auto number = [](double d) {
    return std::isfinite(d) ? nlohmann::json(d) : nlohmann::json(fmt::format("{}", d));
  };
  j["displacement"] = {number(values[2]), number(values[3])};
  j["velocity"] = {number(values[4]), number(values[5])};
  if (!dir.empty()) write_file_atomically(dir / output_files::blowup, j.dump(2) + "\n");
  if (snapshots) snapshots->write(sim);
  throw BlowUpError(what);
}

}  // namespace

std::vector<std::string> history_columns(const BuiltCase& built, const Simulation& sim) {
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
  if (sim.has_rupture()) {
    columns.emplace_back("fracture_energy");
    columns.emplace_back("broken_springs");
    columns.emplace_back("max_tensile_stress");  // F / A_eff of the most loaded intact spring, Pa
  }
  return columns;
}

namespace {

/// summary.json: the case, the lattice, the run's steps and speed, each
/// probe's and wall's final and time-averaged values, the energy accounts.
/// (built.setup has moved into sim; built.lattice is whole.) With a
/// folder, a run with rupture also writes its crack.csv.
nlohmann::json run_summary(const CaseSpec& spec, const BuiltCase& built, Simulation& sim, const StepDomain* domain,
                           const std::string& status, double seconds, const Checkpoint* resume,
                           const TimeAverage& averages, const FractureRecorder* fracture, const fs::path& dir) {
  const std::size_t node_count = built.counts.nodes;
  // The regular lattice's rows and subdivisions, on [plate]; any other
  // lattice has none (null), and its spacing is its mean.
  const LatticeGeometry* regular = built.hex_rows ? &built.hex_rows->geometry : nullptr;
  nlohmann::json summary;
  summary["case"] = spec.source.string();
  summary["title"] = spec.title;
  summary["lattice"] = {{"kind", lattice_kind_name(spec.lattice_kind)},
                        {"subdivisions", regular ? nlohmann::json(regular->subdivisions) : nlohmann::json(nullptr)},
                        {"spacing", built.spacing},
                        {"rows", regular ? nlohmann::json(regular->rows) : nlohmann::json(nullptr)},
                        {"particles", node_count},
                        {"springs", built.counts.springs},
                        {"triangles", built.counts.triangles},
                        {"degrees_of_freedom", 2 * node_count}};
  summary["solver"] = case_name(kSolverNames, spec.solver);
  summary["spring_model"] = uses_lattice_springs(spec.solver)
                                ? nlohmann::json(std::string(spring_model_name(spec.spring_model)))
                                : nlohmann::json(nullptr);
  summary["kinematics"] = case_name(kKinematicsNames, spec.kinematics);
  summary["dt"] = sim.dt();
  summary["dt_bound"] = built.dt_bound;
  summary["status"] = status;
  summary["steps"] = sim.steps_done();
  summary["resumed_from_step"] = resume != nullptr ? nlohmann::json(resume->simulation.steps) : nlohmann::json(nullptr);
  summary["end_time"] = sim.time();
  summary["wall_time_s"] = seconds;
  // The threads the step ran on (one below parallel_from_particles), and
  // those it was allowed (--threads, OMP_NUM_THREADS or the cores).
  summary["threads"] = sim.step_threads();
  summary["threads_available"] = omp_get_max_threads();
  // The MPI ranks it ran on (1: one process): with the wall time and the
  // threads, what a run over ranks may differ in from a serial one.
  summary["ranks"] = domain != nullptr ? domain->ranks() : 1;
  const double steps_run = static_cast<double>(sim.steps_done() - (resume != nullptr ? resume->simulation.steps : 0));
  summary["particle_steps_per_second"] = seconds > 0 ? static_cast<double>(node_count) * steps_run / seconds : 0.0;
  // What this process held at its peak, beside what the build estimated it
  // would (the figure it refuses a too large lattice by): over MPI rank 0's,
  // for the particles it holds (its window, or the whole lattice).
  summary["memory"] = {{"peak_resident_bytes", peak_resident_bytes()},
                       {"estimated_bytes", estimated_memory_bytes(built.lattice.node_count(), spec)}};
  std::vector<double> last;
  observe(sim, built, domain, last);
  std::size_t k = 0;
  // Always present, empty when the case has none: readers need not test for them.
  summary["probes"] = nlohmann::json::object();
  summary["walls"] = nlohmann::json::object();
  for (const Probe& p : built.probes) {
    summary["probes"][p.name] = {
        {"node", p.node},
        {"position", {p.position.x, p.position.y}},
        {"final", {{"ux", last[k]}, {"uy", last[k + 1]}}},
        {"time_average", {{"ux", averages.average(k, sim.time())}, {"uy", averages.average(k + 1, sim.time())}}}};
    k += 2;
  }
  for (std::size_t n = 0; n < sim.walls().size(); ++n) {
    const RigidWall& w = sim.walls()[n];
    summary["walls"][w.name] = {
        {"particles", built.window ? built.window->wall_particles[n] : w.nodes.size()},
        {"final_reaction", {{"Rx", last[k]}, {"Ry", last[k + 1]}}},
        {"time_average_reaction",
         {{"Rx", averages.average(k, sim.time())}, {"Ry", averages.average(k + 1, sim.time())}}}};
    k += 2;
  }
  summary["energy"] = {{"kinetic", sim.kinetic_energy()},
                       {"elastic", sim.elastic_energy()},
                       {"external_work", sim.external_work()},
                       {"damping_work", sim.damping_work()}};
  if (fracture) {
    summary["energy"]["fracture"] = sim.fracture_energy();
    summary["fracture"] = fracture->summary(sim);
    summary["fracture"]["cracks"] = built.window
                                        ? write_crack_record(dir, built.lattice, built.spacing, sim, spec.material,
                                                             whole_lattice(built), built.window->initially_broken)
                                        : write_crack_record(dir, built.lattice, built.spacing, sim, spec.material);
  }
  return summary;
}

}  // namespace

struct CaseRun::Records {
  explicit Records(std::size_t observed) : averages(observed) {}
  TimeAverage averages;
  std::optional<HistoryCsv> history;
  std::optional<FractureRecorder> fracture;
  std::optional<SnapshotWriter> snapshots;
};

CaseRun::CaseRun(const CaseSpec& spec, BuiltCase built, const Options& options)
    : spec_(spec),
      built_(std::move(built)),
      resolved_(resolved_case_toml(spec_, built_)),
      sim_(std::move(built_.setup)),
      dir_(options.writes_shared_files ? options.dir : std::filesystem::path()),
      piece_dir_(options.dir),
      domain_(options.domain),
      keep_history_(options.keep_history),
      refactor_each_event_(options.refactor_each_event),
      resume_(options.resume),
      columns_(io::history_columns(built_, sim_)),
      records_(std::make_unique<Records>(2 * (built_.probes.size() + sim_.walls().size()))) {
  if (options.domain) sim_.set_domain(options.domain);  // before anything is written
  if (built_.window && domain_->any(!sim_.breaks().empty())) {
    // Found before the ranks shared the work, by each on its window alone: no one log of them.
    throw CaseError(spec_.source.string(), "",
                    "springs break at t = 0, before the first step (a wall displaced from the start?): over MPI "
                    "ranks that case runs on one process, or with its walls starting at rest");
  }
  if (spec_.stop.crack_spans) {
    // Before a resume restores the flags: the break log holds every break since t = 0.
    const auto broken = sim_.broken();
    initially_broken_.assign(broken.begin(), broken.end());
  }
  if (spec_.stop.load_fraction) {
    while (stop_wall_ < sim_.walls().size() && sim_.walls()[stop_wall_].name != spec_.stop.wall) ++stop_wall_;
    if (stop_wall_ == sim_.walls().size()) throw std::logic_error("stop.wall names no wall of the simulation");
  }
  if (spec_.solver == Solver::statics && resume_ == nullptr) {
    if (domain_) throw CaseError(spec_.source.string(), "solver", "solver = \"static\" runs on one process");
    if (built_.static_displacement.size() != sim_.displacement().size())
      throw std::logic_error("a static case built without its solve");
  }
  const bool files = !dir_.empty();
  const bool snapshots = spec_.write_vtu && !piece_dir_.empty();
  const auto start_snapshots = [&] {
    records_->snapshots.emplace(piece_dir_, sim_, built_.lattice.triangle_nodes, spec_.material, options.domain.get());
  };
  // A resumed run keeps the resolved case it started with: its hash ties the checkpoints to it.
  case_hash_ = resume_ != nullptr ? resume_->case_hash : fnv1a64(resolved_.data(), resolved_.size());
  if (files && resume_ == nullptr) write_file_atomically(dir_ / output_files::resolved_case, resolved_);
  observed_.reserve(2 * (built_.probes.size() + sim_.walls().size()));
  row_.reserve(columns_.size());
  const double a_eff = effective_area(built_.spacing, spec_.thickness);
  const WholeLattice window_plate = whole_lattice(built_);
  Records& r = *records_;
  if (resume_ != nullptr) {
    const DriverState& saved = resume_->driver;
    // A window's rank read its window's particles alone (CheckpointReading); restore() checks the sizes.
    if (resume_->state_node_begin != (built_.window ? built_.window->node_begin : 0))
      throw std::runtime_error("checkpoint: its state does not start at this rank's window");
    sim_.restore(resume_->simulation);
    if (domain_) domain_->complete_watched(sim_.displacement());
    r.averages.restore(saved);
    if (keep_history_) {
      if (saved.history_rows.size() % columns_.size() != 0)
        throw std::runtime_error("checkpoint: its history rows do not fit the case's columns");
      rows_ = saved.history_rows;
    }
    if (files) r.history.emplace(dir_ / output_files::history, columns_.size(), saved.history_bytes);
    if (snapshots) {
      start_snapshots();
      r.snapshots->restore(saved.snapshot_times, sim_.model().springs.size() > 0);
    }
    if (sim_.has_rupture()) r.fracture.emplace(dir_, sim_, a_eff, saved, window_plate);
  } else {
    if (files) r.history.emplace(dir_ / output_files::history, columns_);
    if (snapshots) start_snapshots();
    if (sim_.has_rupture()) r.fracture.emplace(dir_, sim_, a_eff, window_plate);
    if (domain_) domain_->complete_watched(sim_.displacement());  // the probes' u at the start
    observe(sim_, built_, domain_.get(), observed_);
    r.averages.start(observed_);
    write_history_row();
    if (r.snapshots) r.snapshots->write(sim_);
    // A static case is done once built: every driver (the command line,
    // the Python module, a study) finds its steps done.
    if (spec_.solver == Solver::statics) {
      const auto start = std::chrono::steady_clock::now();
      solve_static();
      static_seconds_ =
          built_.static_solve_seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  }
}

CaseRun::~CaseRun() = default;

void CaseRun::write_history_row() {
  row_.clear();
  row_.push_back(static_cast<double>(sim_.steps_done()));
  row_.push_back(sim_.time());
  observe(sim_, built_, domain_.get(), observed_);
  for (double v : observed_) row_.push_back(v);
  row_.push_back(sim_.kinetic_energy());
  row_.push_back(sim_.elastic_energy());
  row_.push_back(sim_.external_work());
  row_.push_back(sim_.damping_work());
  if (records_->fracture) {
    row_.push_back(sim_.fracture_energy());
    row_.push_back(static_cast<double>(sim_.broken_count()));
    row_.push_back(records_->fracture->measure_tension(sim_, domain_.get()).stress);
  }
  if (records_->history) records_->history->write_row(row_);
  if (keep_history_) rows_.insert(rows_.end(), row_.begin(), row_.end());
  last_row_step_ = sim_.steps_done();
}

bool CaseRun::specimen_in_pieces() const {
  // The specimen's rigid pieces: its triangles whose three springs are
  // intact, joined across the intact springs they share. A path of single
  // springs or a particle that two pieces share carries no load the way a
  // piece does (a chain of central springs is a mechanism), so it joins
  // nothing. The springs cut are those broken at the start and in the break
  // log (the same on every MPI rank).
  const Triangulation& lat = built_.lattice;
  const std::size_t triangles = lat.triangle_count();
  std::vector<std::uint8_t> cut = initially_broken_;
  for (const SpringBreak& b : sim_.breaks()) cut[b.spring] = 1;
  constexpr std::uint32_t kNone = 0xffffffffu;
  std::vector<std::uint32_t> parent(triangles, kNone);  // kNone: a triangle with a cut edge
  for (std::size_t t = 0; t < triangles; ++t) {
    const SpringId* e = &lat.triangle_springs[3 * t];
    if (cut[e[0]] == 0 && cut[e[1]] == 0 && cut[e[2]] == 0) parent[t] = static_cast<std::uint32_t>(t);
  }
  const auto root = [&](std::uint32_t t) {
    while (parent[t] != t) t = parent[t] = parent[parent[t]];
    return t;
  };
  // Each intact spring joins the intact triangles it borders (one or two).
  std::vector<std::uint32_t> first_side(lat.spring_count(), kNone);
  for (std::size_t t = 0; t < triangles; ++t) {
    if (parent[t] == kNone) continue;
    for (int k = 0; k < 3; ++k) {
      const SpringId e = lat.triangle_springs[3 * t + k];
      if (first_side[e] == kNone) {
        first_side[e] = static_cast<std::uint32_t>(t);
        continue;
      }
      const std::uint32_t a = root(first_side[e]), b = root(static_cast<std::uint32_t>(t));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<std::uint32_t> size(triangles, 0);
  for (std::size_t t = 0; t < triangles; ++t)
    if (parent[t] != kNone) ++size[root(static_cast<std::uint32_t>(t))];
  const auto piece = static_cast<std::uint32_t>(std::max<std::size_t>(1, (triangles + 99) / 100));
  return std::count_if(size.begin(), size.end(), [&](std::uint32_t m) { return m >= piece; }) >= 2;
}

void CaseRun::look_for_failure(bool history_step) {
  const StopSpec& stop = spec_.stop;
  if (!stop.any() || stop_reason_ || sim_.breaks().empty()) return;
  const std::size_t breaks = sim_.breaks().size();
  if (stop.breaks && breaks >= static_cast<std::size_t>(*stop.breaks)) {
    stop_reason_ = fmt::format("{} springs have broken (stop.breaks = {})", breaks, *stop.breaks);
    return;
  }
  if (stop.load_fraction && records_->fracture) {
    const double peak = records_->fracture->wall_peak(stop_wall_);
    const double load = norm(sim_.wall_reaction(stop_wall_));
    if (peak > 0.0 && load < *stop.load_fraction * peak) {
      stop_reason_ = fmt::format(
          "the load |R| of wall {} fell to {:.4g} N, {:.3g} of its peak {:.4g} N "
          "(stop.load_fraction = {})",
          spec_.stop.wall, load, load / peak, peak, *stop.load_fraction);
      return;
    }
  }
  if (stop.crack_spans && history_step && breaks != breaks_looked_at_) {
    breaks_looked_at_ = breaks;
    if (specimen_in_pieces()) stop_reason_ = "cracks span the specimen: it is in two pieces or more (stop.crack_spans)";
  }
}

void CaseRun::finish_early() {
  if (last_row_step_ != sim_.steps_done()) write_history_row();
  Records& r = *records_;
  if (r.snapshots && (r.snapshots->times().empty() || r.snapshots->times().back() != sim_.time()))
    r.snapshots->write(sim_);
}

void CaseRun::step() {
  if (sla_) {
    next_event();
    return;
  }
  Records& r = *records_;
  const std::int64_t n = sim_.steps_done() + 1;
  const std::int64_t steps = built_.steps;
  const bool history_step = n % built_.history_every == 0 || n == steps;
  const bool snapshot_step =
      spec_.write_vtu && ((built_.snapshot_every > 0 && n % built_.snapshot_every == 0) || n == steps);
  const bool bound_check = history_step || n % 1000 == 0;
  sim_.step(history_step);
  observe(sim_, built_, domain_.get(), observed_);
  r.averages.add(observed_, sim_.dt());
  if (r.fracture) r.fracture->after_step(sim_);
  // Checked before the row is written: every row in the files stays finite.
  if (bound_check)
    check_bounded(sim_, spec_.length + spec_.height, dir_, r.snapshots ? &*r.snapshots : nullptr, domain_.get());
  if (history_step) write_history_row();
  if (r.snapshots && snapshot_step) r.snapshots->write(sim_);
  look_for_failure(history_step);
}

void CaseRun::solve_static() {
  if (built_.static_displacement.empty()) throw std::logic_error("solve_static: not a static case, or solved already");
  std::vector<Vec2> u = std::move(built_.static_displacement);
  built_.static_displacement.clear();
  if (spec_.fracture.enabled) {
    begin_sequentially_linear();
    return;
  }
  Records& r = *records_;
  sim_.set_static_state(u, built_.steps, built_.static_end_time);
  observe(sim_, built_, domain_.get(), observed_);
  r.averages.hold(observed_, sim_.time());
  check_bounded(sim_, spec_.length + spec_.height, dir_, r.snapshots ? &*r.snapshots : nullptr, domain_.get());
  if (last_row_step_ != sim_.steps_done()) write_history_row();
  if (r.snapshots) r.snapshots->write(sim_);
}

struct CaseRun::SequentiallyLinear {
  SequentiallyLinear(const LatticeModel& model, std::span<const RigidWall> walls, std::span<const NodalLoad> loads,
                     std::span<const SpringId> slit, double end_time)
      // A particle or a triangle the breaks leave a mechanism carries
      // nothing: grounded by springs 1e-12 of the lattice's own, it stays put.
      : statics(model, walls, loads, slit, end_time, 1e-12),
        t_end(end_time),
        load_factors([&] {
          std::vector<TimeFunction> f;
          for (const NodalLoad& load : loads) f.push_back(load.factor);
          return f;
        }()),
        intact_energy(statics.stored_energy()),
        u(statics.displacement()),
        scaled(u.size()) {}
  StaticEquilibrium statics;  ///< kept factorised, each break an update of it
  double t_end;
  /// The case's factors of time of its loads: the force pass's are each event's, held.
  std::vector<TimeFunction> load_factors;
  /// Softening triangle springs: each spring's saw-tooth, an event a tooth.
  std::optional<SawToothDamage> teeth;
  double intact_energy;  ///< J, what the intact lattice stores at the end time's displacements
  std::vector<Vec2> u;   ///< the equilibrium at the end time's load (factor 1) with the breaks so far
  std::vector<Vec2> scaled;
  /// events.csv: each event's load factor and the walls' displacements (m)
  /// at it, the load-displacement curve with history.csv's reactions.
  std::optional<HistoryCsv> events;
  // An event's time: the load path's length in end times, sum |factor_k -
  // factor_(k-1)| t_end, which is factor t_end while the load rises and
  // keeps the break log in order where it falls.
  double path = 0.0, last_factor = 0.0, peak_factor = 0.0;
};

std::size_t CaseRun::factorisations() const {
  return sla_ ? sla_->statics.factorisations() : 0;
}
std::size_t CaseRun::factor_updates() const {
  return sla_ ? sla_->statics.updates() : 0;
}

void CaseRun::begin_sequentially_linear() {
  const SpringArrays& s = sim_.model().springs;
  std::vector<SpringId> slit;
  for (std::size_t e = 0; e < s.size(); ++e)
    if (sim_.broken()[e] != 0) slit.push_back(static_cast<SpringId>(e));
  sla_ = std::make_unique<SequentiallyLinear>(sim_.model(), sim_.walls(), sim_.loads(), slit, built_.static_end_time);
  if (sim_.model().triangle_damage)
    sla_->teeth.emplace(sim_.model(), sim_.broken(), spec_.fracture.teeth.value_or(FractureSpec::kDefaultTeeth));
  if (!dir_.empty()) {
    std::vector<std::string> columns = {"event", "load_factor"};
    for (const RigidWall& wall : sim_.walls()) {
      columns.push_back(wall.name + "_ux");
      columns.push_back(wall.name + "_uy");
    }
    sla_->events.emplace(dir_ / output_files::events, std::move(columns));
  }
}

void CaseRun::next_event() {
  SequentiallyLinear& a = *sla_;
  Records& r = *records_;
  const LatticeModel& m = sim_.model();
  const SpringArrays& s = m.springs;
  const double t_end = a.t_end;
  // An event's averages are its own values: the summary's are the last state's.
  const auto hold_averages = [&] {
    observe(sim_, built_, domain_.get(), observed_);
    r.averages.hold(observed_, sim_.time());
  };
  // The last state where the lattice is apart: the pieces at rest at the
  // last event's load, in equilibrium (they carry nothing).
  const auto come_apart = [&](std::string reason) {
    stop_reason_ = std::move(reason);
    for (std::size_t n = 0; n < a.u.size(); ++n) a.scaled[n] = a.last_factor * a.u[n];
    sim_.set_static_state(a.scaled, sim_.steps_done(), sim_.time());
    hold_averages();
  };
  // The walls' values and the loads at t stand for the load factor t / t_end: they must grow in proportion.
  const auto proportional = [&](double t) {
    for (const RigidWall& wall : sim_.walls()) {
      const WallMotion end = wall_motion_at(wall, t_end), now = wall_motion_at(wall, t);
      const double scale = std::max(std::abs(end.value.x), std::abs(end.value.y));
      if (std::abs(now.value.x - (t / t_end) * end.value.x) > 1e-9 * scale ||
          std::abs(now.value.y - (t / t_end) * end.value.y) > 1e-9 * scale)
        return false;
    }
    for (const TimeFunction& factor : a.load_factors) {
      const double end = factor.value(t_end);
      if (std::abs(factor.value(t) - (t / t_end) * end) > 1e-9 * std::abs(end)) return false;
    }
    return true;
  };
  // The least load factor: capacity over tension at the end time's load,
  // intact springs alone; ties to the lowest spring (one break an event).
  // Softening springs: where a tooth ends (saw_tooth_damage.hpp).
  const auto broken = sim_.broken();
  double lambda = std::numeric_limits<double>::infinity(), capacity = 0.0;
  SpringId weakest = 0;
  double jump_release = 0.0;  // the saw-tooth's jump's, J
  if (a.teeth) {
    if (const auto next = a.teeth->next_event(m, a.u, a.statics.tension_scale())) {
      lambda = next->load_factor;
      weakest = next->spring;
      jump_release = next->released;
      // Its tension as the tooth ends.
      capacity = (1.0 - a.teeth->damage(weakest)) * s.stiffness_normal[weakest] * next->elongation * lambda;
    }
  }
  for (std::size_t e = 0; e < s.size() && !a.teeth; ++e) {
    if (broken[e] != 0 || !(s.capacity[e] < std::numeric_limits<double>::infinity())) continue;
    const double tension = spring_tension(s, Kinematics::small, a.u, e);
    if (tension > 0.0 && s.capacity[e] / tension < lambda) {
      lambda = s.capacity[e] / tension;
      capacity = s.capacity[e];
      weakest = static_cast<SpringId>(e);
    }
  }
  if (!(lambda < std::numeric_limits<double>::infinity())) {
    stop_reason_ = "no intact spring is in tension: nothing more can break";
    return;
  }
  if (sim_.steps_done() > 0 && lambda > 1e6 * a.peak_factor) {
    come_apart(fmt::format("the lattice has come apart: the next break needs {:.3g} times the peak's load",
                           lambda / a.peak_factor));
    return;
  }
  a.peak_factor = std::max(a.peak_factor, lambda);
  if (!proportional(lambda * t_end)) {
    stop_reason_ = fmt::format(
        "the next break needs {:.6g} of the end time's load, where a wall or a load no longer grows in "
        "proportion (a wall's end_displacement, a load's table)",
        lambda);
    return;
  }
  const std::int64_t event = sim_.steps_done() + 1;
  // The branch's peak, just short of the break.
  const double factor = lambda * (1.0 - 1e-9);
  a.path += std::abs(factor - a.last_factor);
  a.last_factor = factor;
  const double t = a.path * t_end;
  for (std::size_t n = 0; n < a.u.size(); ++n) a.scaled[n] = factor * a.u[n];
  // The loads at the event's factor, whatever its time (the path's length).
  for (std::size_t k = 0; k < a.load_factors.size(); ++k)
    sim_.set_load_factor(k, TimeFunction::constant(factor * a.load_factors[k].value(t_end)));
  sim_.set_static_state(a.scaled, event, t);
  if (r.fracture) r.fracture->after_step(sim_);
  write_history_row();
  if (a.events) {
    // The walls move in proportion (checked above): each is its end time's displacement times the factor.
    std::vector<double> row = {static_cast<double>(event), factor};
    for (const RigidWall& wall : sim_.walls()) {
      const Vec2 end = wall_motion_at(wall, t_end).value;
      row.push_back(wall.ux ? factor * end.x : 0.0);
      row.push_back(wall.uy ? factor * end.y : 0.0);
    }
    a.events->write_row(row);
  }
  // The break (or the next tooth), at the same displacements: it dissipates
  // what the lattice's energy drops by (its spring's and the couplings it
  // takes with it).
  const double before = sim_.elastic_energy();
  SimulationState state = sim_.state();
  // A tooth's jump at the row's displacements, just short of lambda's.
  const double tooth_release = jump_release * (1.0 - 1e-9) * (1.0 - 1e-9);
  const double scale = a.teeth ? a.teeth->advance(m, weakest, tooth_release) : 0.0;
  const bool breaks = scale == 0.0;
  if (breaks) {
    state.broken[weakest] = 1;
    state.breaks.push_back({t, weakest, capacity, 0.0});
  } else {
    // The dynamic law's peak and onset that give the tooth's scale.
    state.peak_elongation[weakest] = a.teeth->peak(weakest);
    state.softening_onset[weakest] = a.teeth->onset(m, weakest);
  }
  sim_.restore(state);
  sim_.set_static_state(a.scaled, event, t);
  state = sim_.state();
  // A tooth: what the secant law of the solve releases (the force pass's
  // law lets damaged springs in compression push as intact ones, where the
  // solve does not: its energy differs there).
  const double released = a.teeth ? tooth_release : before - sim_.elastic_energy();
  if (breaks) state.breaks.back().energy = released;
  state.energy.fracture_energy += released;
  state.energy.external_work = before + state.energy.fracture_energy - released;
  sim_.restore(state);
  sim_.set_static_time(t);
  if (r.fracture) r.fracture->after_step(sim_);
  hold_averages();
  check_bounded(sim_, spec_.length + spec_.height, dir_, r.snapshots ? &*r.snapshots : nullptr, domain_.get());
  look_for_failure(true);
  if (stop_reason_) return;
  const auto how =
      refactor_each_event_ ? StaticEquilibrium::FactorChange::refactor : StaticEquilibrium::FactorChange::update;
  if (a.teeth)
    a.statics.set_spring_scale(weakest, scale, how);
  else
    a.statics.break_spring(weakest, how);
  a.u = a.statics.displacement();
  // Apart: no piece of intact springs joins two walls, or only mechanisms
  // (or nearly: chains of springs that turn about their ends) do. What the
  // lattice stores at the end time's displacements tells: a last ligament of
  // one spring stores 1e-4 of the intact lattice's or more (2.4e-4 on the
  // bar of test_static_equilibrium.cpp, a tenth at the most for a square
  // plate), a mechanism 1e-8 and less.
  const bool held_by_mechanisms = a.statics.stored_energy() < 1e-6 * a.intact_energy;
  if (!a.statics.walls_joined() || held_by_mechanisms) {
    come_apart(held_by_mechanisms
                   ? fmt::format("the lattice has come apart: only mechanisms join its pieces (at the end time's "
                                 "displacements it stores {:.3g} of what it stored intact, below 1e-6)",
                                 a.statics.stored_energy() / a.intact_energy)
                   : "the lattice has come apart: no piece of intact springs joins two walls");
    return;
  }
  // The planned last event with no [stop] met: the run ends here as a dynamic one at its last step.
  if (event == built_.steps) finish_early();
}

Checkpoint CaseRun::checkpoint() {
  if (sla_)
    throw std::runtime_error(
        "a sequentially linear analysis writes no checkpoint: run it again (its events take seconds, not hours)");
  Records& r = *records_;
  Checkpoint c;
  c.case_hash = case_hash_;
  if (domain_ == nullptr) {
    c.simulation = sim_.state();
  } else {
    // Each rank's particles and springs go into its own piece: no rank gathers the whole state.
    std::vector<Vec2> reactions;
    for (std::size_t w = 0; w < sim_.walls().size(); ++w) reactions.push_back(sim_.wall_reaction(w));
    c.simulation = {.steps = sim_.steps_done(),
                    .u = {},
                    .v = {},
                    .f = {},
                    .reactions = reactions,
                    .energy = sim_.energy_accounts(),
                    .broken = {},
                    .breaks = sim_.breaks(),
                    .peak_elongation = {},
                    .softening_onset = {}};
    for (int k = 0; k < domain_->ranks(); ++k) {
      c.piece_node_begin.push_back(domain_->owned_nodes(k).first);
      c.piece_spring_begin.push_back(domain_->owned_springs(k).first);
    }
    c.piece_node_begin.push_back(domain_->owned_nodes(domain_->ranks() - 1).second);
    c.piece_spring_begin.push_back(domain_->owned_springs(domain_->ranks() - 1).second);
    const int rank = domain_->rank();
    const auto [n0, n1] = domain_->owned_nodes(rank);
    const auto [e0, e1] = domain_->owned_springs(rank);
    // In this rank's ids (its window's, where it holds one).
    const auto part = [](auto all, std::size_t begin, std::size_t end, std::size_t offset) {
      using T = std::remove_const_t<typename decltype(all)::element_type>;
      return all.empty() ? std::vector<T>()
                         : std::vector<T>(all.begin() + (begin - offset), all.begin() + (end - offset));
    };
    const std::size_t nodes_less = domain_->node_offset(), springs_less = domain_->spring_offset();
    c.piece = CheckpointPiece{.steps = sim_.steps_done(),
                              .rank = static_cast<std::uint32_t>(rank),
                              .ranks = static_cast<std::uint32_t>(domain_->ranks()),
                              .node_begin = n0,
                              .spring_begin = e0,
                              .u = part(sim_.displacement(), n0, n1, nodes_less),
                              .v = part(sim_.velocity(), n0, n1, nodes_less),
                              .f = part(sim_.force(), n0, n1, nodes_less),
                              .broken = part(sim_.broken(), e0, e1, springs_less),
                              .peak_elongation = part(sim_.peak_elongation(), e0, e1, springs_less),
                              .softening_onset = part(sim_.softening_onset(), e0, e1, springs_less)};
  }
  r.averages.save(c.driver);
  if (r.history) {
    r.history->sync();
    c.driver.history_bytes = r.history->bytes();
  }
  if (keep_history_) c.driver.history_rows = rows_;
  if (r.fracture) r.fracture->save(c.driver);
  if (r.snapshots) c.driver.snapshot_times = r.snapshots->times();
  return c;
}

nlohmann::json CaseRun::summary(const std::string& status, double seconds) {
  nlohmann::json j = run_summary(spec_, built_, sim_, domain_.get(), status, seconds, resume_, records_->averages,
                                 records_->fracture ? &*records_->fracture : nullptr, dir_);
  j["stop_reason"] = stop_reason_ ? nlohmann::json(*stop_reason_) : nlohmann::json(nullptr);
  return j;
}

}  // namespace latdem::io
