#include "latdem_io/output/snapshot_writer.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "latdem/dem/spring_forces.hpp"
#include "latdem/dem/step_domain.hpp"
#include "latdem/dem/triangle_stress.hpp"
#include "latdem_io/output/output_files.hpp"

namespace latdem::io {

namespace fs = std::filesystem;

namespace {

/// The cells among `cells` whose lowest particle is in [begin, end), with
/// the points they need: [begin, end) first, then their other ends.
template <class NodeOf>
void cut_piece(NodeId begin, NodeId end, std::size_t cells, std::size_t nodes_per_cell, NodeOf node_of,
               std::vector<NodeId>& points, std::vector<std::size_t>& owned, std::vector<NodeId>& connectivity) {
  std::vector<NodeId> others;
  for (std::size_t c = 0; c < cells; ++c) {
    NodeId lowest = node_of(c, 0);
    for (std::size_t k = 1; k < nodes_per_cell; ++k) lowest = std::min(lowest, node_of(c, k));
    if (lowest < begin || lowest >= end) continue;
    owned.push_back(c);
    for (std::size_t k = 0; k < nodes_per_cell; ++k)
      if (node_of(c, k) >= end) others.push_back(node_of(c, k));
  }
  std::sort(others.begin(), others.end());
  others.erase(std::unique(others.begin(), others.end()), others.end());
  points.clear();
  for (NodeId n = begin; n < end; ++n) points.push_back(n);
  points.insert(points.end(), others.begin(), others.end());
  const auto own = static_cast<NodeId>(end - begin);
  for (const std::size_t c : owned) {
    for (std::size_t k = 0; k < nodes_per_cell; ++k) {
      const NodeId n = node_of(c, k);
      connectivity.push_back(
          n < end ? static_cast<NodeId>(n - begin)
                  : static_cast<NodeId>(own + (std::lower_bound(others.begin(), others.end(), n) - others.begin())));
    }
  }
}

}  // namespace

SnapshotWriter::SnapshotWriter(const fs::path& dir, const Simulation& sim, const std::vector<NodeId>& triangle_nodes,
                               const Material& material, StepDomain* domain)
    : dir_(dir),
      domain_(domain),
      particles_(dir / output_files::particles_series),
      springs_(dir / output_files::springs_series),
      triangles_(dir / output_files::triangles_series),
      has_triangles_(!triangle_nodes.empty()),
      material_(material) {
  fs::create_directories(dir / output_files::snapshots);
  const LatticeModel& m = sim.model();
  const SpringArrays& s = m.springs;
  own_end_ = static_cast<NodeId>(m.node_count());
  if (domain_ == nullptr) {
    triangle_nodes_ = triangle_nodes;
  } else {
    std::tie(own_begin_, own_end_) = domain_->owned_nodes(domain_->rank());
    own_begin_ -= domain_->node_offset();  // in this rank's ids: its window's, where it holds one
    own_end_ -= domain_->node_offset();
    cut_piece(
        own_begin_, own_end_, s.size(), 2,
        [&](std::size_t e, std::size_t k) { return k == 0 ? s.node_i[e] : s.node_j[e]; }, spring_piece_.points,
        spring_piece_.cells, spring_piece_.connectivity);
    cut_piece(
        own_begin_, own_end_, triangle_nodes.size() / 3, 3,
        [&](std::size_t t, std::size_t k) { return triangle_nodes[3 * t + k]; }, triangle_piece_.points,
        triangle_piece_.cells, triangle_piece_.connectivity);
    for (std::size_t k = 0; k < spring_piece_.cells.size(); ++k) {
      spring_line_i_.push_back(spring_piece_.connectivity[2 * k]);
      spring_line_j_.push_back(spring_piece_.connectivity[2 * k + 1]);
    }
    for (const std::size_t t : triangle_piece_.cells)
      for (std::size_t k = 0; k < 3; ++k) triangle_nodes_.push_back(triangle_nodes[3 * t + k]);
  }
  const std::size_t spring_cells = domain_ == nullptr ? s.size() : spring_piece_.cells.size();
  position_.resize(own_end_ - own_begin_);
  spring_force_.resize(spring_cells);
  elongation_.resize(spring_cells);
  broken_.assign(spring_cells, 0);
  if (sim.has_rupture()) {
    springs_at_.assign(position_.size(), 0.0);
    const auto owned = [&](NodeId n) { return n >= own_begin_ && n < own_end_; };
    for (std::size_t e = 0; e < s.size(); ++e) {
      if (!owned(s.node_i[e]) && !owned(s.node_j[e])) continue;
      damage_springs_.push_back(static_cast<SpringId>(e));
      for (const NodeId n : {s.node_i[e], s.node_j[e]})
        if (owned(n)) springs_at_[n - own_begin_] += 1.0;
    }
    damage_.resize(position_.size());
    if (!s.critical_elongation.empty()) spring_damage_.resize(spring_cells);
  }
}

std::string SnapshotWriter::file_name(const std::string& kind, const std::string& stem) const {
  return fmt::format("{}/{}_{}.{}", output_files::snapshots, kind, stem, domain_ == nullptr ? "vtu" : "pvtu");
}

void SnapshotWriter::restore(const std::vector<double>& times, bool has_springs) {
  for (const double t : times) {
    const std::string stem = fmt::format("{:06d}", count_++);
    times_.push_back(t);
    if (domain_ != nullptr && domain_->rank() != 0) continue;  // rank 0 keeps the PVDs
    // Written in pieces or whole, as the run was then (a run may resume on another number of ranks).
    const auto written = [&](const std::string& kind) {
      const std::string pieces = fmt::format("{}/{}_{}.pvtu", output_files::snapshots, kind, stem);
      return fs::exists(dir_ / pieces) ? pieces : fmt::format("{}/{}_{}.vtu", output_files::snapshots, kind, stem);
    };
    particles_.add(t, written("particles"));
    if (has_springs) springs_.add(t, written("springs"));
    if (has_triangles_) triangles_.add(t, written("triangles"));
  }
}

std::span<const Vec2> SnapshotWriter::at_points(const Piece& piece, std::span<const Vec2> values,
                                                std::vector<Vec2>& buffer) const {
  if (domain_ == nullptr) return values;
  buffer.resize(piece.points.size());
  for (std::size_t k = 0; k < piece.points.size(); ++k) buffer[k] = values[piece.points[k]];
  return buffer;
}

std::span<const Vec2> SnapshotWriter::positions_at(const Piece& piece, const Simulation& sim,
                                                   std::vector<Vec2>& buffer) const {
  if (domain_ == nullptr) return position_;
  buffer.resize(piece.points.size());
  for (std::size_t k = 0; k < piece.points.size(); ++k) {
    const NodeId n = piece.points[k];
    buffer[k] = sim.model().reference_position[n] + sim.displacement()[n];
  }
  return buffer;
}

void SnapshotWriter::write_file(const std::string& kind, const std::string& stem, const VtuPieces& pieces) {
  // A run resumed on another number of ranks replaces the snapshot its
  // first part wrote after the checkpoint, whole or in pieces.
  std::error_code ignored;
  if (domain_ == nullptr) {
    fs::remove(dir_ / fmt::format("{}/{}_{}.pvtu", output_files::snapshots, kind, stem), ignored);
    write_vtu(dir_ / file_name(kind, stem), pieces);
    return;
  }
  if (domain_->rank() == 0)
    fs::remove(dir_ / fmt::format("{}/{}_{}.vtu", output_files::snapshots, kind, stem), ignored);
  const auto piece_of = [&](int r) { return fmt::format("{}_{}_p{}.vtu", kind, stem, r); };
  write_vtu(dir_ / output_files::snapshots / piece_of(domain_->rank()), pieces);
  if (domain_->rank() != 0) return;
  std::vector<std::string> sources;
  for (int r = 0; r < domain_->ranks(); ++r) sources.push_back(piece_of(r));
  write_pvtu(dir_ / file_name(kind, stem), pieces, sources);
}

void SnapshotWriter::write(const Simulation& sim) {
  times_.push_back(sim.time());
  written_.clear();
  const LatticeModel& m = sim.model();
  const auto u = sim.displacement();
  for (NodeId n = own_begin_; n < own_end_; ++n) position_[n - own_begin_] = m.reference_position[n] + u[n];
  const SpringArrays& s = m.springs;
  const auto broken = sim.broken();
  const bool whole = domain_ == nullptr;
  for (std::size_t k = 0; k < spring_force_.size(); ++k) {
    const std::size_t e = whole ? k : spring_piece_.cells[k];
    const bool is_broken = !broken.empty() && broken[e] != 0;
    broken_[k] = is_broken ? 1 : 0;
    // Axial force, positive in tension; a softening spring's in tension is (1 - D) of the intact one's.
    const Vec2 f = spring_force_on_i(s, m.kinematics, u, e, is_broken);
    const Vec2 current = s.rest_length[e] * s.rest_direction[e] + u[s.node_j[e]] - u[s.node_i[e]];
    spring_force_[k] = dot(f, (1.0 / norm(current)) * current);
    elongation_[k] = m.kinematics == Kinematics::small ? dot(s.rest_direction[e], u[s.node_j[e]] - u[s.node_i[e]])
                                                       : norm(current) - s.rest_length[e];
    if (!spring_damage_.empty()) {
      spring_damage_[k] = sim.spring_damage(static_cast<SpringId>(e));
      if (!is_broken && elongation_[k] > 0.0) spring_force_[k] *= 1.0 - spring_damage_[k];
    }
  }
  const std::string stem = fmt::format("{:06d}", count_++);
  const std::size_t own = own_end_ - own_begin_;
  VtuPieces particles;
  particles.points = position_;
  particles.point_vectors = {{"displacement", u.subspan(own_begin_, own)},
                             {"velocity", sim.velocity().subspan(own_begin_, own)}};
  particles.point_scalars = {{"mass", std::span<const double>(m.mass).subspan(own_begin_, own)}};
  if (!damage_.empty()) {
    // The mean damage of a particle's springs, 0 to 1: the fraction that
    // are broken, softening springs counting with their D.
    std::fill(damage_.begin(), damage_.end(), 0.0);
    for (const SpringId e : damage_springs_) {
      const double d = spring_damage_.empty() ? (!broken.empty() && broken[e] != 0 ? 1.0 : 0.0) : sim.spring_damage(e);
      for (const NodeId n : {s.node_i[e], s.node_j[e]})
        if (n >= own_begin_ && n < own_end_) damage_[n - own_begin_] += d;
    }
    for (std::size_t n = 0; n < damage_.size(); ++n)
      damage_[n] = springs_at_[n] > 0.0 ? damage_[n] / springs_at_[n] : 0.0;
    particles.point_scalars.push_back({"damage", damage_});
  }
  write_file("particles", stem, particles);
  written_.emplace_back(&particles_, file_name("particles", stem));
  if (has_triangles_) write_triangles(sim, stem);
  if (s.size() > 0) {  // the FEM has elements, not springs
    VtuPieces springs;
    springs.points = positions_at(spring_piece_, sim, spring_position_);
    springs.line_i = whole ? std::span<const NodeId>(s.node_i) : std::span<const NodeId>(spring_line_i_);
    springs.line_j = whole ? std::span<const NodeId>(s.node_j) : std::span<const NodeId>(spring_line_j_);
    springs.point_vectors = {{"displacement", at_points(spring_piece_, u, spring_u_)}};
    springs.cell_scalars = {{"force", spring_force_}, {"elongation", elongation_}};
    if (!spring_damage_.empty()) springs.cell_scalars.push_back({"damage", spring_damage_});
    springs.cell_ints = {{"broken", broken_}};
    write_file("springs", stem, springs);
    written_.emplace_back(&springs_, file_name("springs", stem));
  }
  // The PVDs list a snapshot once every rank's pieces of it are written.
  if (domain_ != nullptr) domain_->barrier();
  if (whole || domain_->rank() == 0)
    for (auto& [pvd, file] : written_) pvd->add(sim.time(), file);
}

void SnapshotWriter::write_triangles(const Simulation& sim, const std::string& stem) {
  const auto u = sim.displacement();
  const auto stress = triangle_stresses(sim.model().reference_position, triangle_nodes_, u, material_);
  const std::size_t n = stress.size();
  for (auto* field : {&stress_xx_, &stress_yy_, &stress_xy_, &max_principal_, &von_mises_}) field->resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    stress_xx_[t] = stress[t].xx;
    stress_yy_[t] = stress[t].yy;
    stress_xy_[t] = stress[t].xy;
    max_principal_[t] = stress[t].max_principal();
    von_mises_[t] = stress[t].von_mises();
  }
  const bool whole = domain_ == nullptr;
  VtuPieces triangles;
  triangles.points = positions_at(triangle_piece_, sim, triangle_position_);
  triangles.triangles = whole ? std::span<const NodeId>(triangle_nodes_) : triangle_piece_.connectivity;
  triangles.point_vectors = {{"displacement", at_points(triangle_piece_, u, triangle_u_)}};
  triangles.cell_scalars = {{"stress_xx", stress_xx_},
                            {"stress_yy", stress_yy_},
                            {"stress_xy", stress_xy_},
                            {"max_principal_stress", max_principal_},
                            {"von_mises_stress", von_mises_}};
  write_file("triangles", stem, triangles);
  written_.emplace_back(&triangles_, file_name("triangles", stem));
}

}  // namespace latdem::io
