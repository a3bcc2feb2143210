#include "latdem/dem/model_window.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace latdem {
namespace {

/// The entries of `all` at `kept` (ascending ids); empty stays empty.
template <typename T>
std::vector<T> kept_entries(const std::vector<T>& all, const std::vector<std::uint32_t>& kept, std::size_t per = 1) {
  std::vector<T> out;
  if (all.empty()) return out;
  out.reserve(per * kept.size());
  for (const std::uint32_t k : kept)
    for (std::size_t c = 0; c < per; ++c) out.push_back(all[per * k + c]);
  return out;
}

/// How many of the ascending `kept` ids lie below `id`: the window's index of the model's index `id`.
std::size_t kept_below(const std::vector<std::uint32_t>& kept, std::size_t id) {
  return static_cast<std::size_t>(std::lower_bound(kept.begin(), kept.end(), id) - kept.begin());
}

}  // namespace

LatticeModel model_window(const LatticeModel& model, NodeId begin, NodeId end, ModelWindow* ids) {
  if (!(begin < end && end <= model.node_count())) {
    throw std::invalid_argument("a model window must be a non-empty range of its " +
                                std::to_string(model.node_count()) + " particles, got [" + std::to_string(begin) +
                                ", " + std::to_string(end) + ")");
  }
  const auto inside = [&](NodeId n) { return n >= begin && n < end; };
  const auto local = [&](NodeId n) { return static_cast<NodeId>(n - begin); };
  LatticeModel w;
  w.kinematics = model.kinematics;
  w.spring_model = model.spring_model;
  w.triangle_damage = model.triangle_damage;
  w.window = true;
  w.reference_position.assign(model.reference_position.begin() + begin, model.reference_position.begin() + end);
  w.mass.assign(model.mass.begin() + begin, model.mass.begin() + end);
  w.inverse_mass.assign(model.inverse_mass.begin() + begin, model.inverse_mass.begin() + end);

  const SpringArrays& s = model.springs;
  std::vector<std::uint32_t> springs;
  for (std::size_t e = 0; e < s.size(); ++e)
    if (inside(s.node_i[e]) && inside(s.node_j[e])) springs.push_back(static_cast<std::uint32_t>(e));
  SpringArrays& ws = w.springs;
  for (const std::uint32_t e : springs) {
    ws.node_i.push_back(local(s.node_i[e]));
    ws.node_j.push_back(local(s.node_j[e]));
  }
  ws.rest_direction = kept_entries(s.rest_direction, springs);
  ws.rest_length = kept_entries(s.rest_length, springs);
  gather_law_parameters(s, springs, ws);

  // Triangle terms are in the lattice's triangle order (area and couplings
  // alike), and a triangle among the window's particles has its three edges there too.
  const auto spring_index = [&](SpringId e) { return static_cast<SpringId>(kept_below(springs, e)); };
  std::vector<std::uint32_t> triangles;
  const SpringModelTerms terms = model.terms();
  const std::size_t triangle_count = terms.area ? model.area.size() : model.couplings.size();
  for (std::size_t t = 0; t < triangle_count; ++t) {
    bool all = true;
    for (std::size_t k = 0; k < 3; ++k) {
      const SpringId e = terms.area ? model.area.springs[3 * t + k] : model.couplings.springs[3 * t + k];
      all = all && inside(s.node_i[e]) && inside(s.node_j[e]);
    }
    if (all) triangles.push_back(static_cast<std::uint32_t>(t));
  }
  if (terms.area) {
    for (const NodeId n : kept_entries(model.area.nodes, triangles, 3)) w.area.nodes.push_back(local(n));
    for (const SpringId e : kept_entries(model.area.springs, triangles, 3)) w.area.springs.push_back(spring_index(e));
    w.area.rest_area = kept_entries(model.area.rest_area, triangles);
    w.area.stiffness = kept_entries(model.area.stiffness, triangles);
  }
  if (terms.couplings) {
    for (const SpringId e : kept_entries(model.couplings.springs, triangles, 3))
      w.couplings.springs.push_back(spring_index(e));
    w.couplings.coupling = kept_entries(model.couplings.coupling, triangles, 3);
    w.couplings.edge_stiffness = kept_entries(model.couplings.edge_stiffness, triangles, 3);
    w.couplings.corner_mass = kept_entries(model.couplings.corner_mass, triangles);
  }

  w.schedule = band_schedule_part(model.schedule, begin, end, springs, triangles);

  if (ids != nullptr) *ids = {begin, std::move(springs), std::move(triangles)};
  return w;
}

