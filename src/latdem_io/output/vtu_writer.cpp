#include "latdem_io/output/vtu_writer.hpp"

#include "latdem_io/output/atomic_file.hpp"

#include <fmt/format.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>

namespace latdem::io {
namespace {

/// Buffered little-endian binary output. Bytes are assembled by shifts, not
/// memcpy, so the file is LittleEndian whatever the host's byte order.
class LeSink {
 public:
  explicit LeSink(std::ostream& out) : out_(out) { buffer_.reserve(kChunk); }
  LeSink(const LeSink&) = delete;
  LeSink& operator=(const LeSink&) = delete;

  void u8(std::uint8_t v) {
    buffer_.push_back(static_cast<char>(v));
    if (buffer_.size() >= kChunk) flush();
  }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) u8(static_cast<std::uint8_t>((v >> (8 * k)) & 0xffU));
  }
  void u64(std::uint64_t v) {
    for (int k = 0; k < 8; ++k) u8(static_cast<std::uint8_t>((v >> (8 * k)) & 0xffU));
  }
  void i32(std::int32_t v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }

  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 16;
  std::ostream& out_;
  std::vector<char> buffer_;
};

/// One DataArray in the appended block: its XML attributes and how to
/// write its raw bytes (the UInt64 byte-count header is added by the caller).
struct ArraySpec {
  std::string name;  ///< empty for the Points array, which VTK leaves unnamed
  const char* type;
  int components;
  std::uint64_t bytes;
  std::function<void(LeSink&)> write;
  std::uint64_t offset = 0;
};

std::string xml_escape(std::string_view s) {
  std::string r;
  r.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      case '\'':
        r += "&apos;";
        break;
      default:
        r += c;
    }
  }
  return r;
}

void check_name(const std::string& name, const char* what) {
  if (name.empty()) throw std::invalid_argument(fmt::format("write_vtu: {} with an empty name", what));
}

void check_size(const std::string& name, std::size_t got, std::size_t want, const char* per) {
  if (got != want) {
    throw std::invalid_argument(
        fmt::format("write_vtu: field '{}' has {} values, expected {} (one per {})", name, got, want, per));
  }
}

ArraySpec vector_array(std::string name, std::span<const Vec2> v) {
  return {std::move(name), "Float64", 3, 24 * std::uint64_t{v.size()}, [v](LeSink& s) {
            for (const Vec2& p : v) {
              s.f64(p.x);
              s.f64(p.y);
              s.f64(0.0);
            }
          }};
}

ArraySpec scalar_array(std::string name, std::span<const double> v) {
  return {std::move(name), "Float64", 1, 8 * std::uint64_t{v.size()}, [v](LeSink& s) {
            for (double x : v) s.f64(x);
          }};
}

ArraySpec int_array(std::string name, std::span<const std::int32_t> v) {
  return {std::move(name), "Int32", 1, 4 * std::uint64_t{v.size()}, [v](LeSink& s) {
            for (std::int32_t x : v) s.i32(x);
          }};
}

void append_data_array_xml(std::string& xml, const ArraySpec& a) {
  xml += fmt::format("        <DataArray type=\"{}\"", a.type);
  if (!a.name.empty()) xml += fmt::format(" Name=\"{}\"", xml_escape(a.name));
  if (a.components != 1) xml += fmt::format(" NumberOfComponents=\"{}\"", a.components);
  xml += fmt::format(" format=\"appended\" offset=\"{}\"/>\n", a.offset);
}

}  // namespace

std::size_t vtu_cell_count(const VtuPieces& pieces) {
  if (!pieces.line_i.empty() || !pieces.line_j.empty()) return pieces.line_i.size();
  return pieces.triangles.empty() ? pieces.points.size() : pieces.triangles.size() / 3;
}

