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

/// The least-squares slope of value against time over the newest `window`
/// entries of a chain (previous[i], the one before i), NaN with fewer, or
/// with all of them at one time (faster than the run resolves). Times and
/// values are taken from the newest so that the sums do not lose the
/// window's spread to the size of the time itself.
template <class Time, class Value>
double windowed_slope(std::size_t newest, const std::vector<std::size_t>& previous, std::size_t window, Time time,
                      Value value) {
  const double t0 = time(newest), v0 = value(newest);
  std::size_t n = 0;
  double sum_t = 0.0, sum_v = 0.0;
  for (std::size_t i = newest; i != kNoSample && n < window; i = previous[i], ++n) {
    sum_t += time(i) - t0;
    sum_v += value(i) - v0;
  }
  if (n < window) return std::numeric_limits<double>::quiet_NaN();
  const double mean_t = sum_t / static_cast<double>(n), mean_v = sum_v / static_cast<double>(n);
  double stt = 0.0, stv = 0.0;
  std::size_t k = 0;
  for (std::size_t i = newest; k < n; i = previous[i], ++k) {
    const double dt = time(i) - t0 - mean_t;
    stt += dt * dt;
    stv += dt * (value(i) - v0 - mean_v);
  }
  if (stt == 0.0) return std::numeric_limits<double>::quiet_NaN();
  return stv / stt;
}

}  // namespace

