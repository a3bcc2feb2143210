#include "latdem/fracture/crack_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace latdem {
namespace {

constexpr std::size_t kNoSample = std::numeric_limits<std::size_t>::max();

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("crack tracker: " + what);
}

void widen(Crack& crack, Vec2 p) {
  crack.extent_min = {std::min(crack.extent_min.x, p.x), std::min(crack.extent_min.y, p.y)};
  crack.extent_max = {std::max(crack.extent_max.x, p.x), std::max(crack.extent_max.y, p.y)};
}

}  // namespace

CrackTracker::CrackTracker(const CrackLattice& lattice, std::span<const SpringId> initially_broken,
                           CrackTrackerOptions options)
    : options_(options), last_time_(-std::numeric_limits<double>::infinity()) {
  const std::size_t nodes = lattice.position.size(), springs = lattice.spring_i.size();
  require(options.speed_window >= 2, "the speed window must hold at least 2 breaks");
  require(lattice.spring_j.size() == springs && lattice.spring_triangles.size() == springs,
          "spring_i, spring_j and spring_triangles must have one entry per spring");
  require(lattice.triangle_nodes.size() % 3 == 0 && lattice.triangle_springs.size() == lattice.triangle_nodes.size(),
          "triangle_nodes and triangle_springs must have 3 entries per triangle");
  require(springs < kOutside && lattice.triangle_nodes.size() / 3 < kOutside, "too many springs or triangles");
  const std::size_t triangles = lattice.triangle_nodes.size() / 3;

  midpoint_.resize(springs);
  for (std::size_t s = 0; s < springs; ++s) {
    require(lattice.spring_i[s] < nodes && lattice.spring_j[s] < nodes, "a spring end is not a node");
    midpoint_[s] = 0.5 * (lattice.position[lattice.spring_i[s]] + lattice.position[lattice.spring_j[s]]);
  }
  centroid_.resize(triangles);
  triangle_springs_.assign(lattice.triangle_springs.begin(), lattice.triangle_springs.end());
  side_.assign(2 * springs, kOutside);
  for (std::size_t t = 0; t < triangles; ++t) {
    Vec2 sum{};
    for (int k = 0; k < 3; ++k) {
      const NodeId n = lattice.triangle_nodes[3 * t + k];
      require(n < nodes, "a triangle corner is not a node");
      sum += lattice.position[n];
      const SpringId s = triangle_springs_[3 * t + k];
      require(s < springs, "a triangle edge is not a spring");
      TriangleId* slot = side_[2 * s] == kOutside ? &side_[2 * s] : &side_[2 * s + 1];
      require(*slot == kOutside, "spring " + std::to_string(s) + " borders more than two triangles");
      *slot = static_cast<TriangleId>(t);
    }
    centroid_[t] = sum * (1.0 / 3.0);
  }
  for (std::size_t s = 0; s < springs; ++s) {
    const int sides = (side_[2 * s] != kOutside) + (side_[2 * s + 1] != kOutside);
    require(sides == lattice.spring_triangles[s], "spring " + std::to_string(s) + " borders " + std::to_string(sides) +
                                                      " triangles, spring_triangles says " +
                                                      std::to_string(lattice.spring_triangles[s]));
  }
  broken_.assign(springs, 0);
  broken_edges_.assign(triangles, 0);
  crack_of_spring_.assign(springs, kNoCrack);
  tip_slot_.assign(triangles, 0);
  start_broken(initially_broken);
}

void CrackTracker::start_broken(std::span<const SpringId> initially_broken) {
  for (const SpringId s : initially_broken) {
    require(s < broken_.size(), "initially broken spring " + std::to_string(s) + " is not a spring");
    require(!broken_[s], "spring " + std::to_string(s) + " is listed twice as initially broken");
    broken_[s] = 1;
    for (int k = 0; k < 2; ++k)
      if (side_[2 * s + k] != kOutside) ++broken_edges_[side_[2 * s + k]];
  }
  // Cracks present at the start are labelled as a whole, one per connected
  // set, in the order of their first listed spring: fed as breaks, a slit
  // listed in spring order would grow from several pieces and merge, leaving
  // ids of cracks that never existed on their own.
  std::vector<SpringId> reached;
  for (const SpringId first : initially_broken) {
    if (crack_of_spring_[first] != kNoCrack) continue;
    const auto id = static_cast<CrackId>(cracks_.size());
    Crack crack;
    crack.id = id;
    crack.initial = true;
    crack.extent_min = crack.extent_max = midpoint_[first];
    cracks_.push_back(crack);
    parent_.push_back(id);
    last_sample_.push_back(kNoSample);
    crack_of_spring_[first] = id;
    reached.assign(1, first);
    while (!reached.empty()) {
      const SpringId s = reached.back();
      reached.pop_back();
      for (int k = 0; k < 2; ++k) {
        const TriangleId t = side_[2 * s + k];
        if (t == kOutside) continue;
        for (int e = 0; e < 3; ++e) {
          const SpringId other = triangle_springs_[3 * t + e];
          if (broken_[other] && crack_of_spring_[other] == kNoCrack) {
            crack_of_spring_[other] = id;
            reached.push_back(other);
          }
        }
      }
    }
  }
  for (const SpringId s : initially_broken) {
    Crack& crack = cracks_[crack_of_spring_[s]];
    ++crack.springs;
    crack.boundary_ends += (side_[2 * s] == kOutside) + (side_[2 * s + 1] == kOutside);
    widen(crack, midpoint_[s]);
  }
  for (TriangleId t = 0; t < broken_edges_.size(); ++t) {
    if (broken_edges_[t] == 0) continue;
    SpringId edge = 0;
    for (int e = 0; e < 3; ++e)
      if (broken_[triangle_springs_[3 * t + e]]) edge = triangle_springs_[3 * t + e];
    Crack& crack = cracks_[crack_of_spring_[edge]];
    crack.length += length_inside(t);
    if (broken_edges_[t] == 1) {
      ++crack.tips;
      tip_slot_[t] = static_cast<std::uint32_t>(tip_triangles_.size());
      tip_triangles_.push_back(t);
    }
  }
  active_cracks_ = cracks_.size();
}

