#pragma once
// The run's ParaView snapshots: particles, springs and lattice triangles as
// VTU files, each listed by time in its PVD collection. Over MPI ranks every
// rank writes the piece of what it owns (step_domain.hpp: its particles, and
// the springs and triangles of its lowest particles, with the points of
// their other ends beside), and rank 0 a .pvtu over the pieces, which the
// PVD lists: ParaView opens the pieces as one data set, and no rank ever
// holds the whole lattice's output.
#include <filesystem>
#include <string>
#include <vector>

#include "latdem/dem/simulation.hpp"
#include "latdem/material/material.hpp"
#include "latdem_io/output/vtu_writer.hpp"

namespace latdem {
class StepDomain;
}

namespace latdem::io {

class SnapshotWriter {
 public:
  /// `triangle_nodes` and `material`: the triangles.pvd view, each lattice
  /// triangle coloured by its stress (triangle_stress.hpp). `domain`: this
  /// rank's part in a run over MPI ranks (every rank then calls write() at
  /// the same steps); null: one process, writing whole .vtu files.
  SnapshotWriter(const std::filesystem::path& dir, const Simulation& sim, const std::vector<NodeId>& triangle_nodes,
                 const Material& material, StepDomain* domain);

  /// After a resume: the snapshots already written, listed again.
  void restore(const std::vector<double>& times, bool has_springs);
  [[nodiscard]] const std::vector<double>& times() const { return times_; }

  void write(const Simulation& sim);

 private:
  /// The cells of one file and the points they need, numbered in the file:
  /// the owned particles first, then the other ends, ascending.
  struct Piece {
    std::vector<NodeId> points;        ///< the particle of each point (empty: every particle, in order)
    std::vector<std::size_t> cells;    ///< the spring or triangle of each cell (empty: every one, in order)
    std::vector<NodeId> connectivity;  ///< points of each cell (lines: i then j), numbered in the file
  };
  [[nodiscard]] std::string file_name(const std::string& kind, const std::string& stem) const;
  /// Writes this rank's piece of one kind and, on rank 0, what the PVD lists.
  void write_file(const std::string& kind, const std::string& stem, const VtuPieces& pieces);
  void write_triangles(const Simulation& sim, const std::string& stem);
  /// The current positions of a piece's points (the owned particles' for the particles file).
  [[nodiscard]] std::span<const Vec2> positions_at(const Piece& piece, const Simulation& sim,
                                                   std::vector<Vec2>& buffer) const;
  [[nodiscard]] std::span<const Vec2> at_points(const Piece& piece, std::span<const Vec2> values,
                                                std::vector<Vec2>& buffer) const;

  std::filesystem::path dir_;
  StepDomain* domain_;
  NodeId own_begin_ = 0, own_end_ = 0;  ///< this rank's particles
  PvdCollection particles_, springs_, triangles_;
  Piece spring_piece_, triangle_piece_;
  std::vector<NodeId> spring_line_i_, spring_line_j_;  ///< spring_piece_'s connectivity, the ends apart
  bool has_triangles_;
  std::vector<NodeId> triangle_nodes_;  ///< the triangles of triangle_piece_, 3 particles each
  Material material_;
  std::vector<double> stress_xx_, stress_yy_, stress_xy_, max_principal_, von_mises_;
  std::vector<Vec2> position_, spring_position_, spring_u_, triangle_position_, triangle_u_;
  std::vector<double> spring_force_, elongation_;
  std::vector<std::int32_t> broken_;
  /// The springs with an end among this rank's particles, for their damage.
  std::vector<SpringId> damage_springs_;
  std::vector<double> springs_at_, damage_;  ///< per owned particle, with rupture only
  std::vector<double> spring_damage_;        ///< per spring cell, with softening only
  std::vector<double> times_;
  std::vector<std::pair<PvdCollection*, std::string>> written_;  ///< this snapshot's files, for the PVDs
  int count_ = 0;
};

}  // namespace latdem::io
