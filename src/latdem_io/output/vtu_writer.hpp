#pragma once
// ParaView output: VTK XML UnstructuredGrid (.vtu) files and a .pvd time
// collection. Binary "appended" raw encoding keeps files compact and exact
// (no base64, no text rounding), and needs no VTK library to write.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "latdem/core/vec2.hpp"
#include "latdem/lattice/hex_lattice.hpp"

namespace latdem::io {

struct VtuScalarField {
  std::string name;
  std::span<const double> values;
};

/// Written as 3 components with z = 0, which ParaView's glyph and warp filters expect.
struct VtuVectorField {
  std::string name;
  std::span<const latdem::Vec2> values;
};

struct VtuIntField {
  std::string name;
  std::span<const std::int32_t> values;
};

struct VtuPieces {
  std::span<const latdem::Vec2> points;  ///< current positions (m), z = 0
  /// Cells: if line_i/line_j are empty, one VTK_VERTEX (type 1) per point;
  /// otherwise one VTK_LINE (type 3) per (line_i[k], line_j[k]).
  std::span<const latdem::NodeId> line_i;
  std::span<const latdem::NodeId> line_j;
  /// Or, when not empty (and no lines), one VTK_TRIANGLE (type 5) per three entries.
  std::span<const latdem::NodeId> triangles;
  std::vector<VtuVectorField> point_vectors;  ///< one value per point
  std::vector<VtuScalarField> point_scalars;  ///< one value per point
  std::vector<VtuScalarField> cell_scalars;   ///< one value per cell
  std::vector<VtuIntField> cell_ints;         ///< one value per cell
};

/// Number of cells write_vtu writes for these pieces.
[[nodiscard]] std::size_t vtu_cell_count(const VtuPieces& pieces);

/// Writes one .vtu: appended raw encoding, header_type="UInt64", LittleEndian,
/// Float64 points and real fields, Int32 int fields, Int64 connectivity and
/// offsets, UInt8 types. Writes path + ".tmp" then renames it over path, so a
/// reader never sees half a file.
/// Throws std::invalid_argument if a field's size does not match the points
/// or cells, line_i/line_j differ in size, a line index is out of range or a
/// field name is empty; std::runtime_error (naming the path) on I/O failure.
void write_vtu(const std::filesystem::path& path, const VtuPieces& pieces);

/// Writes a .pvtu: a parallel VTU over `piece_files` (paths relative to the
/// .pvtu's folder), each a .vtu with the fields of `layout` (only their names
/// and kinds are read), so ParaView opens the pieces of a run over MPI ranks
/// as one data set. Atomic as write_vtu.
void write_pvtu(const std::filesystem::path& path, const VtuPieces& layout, std::span<const std::string> piece_files);

/// A .pvd collection of time steps. Each add() rewrites the whole file
/// (tmp + rename), so the .pvd is valid after every call, even if the run
/// is killed later. The constructor does not touch the disk.
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path pvd_path);

  /// Appends a DataSet (time, file relative to the .pvd's folder, part) and
  /// rewrites the .pvd. Throws std::runtime_error on I/O failure; the entry
  /// is kept in memory then, so a later successful add() still lists it.
  void add(double time, const std::string& relative_file, int part = 0);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  struct Entry {
    double time;
    std::string file;
    int part;
  };
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace latdem::io
