#include "latdem/dem/boundary.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <tuple>

#include "latdem/dem/step_domain.hpp"

namespace latdem {

Boundary::Boundary(std::vector<RigidWall> walls, std::vector<NodalLoad> loads, std::size_t nodes,
                   std::vector<NodeId> band_node_begin)
    : walls_(std::move(walls)), loads_(std::move(loads)), band_node_begin_(std::move(band_node_begin)) {
  free_.assign(nodes, {1.0, 1.0});
  std::vector<int> owner_x(nodes, -1), owner_y(nodes, -1);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (NodeId node : walls_[w].nodes) {
      for (auto [prescribed, owner, flag] : {std::tuple{walls_[w].ux.has_value(), &owner_x, &free_[node].x},
                                             std::tuple{walls_[w].uy.has_value(), &owner_y, &free_[node].y}}) {
        if (!prescribed) continue;
        if ((*owner)[node] >= 0 && (*owner)[node] != static_cast<int>(w)) {
          throw std::invalid_argument(fmt::format("walls \"{}\" and \"{}\" both prescribe a displacement of node {}",
                                                  walls_[(*owner)[node]].name, walls_[w].name, node));
        }
        (*owner)[node] = static_cast<int>(w);
        *flag = 0.0;
      }
    }
  }
  reactions_.assign(walls_.size(), {});
  reactions_before_.assign(walls_.size(), {});
  const auto by_band = [&](const NodeSet& set, std::vector<NodeId>& sorted, std::vector<std::size_t>& band_begin) {
    sorted = set;
    std::sort(sorted.begin(), sorted.end());
    band_begin.clear();
    for (NodeId first : band_node_begin_) {
      band_begin.push_back(
          static_cast<std::size_t>(std::lower_bound(sorted.begin(), sorted.end(), first) - sorted.begin()));
    }
  };
  wall_nodes_.resize(walls_.size());
  wall_band_begin_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) by_band(walls_[w].nodes, wall_nodes_[w], wall_band_begin_[w]);
  load_nodes_.resize(loads_.size());
  load_band_begin_.resize(loads_.size());
  for (std::size_t l = 0; l < loads_.size(); ++l) {
    NodalLoad& load = loads_[l];
    if (!load.weight.empty() && load.weight.size() != load.nodes.size())
      throw std::invalid_argument(
          fmt::format("load \"{}\": {} weights for {} particles", load.name, load.weight.size(), load.nodes.size()));
    if (!load.weight.empty() && !std::is_sorted(load.nodes.begin(), load.nodes.end())) {
      // The sweep walks each load's particles in id order: keep the weights with them.
      std::vector<std::size_t> order(load.nodes.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(),
                [&](std::size_t a, std::size_t b) { return load.nodes[a] < load.nodes[b]; });
      NodeSet sorted(order.size());
      std::vector<double> weight(load.weight.empty() ? 0 : order.size());
      std::vector<std::uint32_t> place(load.whole_place.empty() ? 0 : order.size());
      for (std::size_t k = 0; k < order.size(); ++k) {
        sorted[k] = load.nodes[order[k]];
        if (!weight.empty()) weight[k] = load.weight[order[k]];
        if (!place.empty()) place[k] = load.whole_place[order[k]];
      }
      load.nodes = std::move(sorted);
      load.weight = std::move(weight);
      load.whole_place = std::move(place);
    }
    by_band(load.nodes, load_nodes_[l], load_band_begin_[l]);
  }
  band_reactions_.assign((band_node_begin_.size() - 1) * stride(), {});
  // One work term per particle of each whole load, in its order.
  std::size_t load_particles = 0;
  for (const NodalLoad& load : loads_) {
    if (load.whole_count > 0 && load.whole_place.size() != load.nodes.size())
      throw std::invalid_argument(fmt::format("load \"{}\": {} places for {} particles", load.name,
                                              load.whole_place.size(), load.nodes.size()));
    load_term_begin_.push_back(load_particles);
    load_particles += load.whole_count > 0 ? load.whole_count : load.nodes.size();
  }
  load_work_terms_.assign(load_particles, 0.0);
  wall_motion_.assign(walls_.size(), {});
  load_force_.assign(loads_.size(), {});
}

void Boundary::set_load_factor(std::size_t k, TimeFunction factor) {
  if (k >= loads_.size()) throw std::out_of_range("set_load_factor: no load " + std::to_string(k));
  loads_[k].factor = std::move(factor);
}

void Boundary::impose(double t, std::span<Vec2> u, std::span<Vec2> v) const {
  for (const RigidWall& wall : walls_) impose_wall_motion(wall, t, u, v);
}

void Boundary::add_loads(double t, std::span<Vec2> f) const {
  for (const NodalLoad& load : loads_) add_nodal_load(load, t, f);
}

void Boundary::move_to(double t) {
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_motion_[w] = wall_motion_at(walls_[w], t);
  for (std::size_t l = 0; l < loads_.size(); ++l) load_force_[l] = loads_[l].force_at(t);
}

void Boundary::impose_in_band(std::size_t band, std::span<Vec2> u, std::span<Vec2> v) const {
  for (std::size_t w = 0; w < walls_.size(); ++w)
    impose_wall_motion(walls_[w], wall_motion_[w], wall_nodes_in_band(w, band), u, v);
}

