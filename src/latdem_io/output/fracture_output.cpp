#include "latdem_io/output/fracture_output.hpp"

#include "latdem/dem/step_domain.hpp"

#include <fmt/format.h>
#include <algorithm>

#include <unistd.h>
#include <cstring>
#include <limits>
#include <stdexcept>
#include "latdem/dem/spring_forces.hpp"
#include "latdem/lattice/hex_lattice.hpp"
#include "latdem_io/output/output_files.hpp"
#include "latdem_io/run/checkpoint.hpp"

namespace latdem::io {

namespace {
/// Fracture ends when the reaction has fallen below this fraction of its peak.
constexpr double kFractureEndFraction = 0.05;
}  // namespace

SpringPlace spring_place(const Simulation& sim, const WholeLattice& whole, std::uint64_t spring) {
  if (whole.plate != nullptr) {
    const HexSpringEnds ends = whole.plate->spring_ends(spring);
    return {ends.i, ends.j, 0.5 * (whole.plate->node_position(ends.i) + whole.plate->node_position(ends.j))};
  }
  if (whole.lattice != nullptr) {
    const Triangulation& t = *whole.lattice;
    const NodeId i = t.spring_i[spring], j = t.spring_j[spring];
    return {i, j, 0.5 * (t.position[i] + t.position[j])};
  }
  if (whole.window) return {0, 0, {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()}};
  const LatticeModel& m = sim.model();
  const auto e = static_cast<SpringId>(spring);
  return {m.springs.node_i[e], m.springs.node_j[e], m.spring_midpoint(e)};
}

void FractureRecorder::hold(const WholeLattice& whole) {
  whole_ = whole;
  if (whole.plate != nullptr) {
    plate_ = *whole.plate;
    whole_.plate = &*plate_;
  }
}

FractureRecorder::FractureRecorder(const std::filesystem::path& dir, const Simulation& sim, double effective_area,
                                   const WholeLattice& whole)
    : walls_(sim.walls().size()), effective_area_(effective_area) {
  hold(whole);
  if (!dir.empty() && !whole.placed())
    throw std::logic_error("FractureRecorder: a window's records need the whole lattice's geometry");
  if (dir.empty()) {
    after_step(sim);
    return;
  }
  breaks_path_ = dir / output_files::breaks;
  {
    std::FILE* particles = std::fopen((dir / output_files::particles).c_str(), "w");
    if (particles == nullptr)
      throw std::runtime_error(fmt::format("cannot write {}", (dir / output_files::particles).string()));
    std::fputs("node,x,y\n", particles);
    const auto put = [&](std::uint64_t n, Vec2 x) {
      std::fprintf(particles, "%llu,%.17g,%.17g\n", static_cast<unsigned long long>(n), x.x, x.y);
    };
    if (whole_.plate != nullptr) {
      // The whole plate's, a row at a time: this rank holds its window alone.
      std::uint64_t n = 0;
      for (int row = 0; row < whole_.plate->geometry().rows; ++row) {
        for (const Vec2& x : whole_.plate->rows(row, row + 1).position) put(n++, x);
      }
    } else if (whole_.lattice != nullptr) {
      for (std::size_t n = 0; n < whole_.lattice->node_count(); ++n) put(n, whole_.lattice->position[n]);
    } else {
      const LatticeModel& m = sim.model();
      for (std::size_t n = 0; n < m.node_count(); ++n) put(n, m.reference_position[n]);
    }
    std::fclose(particles);
  }
  breaks_ = std::fopen(breaks_path_.c_str(), "w");
  if (breaks_ == nullptr) throw std::runtime_error(fmt::format("cannot write {}", breaks_path_.string()));
  const char* header = "time,spring,node_i,node_j,x,y,force,energy\n";
  std::fputs(header, breaks_);
  breaks_bytes_ = std::strlen(header);
  after_step(sim);  // springs that start broken are not breaks; this only starts the wall tracks
}

FractureRecorder::FractureRecorder(const std::filesystem::path& dir, const Simulation& sim, double effective_area,
                                   const DriverState& saved, const WholeLattice& whole)
    : walls_(sim.walls().size()), effective_area_(effective_area) {
  hold(whole);
  if (!dir.empty() && !whole.placed())
    throw std::logic_error("FractureRecorder: a window's records need the whole lattice's geometry");
  if (!dir.empty()) {
    breaks_path_ = dir / output_files::breaks;
    std::error_code ec;
    if (std::filesystem::file_size(breaks_path_, ec) < saved.breaks_bytes || ec) {
      throw std::runtime_error(fmt::format("{} is shorter than at the checkpoint", breaks_path_.string()));
    }
    std::filesystem::resize_file(breaks_path_, saved.breaks_bytes);
    breaks_ = std::fopen(breaks_path_.c_str(), "a");
    if (breaks_ == nullptr) throw std::runtime_error(fmt::format("cannot write {}", breaks_path_.string()));
    breaks_bytes_ = saved.breaks_bytes;
  }
  written_ = static_cast<std::size_t>(saved.breaks_written);
  if (saved.wall_peak.size() != walls_.size()) throw std::runtime_error("checkpoint: wall tracks do not fit the case");
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    walls_[w] = {saved.wall_peak[w], saved.wall_peak_time[w], saved.wall_fell_below_at[w]};
  }
  peak_ = {saved.peak_tension_stress, saved.peak_tension_ratio};
  peak_time_ = saved.peak_tension_time;
  peak_spring_ = saved.peak_tension_spring;
}