CrackTracker::CrackTracker(const Triangulation& lattice, std::span<const SpringId> initially_broken,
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
  tip_in_.assign(triangles, kNoTip);
  passed_by_.assign(triangles, kNoTip);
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
    const CrackId id = new_crack(first, true, 0.0);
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
      birth(t, edge, crack.id, 0.0, true);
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

CrackId CrackTracker::new_crack(SpringId first, bool initial, double time) {
  const auto id = static_cast<CrackId>(cracks_.size());
  Crack crack;
  crack.id = id;
  crack.initial = initial;
  crack.first_break_time = time;
  crack.extent_min = crack.extent_max = midpoint_[first];
  cracks_.push_back(crack);
  parent_.push_back(id);
  last_sample_.push_back(kNoSample);
  ++active_cracks_;
  return id;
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
  k.peak_growth_rate = std::max(k.peak_growth_rate, m.peak_growth_rate);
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

  const bool joins = beside[0] != kNoCrack && beside[1] != kNoCrack && beside[0] != beside[1];
  CrackId id = beside[0] != kNoCrack ? beside[0] : beside[1];
  if (id == kNoCrack) {
    id = new_crack(s, false, time);
  } else if (joins) {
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
  // The tip in a triangle that had one broken edge advances into the
  // triangle beyond, where that had none, or dies.
  TipId moved = kNoTip;
  for (int k = 0; k < 2; ++k) {
    const TriangleId from = side[k], beyond = side[1 - k];
    if (from == kOutside || broken_edges_[from] != 2) continue;
    if (beyond != kOutside && broken_edges_[beyond] == 1) {
      moved = tip_in_[from];
      advance(moved, beyond, s, time);
    } else {
      kill(from, beyond == kOutside ? TipDeath::boundary : joins ? TipDeath::merged : TipDeath::other, time);
    }
  }
  // A triangle with one broken edge and no tip moved in: a tip is born, of
  // a new crack, or of a fork where the break completes the triangle on its
  // other side (completing a triangle whose far side is the outside reaches
  // the boundary; one whose far side was cracked already closes a loop or
  // joins another crack: no new tip, no fork).
  TipId born = kNoTip;
  for (int k = 0; k < 2; ++k) {
    const TriangleId t = side[k], fork = side[1 - k];
    if (t == kOutside || broken_edges_[t] != 1 || tip_in_[t] != kNoTip) continue;
    const TipId tip = birth(t, s, id, time, false);
    if (born == kNoTip) born = tip;
    if (fork != kOutside && broken_edges_[fork] == 3) {
      tip_tracks_[tip].branched_from = passed_by_[fork];
      branches_.push_back({time, id, fork, centroid_[fork], tip, passed_by_[fork]});
    }
  }

  const TipId tip = moved != kNoTip ? moved : born;
  const double speed = tip != kNoTip ? tip_tracks_[tip].speed : std::numeric_limits<double>::quiet_NaN();
  if (speed > crack.peak_speed) crack.peak_speed = speed;  // false for NaN
  const std::size_t sample = samples_.size();
  samples_.push_back({id, time, midpoint_[s], crack.length, crack.grown_length, tip, speed});
  previous_sample_.push_back(last_sample_[id]);
  last_sample_[id] = sample;
  const double rate = growth_rate(sample);
  if (rate > crack.peak_growth_rate) crack.peak_growth_rate = rate;
}

TipId CrackTracker::birth(TriangleId triangle, SpringId spring, CrackId crack, double time, bool initial) {
  const auto id = static_cast<TipId>(tip_tracks_.size());
  TipTrack tip;
  tip.id = id;
  tip.crack = crack;
  tip.initial = initial;
  tip.birth_time = time;
  tip.birth_position = tip.position = midpoint_[spring];
  tip.triangle = triangle;
  tip.spring = spring;
  tip.speed = std::numeric_limits<double>::quiet_NaN();
  tip_tracks_.push_back(tip);
  tip_in_[triangle] = id;
  last_point_.push_back(tip_points_.size());
  previous_point_.push_back(kNoSample);
  tip_points_.push_back({time, tip.position, 0.0});
  return id;
}

void CrackTracker::advance(TipId id, TriangleId to, SpringId spring, double time) {
  TipTrack& tip = tip_tracks_[id];
  const Vec2 p = midpoint_[spring];
  tip.travelled += norm(p - tip.position);  // inside the triangle it leaves: the crack length's polyline
  tip_in_[tip.triangle] = kNoTip;
  passed_by_[tip.triangle] = id;
  tip_in_[to] = id;
  tip.triangle = to;
  tip.spring = spring;
  tip.position = p;
  ++tip.advances;
  previous_point_.push_back(last_point_[id]);
  last_point_[id] = tip_points_.size();
  tip_points_.push_back({time, p, tip.travelled});
  tip.speed = tip_speed(id);
  if (tip.speed > tip.peak_speed) tip.peak_speed = tip.speed;  // false for NaN
}

void CrackTracker::kill(TriangleId triangle, TipDeath why, double time) {
  TipTrack& tip = tip_tracks_[tip_in_[triangle]];
  tip.death = why;
  tip.death_time = time;
  tip_in_[triangle] = kNoTip;
}

double CrackTracker::growth_rate(std::size_t newest) const {
  return windowed_slope(
      newest, previous_sample_, options_.speed_window, [&](std::size_t i) { return samples_[i].time; },
      [&](std::size_t i) { return samples_[i].grown_length; });
}

double CrackTracker::tip_speed(TipId tip) const {
  return windowed_slope(
      last_point_[tip], previous_point_, options_.speed_window, [&](std::size_t i) { return tip_points_[i].time; },
      [&](std::size_t i) { return tip_points_[i].travelled; });
}

std::vector<TipPoint> CrackTracker::tip_track_history(TipId id) const {
  std::vector<TipPoint> history;
  for (std::size_t i = last_point_.at(id); i != kNoSample; i = previous_point_[i]) history.push_back(tip_points_[i]);
  std::reverse(history.begin(), history.end());
  return history;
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

CrackTracker track_cracks(const Triangulation& lattice, std::span<const SpringBreak> breaks,
                          std::span<const SpringId> initially_broken, CrackTrackerOptions options) {
  CrackTracker tracker(lattice, initially_broken, options);
  tracker.add(breaks);
  return tracker;
}

}  // namespace latdem