CrackId CrackTracker::root(CrackId id) const {
  while (parent_[id] != id) id = parent_[id];
  return id;
}

CrackId CrackTracker::root_compressing(CrackId id) {
  while (parent_[id] != id) {
    parent_[id] = parent_[parent_[id]];  // path halving
    id = parent_[id];
  }
  return id;
}

CrackId CrackTracker::crack_of(SpringId spring) const {
  return broken(spring) ? root(crack_of_spring_[spring]) : kNoCrack;
}

double CrackTracker::length_inside(TriangleId t) const {
  Vec2 cut[3];
  int n = 0;
  for (int e = 0; e < 3; ++e) {
    const SpringId s = triangle_springs_[3 * t + e];
    if (broken_[s]) cut[n++] = midpoint_[s];
  }
  if (n == 2) return norm(cut[1] - cut[0]);
  if (n == 3) return norm(cut[0] - centroid_[t]) + norm(cut[1] - centroid_[t]) + norm(cut[2] - centroid_[t]);
  return 0.0;  // a tip: the crack ends on the broken edge
}

CrackId CrackTracker::crack_beside(TriangleId t, SpringId spring) {
  if (t == kOutside) return kNoCrack;
  // The broken edges of one triangle are of one crack by definition.
  for (int e = 0; e < 3; ++e) {
    const SpringId s = triangle_springs_[3 * t + e];
    if (s != spring && broken_[s]) return root_compressing(crack_of_spring_[s]);
  }
  return kNoCrack;
}

CrackId CrackTracker::merge(CrackId a, CrackId b, const SpringBreak& spring_break) {
  const CrackId kept = std::min(a, b), absorbed = std::max(a, b);
  parent_[absorbed] = kept;
  Crack& k = cracks_[kept];
  Crack& m = cracks_[absorbed];
  m.merged_into = kept;
  k.springs += m.springs;
  k.breaks += m.breaks;
  k.tips += m.tips;
  k.boundary_ends += m.boundary_ends;
  k.length += m.length;
  k.first_break_time = std::min(k.first_break_time, m.first_break_time);
  k.peak_speed = std::max(k.peak_speed, m.peak_speed);
  widen(k, m.extent_min);
  widen(k, m.extent_max);
  --active_cracks_;
  merges_.push_back({spring_break.time, kept, absorbed, spring_break.spring, midpoint_[spring_break.spring]});
  return kept;
}

void CrackTracker::add(std::span<const SpringBreak> breaks) {
  for (const SpringBreak& b : breaks) add(b);
}