void Boundary::add_loads_in_band(std::size_t band, std::span<Vec2> f) const {
  for (std::size_t l = 0; l < loads_.size(); ++l) {
    const std::vector<NodeId>& nodes = load_nodes_[l];
    const NodalLoad& load = loads_[l];
    for (std::size_t k = load_band_begin_[l][band]; k < load_band_begin_[l][band + 1]; ++k)
      f[nodes[k]] += load.on(k, load_force_[l]);
  }
}

void Boundary::measure_band_reactions(std::size_t band, std::span<const Vec2> f) {
  for (std::size_t w = 0; w < walls_.size(); ++w)
    band_reactions_[band * stride() + w] = wall_reaction(wall_nodes_in_band(w, band), f);
}

void Boundary::measure_reactions(std::span<const Vec2> f, NodeId begin, NodeId end, StepDomain& domain) {
  reaction_terms_.clear();
  if (domain.holds_window()) {
    measure_window_reactions(f, begin, end, domain);
    return;
  }
  // Each wall particle's force from its process, the others' zero: summed
  // over the processes, every term is whole, and each band's reaction is
  // summed from them in the serial order.
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (const NodeId n : wall_nodes_[w]) {
      const bool mine = n >= begin && n < end;
      reaction_terms_.push_back(mine ? f[n].x : 0.0);
      reaction_terms_.push_back(mine ? f[n].y : 0.0);
    }
  }
  domain.sum_owned_terms(reaction_terms_);
  const double* term = reaction_terms_.data();
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    for (std::size_t b = 0; b + 1 < band_node_begin_.size(); ++b) {
      Vec2 r;
      for (std::size_t k = wall_band_begin_[w][b]; k < wall_band_begin_[w][b + 1]; ++k, term += 2)
        r += {term[0], term[1]};
      band_reactions_[b * stride() + w] = r;
    }
  }
}

void Boundary::measure_window_reactions(std::span<const Vec2> f, NodeId begin, NodeId end, StepDomain& domain) {
  // The processes own ascending ranges of particles and a wall's particles
  // are sorted: rank by rank, each one's own are the whole wall's in order.
  if (band_node_begin_.size() != 2)
    throw std::logic_error("a window's reactions are measured as one band's (the FEM's)");
  // This process's part: each wall's count of its own particles, then their forces, wall by wall.
  reaction_terms_.assign(walls_.size(), 0.0);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const auto first = std::lower_bound(wall_nodes_[w].begin(), wall_nodes_[w].end(), begin);
    const auto last = std::lower_bound(first, wall_nodes_[w].end(), end);
    reaction_terms_[w] = static_cast<double>(last - first);  // exact below 2^53
    for (auto n = first; n != last; ++n) reaction_terms_.insert(reaction_terms_.end(), {f[*n].x, f[*n].y});
  }
  domain.gather_all(reaction_terms_, gathered_terms_);
  std::fill(band_reactions_.begin(), band_reactions_.end(), Vec2{});
  // Wall by wall, each process's part in turn: the serial running sum.
  const double* part = gathered_terms_.data();
  const double* const gathered_end = part + gathered_terms_.size();
  while (part < gathered_end) {
    const double* term = part + walls_.size();
    for (std::size_t w = 0; w < walls_.size(); ++w)
      for (std::size_t k = 0; k < static_cast<std::size_t>(part[w]); ++k, term += 2)
        band_reactions_[w] += {term[0], term[1]};
    part = term;
  }
}

void Boundary::keep_own_band_reactions(std::size_t first_band, std::size_t end_band, StepDomain& domain) {
  for (std::size_t b = 0; b + 1 < band_node_begin_.size(); ++b) {
    if (b < first_band || b >= end_band)
      for (std::size_t w = 0; w < walls_.size(); ++w) band_reactions_[b * stride() + w] = {};
  }
  domain.sum_owned_terms(std::span<double>(&band_reactions_.data()->x, 2 * band_reactions_.size()));
}

void Boundary::sum_reactions() {
  const std::size_t bands = band_node_begin_.size() - 1;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    Vec2 r;
    for (std::size_t b = 0; b < bands; ++b) r += band_reactions_[b * stride() + w];
    reactions_[w] = r;
  }
}

std::size_t Boundary::load_term(std::size_t l, std::size_t k) const {
  const NodalLoad& load = loads_[l];
  return load_term_begin_[l] + (load.whole_place.empty() ? k : load.whole_place[k]);
}

double Boundary::load_work() const {
  double w = 0.0;
  for (const double t : load_work_terms_) w += t;
  return w;
}

double Boundary::wall_work(double t_before, double t) const {
  double w = 0.0;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const RigidWall& wall = walls_[k];
    const Vec2 r = 0.5 * (reactions_before_[k] + reactions_[k]);
    if (wall.ux) w -= r.x * (wall.ux->value(t) - wall.ux->value(t_before));
    if (wall.uy) w -= r.y * (wall.uy->value(t) - wall.uy->value(t_before));
  }
  return w;
}

}  // namespace latdem