void write_vtu(const std::filesystem::path& path, const VtuPieces& pieces) {
  const std::size_t n_points = pieces.points.size();
  if (pieces.line_i.size() != pieces.line_j.size()) {
    throw std::invalid_argument(
        fmt::format("write_vtu: line_i has {} entries but line_j has {}", pieces.line_i.size(), pieces.line_j.size()));
  }
  const bool lines = !pieces.line_i.empty();
  const bool triangles = !lines && !pieces.triangles.empty();
  if (triangles) {
    if (pieces.triangles.size() % 3 != 0)
      throw std::invalid_argument(
          fmt::format("write_vtu: {} triangle entries, not 3 per triangle", pieces.triangles.size()));
    for (const latdem::NodeId v : pieces.triangles) {
      if (v >= n_points)
        throw std::invalid_argument(
            fmt::format("write_vtu: a triangle refers to point {}, past the {} points", v, n_points));
    }
  }
  const std::size_t n_cells = vtu_cell_count(pieces);
  if (lines) {
    for (std::size_t k = 0; k < n_cells; ++k) {
      if (pieces.line_i[k] >= n_points || pieces.line_j[k] >= n_points) {
        throw std::invalid_argument(fmt::format("write_vtu: line {} ({}, {}) refers past the {} points", k,
                                                pieces.line_i[k], pieces.line_j[k], n_points));
      }
    }
  }

  std::vector<ArraySpec> point_data;
  std::vector<ArraySpec> cell_data;
  for (const auto& f : pieces.point_vectors) {
    check_name(f.name, "point vector");
    check_size(f.name, f.values.size(), n_points, "point");
    point_data.push_back(vector_array(f.name, f.values));
  }
  for (const auto& f : pieces.point_scalars) {
    check_name(f.name, "point scalar");
    check_size(f.name, f.values.size(), n_points, "point");
    point_data.push_back(scalar_array(f.name, f.values));
  }
  for (const auto& f : pieces.cell_scalars) {
    check_name(f.name, "cell scalar");
    check_size(f.name, f.values.size(), n_cells, "cell");
    cell_data.push_back(scalar_array(f.name, f.values));
  }
  for (const auto& f : pieces.cell_ints) {
    check_name(f.name, "cell int");
    check_size(f.name, f.values.size(), n_cells, "cell");
    cell_data.push_back(int_array(f.name, f.values));
  }

  ArraySpec points = vector_array("", pieces.points);
  const std::size_t nodes_per_cell = lines ? 2 : triangles ? 3 : 1;
  const auto li = pieces.line_i;
  const auto lj = pieces.line_j;
  const auto tri = pieces.triangles;
  std::vector<ArraySpec> cells;
  cells.push_back({"connectivity", "Int64", 1, 8 * std::uint64_t{n_cells * nodes_per_cell}, [=](LeSink& s) {
                     for (std::size_t k = 0; k < n_cells; ++k) {
                       if (lines) {
                         s.i64(std::int64_t{li[k]});
                         s.i64(std::int64_t{lj[k]});
                       } else if (triangles) {
                         for (std::size_t c = 0; c < 3; ++c) s.i64(std::int64_t{tri[3 * k + c]});
                       } else {
                         s.i64(static_cast<std::int64_t>(k));
                       }
                     }
                   }});
  cells.push_back({"offsets", "Int64", 1, 8 * std::uint64_t{n_cells}, [=](LeSink& s) {
                     for (std::size_t k = 1; k <= n_cells; ++k) s.i64(static_cast<std::int64_t>(k * nodes_per_cell));
                   }});
  const std::uint8_t cell_type = lines ? 3 : triangles ? 5 : 1;  // VTK_LINE, VTK_TRIANGLE, VTK_VERTEX
  cells.push_back({"types", "UInt8", 1, std::uint64_t{n_cells}, [=](LeSink& s) {
                     for (std::size_t k = 0; k < n_cells; ++k) s.u8(cell_type);
                   }});

  // Appended blocks go in XML order; each offset counts from just after '_'.
  std::vector<ArraySpec*> order;
  for (auto& a : point_data) order.push_back(&a);
  for (auto& a : cell_data) order.push_back(&a);
  order.push_back(&points);
  for (auto& a : cells) order.push_back(&a);
  std::uint64_t offset = 0;
  for (ArraySpec* a : order) {
    a->offset = offset;
    offset += 8 + a->bytes;
  }

  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "  <UnstructuredGrid>\n";
  xml += fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n_points, n_cells);
  xml += "      <PointData>\n";
  for (const auto& a : point_data) append_data_array_xml(xml, a);
  xml += "      </PointData>\n";
  xml += "      <CellData>\n";
  for (const auto& a : cell_data) append_data_array_xml(xml, a);
  xml += "      </CellData>\n";
  xml += "      <Points>\n";
  append_data_array_xml(xml, points);
  xml += "      </Points>\n";
  xml += "      <Cells>\n";
  for (const auto& a : cells) append_data_array_xml(xml, a);
  xml += "      </Cells>\n";
  xml += "    </Piece>\n";
  xml += "  </UnstructuredGrid>\n";
  xml += "  <AppendedData encoding=\"raw\">\n   _";

  write_file_atomically(path, [&](std::ostream& out) {
    out.write(xml.data(), static_cast<std::streamsize>(xml.size()));
    LeSink sink(out);
    for (const ArraySpec* a : order) {
      sink.u64(a->bytes);
      a->write(sink);
    }
    sink.flush();
    static constexpr std::string_view tail = "\n  </AppendedData>\n</VTKFile>\n";
    out.write(tail.data(), static_cast<std::streamsize>(tail.size()));
  });
}