void CrackTracker::add(const SpringBreak& spring_break) {
  const SpringId s = spring_break.spring;
  const double time = spring_break.time;
  require(s < broken_.size(), "broken spring " + std::to_string(s) + " is not a spring");
  require(!broken_[s], "spring " + std::to_string(s) + " breaks twice");
  require(std::isfinite(time) && time >= last_time_,
          "breaks must come in time order, got " + std::to_string(time) + " after " + std::to_string(last_time_));
  last_time_ = time;
  const TriangleId side[2] = {side_[2 * s], side_[2 * s + 1]};

  const CrackId beside[2] = {crack_beside(side[0], s), crack_beside(side[1], s)};
  double before = 0.0;
  for (const TriangleId t : side)
    if (t != kOutside) before += length_inside(t);
  broken_[s] = 1;
  for (const TriangleId t : side)
    if (t != kOutside) ++broken_edges_[t];

  CrackId id = beside[0] != kNoCrack ? beside[0] : beside[1];
  if (id == kNoCrack) {
    id = static_cast<CrackId>(cracks_.size());
    Crack crack;
    crack.id = id;
    crack.first_break_time = time;
    crack.extent_min = crack.extent_max = midpoint_[s];
    cracks_.push_back(crack);
    parent_.push_back(id);
    last_sample_.push_back(kNoSample);
    ++active_cracks_;
  } else if (beside[0] != kNoCrack && beside[1] != kNoCrack && beside[0] != beside[1]) {
    id = merge(beside[0], beside[1], spring_break);
  }
  crack_of_spring_[s] = id;

  Crack& crack = cracks_[id];
  double after = 0.0;
  for (const TriangleId t : side)
    if (t != kOutside) after += length_inside(t);
  crack.length += after - before;
  crack.grown_length += after - before;
  ++crack.springs;
  ++crack.breaks;
  crack.last_break_time = time;
  crack.boundary_ends += (side[0] == kOutside) + (side[1] == kOutside);
  widen(crack, midpoint_[s]);

  // The crack's tips change only in the spring's own triangles: one that
  // had no broken edge holds a tip now, one that had one no longer does.
  for (const TriangleId t : side) {
    if (t == kOutside) continue;
    if (broken_edges_[t] == 1) {
      ++crack.tips;
      tip_slot_[t] = static_cast<std::uint32_t>(tip_triangles_.size());
      tip_triangles_.push_back(t);
    } else if (broken_edges_[t] == 2) {
      --crack.tips;
      const TriangleId moved = tip_triangles_.back();
      tip_triangles_[tip_slot_[t]] = moved;
      tip_slot_[moved] = tip_slot_[t];
      tip_triangles_.pop_back();
    }
  }
  // A fork: the break completes one triangle and opens a tip in the other.
  // (Completing a triangle whose far side is the outside reaches the
  // boundary; one whose far side was cracked already closes a loop or joins
  // another crack: no new tip, no fork.)
  for (int k = 0; k < 2; ++k) {
    const TriangleId fork = side[k], beyond = side[1 - k];
    if (fork != kOutside && beyond != kOutside && broken_edges_[fork] == 3 && broken_edges_[beyond] == 1) {
      branches_.push_back({time, id, fork, centroid_[fork]});
    }
  }

  const std::size_t sample = samples_.size();
  samples_.push_back({id, time, midpoint_[s], crack.length, crack.grown_length, 0.0});
  previous_sample_.push_back(last_sample_[id]);
  last_sample_[id] = sample;
  const double speed = windowed_speed(sample);
  samples_[sample].speed = speed;
  if (speed > crack.peak_speed) crack.peak_speed = speed;  // false for NaN
}

double CrackTracker::windowed_speed(std::size_t newest) const {
  // Least squares over the window, times taken from the newest so that the
  // sums do not lose the window's spread to the size of the time itself.
  const double t0 = samples_[newest].time, g0 = samples_[newest].grown_length;
  std::size_t n = 0;
  double sum_t = 0.0, sum_g = 0.0;
  for (std::size_t i = newest; i != kNoSample && n < options_.speed_window; i = previous_sample_[i], ++n) {
    sum_t += samples_[i].time - t0;
    sum_g += samples_[i].grown_length - g0;
  }
  if (n < options_.speed_window) return std::numeric_limits<double>::quiet_NaN();
  const double mean_t = sum_t / static_cast<double>(n), mean_g = sum_g / static_cast<double>(n);
  double stt = 0.0, stg = 0.0;
  std::size_t k = 0;
  for (std::size_t i = newest; k < n; i = previous_sample_[i], ++k) {
    const double dt = samples_[i].time - t0 - mean_t;
    stt += dt * dt;
    stg += dt * (samples_[i].grown_length - g0 - mean_g);
  }
  // All of the window's breaks in one time step: faster than the run resolves.
  if (stt == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return stg / stt;
}

std::vector<CrackTip> CrackTracker::tips(CrackId id) const {
  std::vector<CrackTip> found;
  for (const TriangleId t : tip_triangles_) {
    for (int e = 0; e < 3; ++e) {
      const SpringId s = triangle_springs_[3 * t + e];
      if (broken_[s] && root(crack_of_spring_[s]) == id) found.push_back({t, s, midpoint_[s]});
    }
  }
  return found;
}

std::vector<TipSample> CrackTracker::tip_history(CrackId id) const {
  std::vector<TipSample> history;
  for (std::size_t i = last_sample_.at(id); i != kNoSample; i = previous_sample_[i]) history.push_back(samples_[i]);
  std::reverse(history.begin(), history.end());
  return history;
}

CrackTracker track_cracks(const CrackLattice& lattice, std::span<const SpringBreak> breaks,
                          std::span<const SpringId> initially_broken, CrackTrackerOptions options) {
  CrackTracker tracker(lattice, initially_broken, options);
  tracker.add(breaks);
  return tracker;
}

}  // namespace latdem
