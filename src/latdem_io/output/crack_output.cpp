#include "latdem_io/output/crack_output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "latdem/fracture/crack_front.hpp"
#include "latdem/fracture/crack_neighbourhood.hpp"
#include "latdem/fracture/crack_tracker.hpp"
#include "latdem/material/wave_speeds.hpp"
#include "latdem_io/output/atomic_file.hpp"
#include "latdem_io/output/output_files.hpp"

namespace latdem::io {
namespace {

nlohmann::json point(Vec2 p) {
  return nlohmann::json::array({p.x, p.y});
}

}  // namespace

namespace {

CrackTracker whole_lattice_tracker(const Triangulation& lattice, const Simulation& sim) {
  std::vector<std::uint8_t> in_log(lattice.spring_count(), 0);
  for (const SpringBreak& b : sim.breaks()) in_log[b.spring] = 1;
  std::vector<SpringId> initially_broken;
  const auto broken = sim.broken();
  for (SpringId e = 0; e < broken.size(); ++e)
    if (broken[e] != 0 && in_log[e] == 0) initially_broken.push_back(e);
  CrackTracker tracker(lattice, initially_broken);
  tracker.add(std::span<const SpringBreak>(sim.breaks()));
  return tracker;
}

/// The springs that started broken (ascending, as the whole lattice's
/// tracker gets them) and those in the log, in their neighbourhood.
CrackTracker window_tracker(const WholeLattice& whole, const Simulation& sim,
                            std::span<const std::uint64_t> initially_broken) {
  std::vector<std::uint64_t> broken(initially_broken.begin(), initially_broken.end());
  broken.reserve(broken.size() + sim.breaks().size());
  for (const SpringBreak& b : sim.breaks()) broken.push_back(b.spring);
  const CrackNeighbourhood near = whole.plate != nullptr ? hex_crack_neighbourhood(*whole.plate, broken)
                                                         : crack_neighbourhood(*whole.lattice, broken);
  std::vector<SpringId> started;
  started.reserve(initially_broken.size());
  for (const std::uint64_t e : initially_broken) started.push_back(near.compact_spring(e));
  CrackTracker tracker(near.lattice, started);
  tracker.add(std::span<const SpringBreak>(near.compact_breaks(sim.breaks())));
  return tracker;
}

}  // namespace

nlohmann::json write_crack_record(const std::filesystem::path& dir, const Triangulation& lattice, double spacing,
                                  const Simulation& sim, const Material& material, const WholeLattice& whole,
                                  std::span<const std::uint64_t> window_initially_broken) {
  if (!whole.placed()) return nullptr;
  const CrackTracker tracker =
      whole.window ? window_tracker(whole, sim, window_initially_broken) : whole_lattice_tracker(lattice, sim);

  // tip: the tip the break moved or made (empty if none); speed: that tip's,
  // empty until its window is full.
  std::string csv = "time,crack,tip,x,y,length,speed\n";
  for (const TipSample& s : tracker.samples()) {
    csv += fmt::format("{:.17g},{},{},{:.17g},{:.17g},{:.17g},{}\n", s.time, s.crack,
                       s.tip == kNoTip ? std::string() : std::to_string(s.tip), s.position.x, s.position.y, s.length,
                       std::isfinite(s.speed) ? fmt::format("{:.17g}", s.speed) : std::string());
  }
  if (!dir.empty()) write_file_atomically(dir / output_files::crack, csv);

  const ElasticWaveSpeeds c = elastic_wave_speeds(material);
  nlohmann::json out;
  out["rayleigh_speed"] = c.rayleigh;
  out["shear_wave_speed"] = c.s;
  out["p_wave_speed"] = c.p;
  double peak = 0.0;
  nlohmann::json cracks = nlohmann::json::array();
  for (const Crack& k : tracker.cracks()) {
    if (!k.active()) continue;
    peak = std::max(peak, k.peak_speed);
    cracks.push_back({{"id", k.id},
                      {"initial", k.initial},
                      {"first_break_time", k.first_break_time},
                      {"last_break_time", k.last_break_time},
                      {"springs", k.springs},
                      {"length", k.length},
                      {"tips", k.tips},
                      {"boundary_ends", k.boundary_ends},
                      {"extent", {point(k.extent_min), point(k.extent_max)}},
                      {"peak_speed", k.peak_speed},
                      {"peak_growth_rate", k.peak_growth_rate},
                      {"peak_speed_over_rayleigh", k.peak_speed / c.rayleigh}});
  }
  out["cracks"] = std::move(cracks);
  out["tips"] = tracker.tip_tracks().size();
  // The fastest tip: what a continuum's c_R bounds. A tip's speed is a fit
  // over its window of points (CrackTrackerOptions): until a window fills,
  // there is none, which is no speed of 0.
  if (peak > 0.0) {
    out["peak_crack_speed"] = peak;
    out["peak_crack_speed_over_rayleigh"] = peak / c.rayleigh;
  } else {
    std::uint32_t most_advances = 0;
    for (const TipTrack& t : tracker.tip_tracks()) most_advances = std::max(most_advances, t.advances);
    const std::size_t window = CrackTrackerOptions{}.speed_window;
    out["peak_crack_speed"] = nullptr;
    out["peak_crack_speed_over_rayleigh"] = nullptr;
    out["peak_crack_speed_note"] =
        sim.breaks().empty()
            ? std::string("not measured: no spring broke during the run")
            : fmt::format(
                  "not measured: no crack tip advanced {} times in a row (the most: {}), the {} points "
                  "of the tracker's speed window; see front_speed",
                  window - 1, most_advances, window);
  }
  // The front's speed from the breaks, which needs no tip to run long.
  const CrackId longest = longest_reaching_crack(tracker);
  const auto front = longest == kNoCrack ? std::nullopt : crack_front_speed(tracker, longest, 4.0 * spacing);
  if (front) {
    out["front_speed"] = {{"speed", front->speed},
                          {"over_rayleigh", front->speed / c.rayleigh},
                          {"crack", front->crack},
                          {"reach", front->reach},
                          {"duration", front->duration},
                          {"breaks", front->breaks},
                          {"method",
                           "least-squares slope of the reach (farthest break of the crack from its first) against "
                           "time, over the breaks between 10 % and 90 % of the final reach"}};
  } else {
    out["front_speed"] = nullptr;
    out["front_speed_note"] = fmt::format(
        "not measured: no crack reached 4 spacings ({:.3g} m) from its first break through 3 breaks at distinct "
        "times",
        4.0 * spacing);
  }
  nlohmann::json branches = nlohmann::json::array();
  for (const BranchEvent& b : tracker.branches())
    branches.push_back({{"time", b.time}, {"crack", b.crack}, {"position", point(b.position)}});
  out["branches"] = std::move(branches);
  nlohmann::json merges = nlohmann::json::array();
  for (const MergeEvent& m : tracker.merges())
    merges.push_back({{"time", m.time}, {"kept", m.kept}, {"absorbed", m.absorbed}, {"position", point(m.position)}});
  out["merges"] = std::move(merges);
  return out;
}

}  // namespace latdem::io