void write_pvtu(const std::filesystem::path& path, const VtuPieces& layout, std::span<const std::string> piece_files) {
  const auto declare = [](std::string& xml, const char* type, const std::string& name, int components) {
    xml += fmt::format("      <PDataArray type=\"{}\"", type);
    if (!name.empty()) xml += fmt::format(" Name=\"{}\"", xml_escape(name));
    if (components != 1) xml += fmt::format(" NumberOfComponents=\"{}\"", components);
    xml += "/>\n";
  };
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
  xml += "  <PUnstructuredGrid GhostLevel=\"0\">\n";
  xml += "    <PPointData>\n";
  for (const auto& f : layout.point_vectors) declare(xml, "Float64", f.name, 3);
  for (const auto& f : layout.point_scalars) declare(xml, "Float64", f.name, 1);
  xml += "    </PPointData>\n";
  xml += "    <PCellData>\n";
  for (const auto& f : layout.cell_scalars) declare(xml, "Float64", f.name, 1);
  for (const auto& f : layout.cell_ints) declare(xml, "Int32", f.name, 1);
  xml += "    </PCellData>\n";
  xml += "    <PPoints>\n";
  declare(xml, "Float64", "", 3);
  xml += "    </PPoints>\n";
  for (const std::string& piece : piece_files) xml += fmt::format("    <Piece Source=\"{}\"/>\n", xml_escape(piece));
  xml += "  </PUnstructuredGrid>\n";
  xml += "</VTKFile>\n";
  write_file_atomically(path, xml);
}

PvdCollection::PvdCollection(std::filesystem::path pvd_path) : path_(std::move(pvd_path)) {}

void PvdCollection::add(double time, const std::string& relative_file, int part) {
  entries_.push_back({time, relative_file, part});
  std::string xml;
  xml += "<?xml version=\"1.0\"?>\n";
  xml += "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  xml += "  <Collection>\n";
  for (const Entry& e : entries_) {
    xml += fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", e.time, e.part,
                       xml_escape(e.file));
  }
  xml += "  </Collection>\n";
  xml += "</VTKFile>\n";
  write_file_atomically(path_, xml);
}

}  // namespace latdem::io
