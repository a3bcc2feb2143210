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

  const BandSchedule& b = model.schedule;
  BandSchedule& wb = w.schedule;
  for (const NodeId n : b.node_begin) wb.node_begin.push_back(local(std::clamp(n, begin, end)));
  for (const std::size_t e : b.spring_begin) wb.spring_begin.push_back(kept_below(springs, e));
  for (const std::size_t e : b.spring_last_row) wb.spring_last_row.push_back(kept_below(springs, e));
  for (const std::size_t t : b.triangle_begin) wb.triangle_begin.push_back(kept_below(triangles, t));
  for (const std::size_t t : b.triangle_last_row) wb.triangle_last_row.push_back(kept_below(triangles, t));

  if (ids != nullptr) *ids = {begin, std::move(springs), std::move(triangles)};
  return w;
}

}  // namespace latdem