BandSchedule band_schedule_part(const BandSchedule& b, NodeId begin, NodeId end,
                                const std::vector<std::uint32_t>& springs,
                                const std::vector<std::uint32_t>& triangles) {
  BandSchedule wb;
  for (const NodeId n : b.node_begin) wb.node_begin.push_back(static_cast<NodeId>(std::clamp(n, begin, end) - begin));
  for (const std::size_t e : b.spring_begin) wb.spring_begin.push_back(kept_below(springs, e));
  for (const std::size_t e : b.spring_last_row) wb.spring_last_row.push_back(kept_below(springs, e));
  for (const std::size_t t : b.triangle_begin) wb.triangle_begin.push_back(kept_below(triangles, t));
  for (const std::size_t t : b.triangle_last_row) wb.triangle_last_row.push_back(kept_below(triangles, t));
  return wb;
}

std::pair<NodeId, NodeId> window_particles(const Triangulation& lattice, const BandSchedule& s, std::size_t first_band,
                                           std::size_t end_band) {
  if (!(first_band < end_band && end_band <= s.bands()))
    throw std::invalid_argument("window_particles: bands [" + std::to_string(first_band) + ", " +
                                std::to_string(end_band) + ") of " + std::to_string(s.bands()));
  NodeId lo = s.node_begin[first_band], hi = s.node_begin[end_band];
  const auto touch = [&](NodeId n) {
    lo = std::min(lo, n);
    hi = std::max(hi, static_cast<NodeId>(n + 1));
  };
  // The crossing of boundary b: its springs and triangles (the schedule's
  // ranges from band b's last row on), with the particles they join.
  const auto crossing = [&](std::size_t b) {
    for (std::size_t e = s.spring_last_row[b]; e < s.spring_begin[b + 1]; ++e) {
      touch(lattice.spring_i[e]);
      touch(lattice.spring_j[e]);
    }
    for (std::size_t t = s.triangle_last_row[b]; t < s.triangle_begin[b + 1]; ++t)
      for (std::size_t k = 0; k < 3; ++k) touch(lattice.triangle_nodes[3 * t + k]);
  };
  if (first_band > 0) crossing(first_band - 1);
  if (end_band < s.bands()) crossing(end_band - 1);
  return {lo, hi};
}

std::pair<NodeId, NodeId> triangle_closure(const Triangulation& whole, NodeId begin, NodeId end) {
  NodeId lo = begin, hi = end;
  const std::vector<NodeId>& v = whole.triangle_nodes;
  for (std::size_t t = 0; 3 * t < v.size(); ++t) {
    const NodeId a = v[3 * t], b = v[3 * t + 1], c = v[3 * t + 2];
    const NodeId least = std::min({a, b, c}), most = std::max({a, b, c});
    if (most < begin || least >= end) continue;
    lo = std::min(lo, least);
    hi = std::max(hi, static_cast<NodeId>(most + 1));
  }
  return {lo, hi};
}

TriangulationPart triangulation_part(const Triangulation& whole, NodeId begin, NodeId end, PartSprings which) {
  if (!(begin < end && end <= whole.node_count()))
    throw std::invalid_argument("a triangulation part must be a non-empty range of its " +
                                std::to_string(whole.node_count()) + " particles");
  const auto inside = [&](NodeId n) { return n >= begin && n < end; };
  TriangulationPart p;
  p.node_begin = begin;
  Triangulation& t = p.lattice;
  t.position.assign(whole.position.begin() + begin, whole.position.begin() + end);
  const auto triangle_inside = [&](std::size_t k) {
    const NodeId* n = &whole.triangle_nodes[3 * k];
    return inside(n[0]) && inside(n[1]) && inside(n[2]);
  };
  std::vector<bool> bordered;  // of_triangles: the springs a triangle of the part borders
  if (which == PartSprings::of_triangles) {
    bordered.assign(whole.spring_count(), false);
    for (std::size_t k = 0; 3 * k < whole.triangle_nodes.size(); ++k)
      if (triangle_inside(k))
        for (std::size_t c = 0; c < 3; ++c) bordered[whole.triangle_springs[3 * k + c]] = true;
  }
  for (std::size_t e = 0; e < whole.spring_count(); ++e) {
    if (!inside(whole.spring_i[e]) || !inside(whole.spring_j[e])) continue;
    if (!bordered.empty() && !bordered[e]) continue;
    p.springs.push_back(static_cast<std::uint32_t>(e));
    t.spring_i.push_back(whole.spring_i[e] - begin);
    t.spring_j.push_back(whole.spring_j[e] - begin);
    t.spring_triangles.push_back(whole.spring_triangles[e]);
  }
  for (std::size_t k = 0; 3 * k < whole.triangle_nodes.size(); ++k) {
    if (!triangle_inside(k)) continue;
    const NodeId* n = &whole.triangle_nodes[3 * k];
    p.triangles.push_back(static_cast<std::uint32_t>(k));
    for (std::size_t c = 0; c < 3; ++c) {
      t.triangle_nodes.push_back(n[c] - begin);
      t.triangle_springs.push_back(static_cast<SpringId>(kept_below(p.springs, whole.triangle_springs[3 * k + c])));
    }
  }
  return p;
}

}  // namespace latdem