void FractureRecorder::save(DriverState& out) {
  if (breaks_ != nullptr && (std::fflush(breaks_) != 0 || ::fsync(::fileno(breaks_)) != 0)) {
    throw std::runtime_error(fmt::format("cannot write {}", breaks_path_.string()));
  }
  out.breaks_bytes = breaks_bytes_;
  out.breaks_written = written_;
  out.wall_peak.clear();
  out.wall_peak_time.clear();
  out.wall_fell_below_at.clear();
  for (const WallTrack& t : walls_) {
    out.wall_peak.push_back(t.peak);
    out.wall_peak_time.push_back(t.peak_time);
    out.wall_fell_below_at.push_back(t.fell_below_at);
  }
  out.peak_tension_stress = peak_.stress;
  out.peak_tension_ratio = peak_.ratio;
  out.peak_tension_time = peak_time_;
  out.peak_tension_spring = peak_spring_;
}

FractureRecorder::~FractureRecorder() {
  if (breaks_ != nullptr) std::fclose(breaks_);
}

void FractureRecorder::after_step(const Simulation& sim) {
  const auto& breaks = sim.breaks();
  if (breaks_ == nullptr) {
    written_ = breaks.size();
  } else if (breaks.size() > written_) {
    for (; written_ < breaks.size(); ++written_) {
      const SpringBreak& b = breaks[written_];
      const SpringPlace at = place(sim, b.spring);
      const int n = std::fprintf(breaks_, "%.17g,%u,%llu,%llu,%.17g,%.17g,%.17g,%.17g\n", b.time, b.spring,
                                 static_cast<unsigned long long>(at.i), static_cast<unsigned long long>(at.j),
                                 at.midpoint.x, at.midpoint.y, b.force, b.energy);
      if (n < 0) throw std::runtime_error(fmt::format("cannot write {}", breaks_path_.string()));
      breaks_bytes_ += static_cast<std::uint64_t>(n);
    }
    if (std::fflush(breaks_) != 0) throw std::runtime_error(fmt::format("cannot write {}", breaks_path_.string()));
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    WallTrack& t = walls_[w];
    const double r = norm(sim.wall_reaction(w));
    if (r > t.peak) {
      t.peak = r;
      t.peak_time = sim.time();
      t.fell_below_at = -1.0;
    } else if (t.fell_below_at < 0.0 && !breaks.empty() && r < kFractureEndFraction * t.peak) {
      t.fell_below_at = sim.time();
    }
  }
}

FractureRecorder::Tension FractureRecorder::measure_tension(const Simulation& sim, StepDomain* domain) {
  const LatticeModel& m = sim.model();
  const SpringArrays& s = m.springs;
  const auto broken = sim.broken();
  const auto [first, end] = sim.own_springs();  // this process's ids
  const PeakSpringTension peak = peak_spring_tension(s, m.kinematics, sim.displacement(), broken, first, end);
  Tension now;
  // The largest force over the area is the largest of each over it: x / A rounds monotonically.
  now.stress = peak.force / effective_area_;
  now.ratio = peak.ratio;
  SpringId where = peak.ratio > 0.0 ? static_cast<SpringId>(peak.spring) : 0;
  if (domain != nullptr) {
    // The largest of each, and the first spring with the largest ratio, as one process finds them.
    now.stress = domain->max(now.stress);
    const double ratio = domain->max(now.ratio);
    where += static_cast<SpringId>(domain->spring_offset());  // the whole lattice's id
    where = static_cast<SpringId>(
        ratio == 0.0 ? 0 : domain->min(now.ratio == ratio ? where : std::numeric_limits<std::uint64_t>::max()));
    now.ratio = ratio;
  }
  if (now.ratio > peak_.ratio) {
    peak_ = now;
    peak_time_ = sim.time();
    peak_spring_ = where;
  }
  return now;
}

nlohmann::json FractureRecorder::summary(const Simulation& sim) const {
  nlohmann::json s;
  s["broken_springs"] = sim.broken_count();
  s["breaks"] = sim.breaks().size();
  s["fracture_energy"] = sim.fracture_energy();
  {
    const Vec2 mid = place(sim, peak_spring_).midpoint;
    // Sampled at history steps: the highest load any intact spring carried
    // relative to its own capacity (>= 1 means it broke).
    s["peak_tension"] = {{"ratio_to_capacity", peak_.ratio},
                         {"stress", peak_.stress},
                         {"time", peak_time_},
                         {"spring", peak_spring_},
                         {"x", mid.x},
                         {"y", mid.y}};
  }
  if (sim.breaks().empty()) {
    s["first_break"] = nullptr;
  } else {
    const SpringBreak& b = sim.breaks().front();
    const Vec2 mid = place(sim, b.spring).midpoint;
    s["first_break"] = {{"time", b.time}, {"spring", b.spring}, {"x", mid.x}, {"y", mid.y}, {"force", b.force}};
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const WallTrack& t = walls_[w];
    nlohmann::json j = {{"peak_reaction", t.peak}, {"peak_time", t.peak_time}};
    // Fracture duration: first debond until the reaction falls below 5 % of its peak.
    if (t.fell_below_at >= 0.0 && !sim.breaks().empty()) {
      j["reaction_below_5_percent_at"] = t.fell_below_at;
      j["fracture_duration"] = t.fell_below_at - sim.breaks().front().time;
    } else {
      j["reaction_below_5_percent_at"] = nullptr;
      j["fracture_duration"] = nullptr;
    }
    s["walls"][sim.walls()[w].name] = j;
  }
  return s;
}

}  // namespace latdem::io
