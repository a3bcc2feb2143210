// write_vtu / PvdCollection: files are read back with a minimal parser of
// the appended raw layout (no VTK available here) and must round-trip bit
// for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "latdem_io/output/vtu_writer.hpp"

namespace fs = std::filesystem;
using latdem::NodeId;
using latdem::Vec2;
using namespace latdem::io;

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("test: cannot open " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::map<std::string, std::string> attributes(const std::string& tag_body) {
  std::map<std::string, std::string> r;
  static const std::regex attr(R"re((\w+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(tag_body.begin(), tag_body.end(), attr); it != std::sregex_iterator(); ++it) {
    r[(*it)[1].str()] = (*it)[2].str();
  }
  return r;
}

struct ArrayInfo {
  std::string type;
  int components = 1;
  std::uint64_t offset = 0;
};

/// What the parser recovered from one .vtu.
struct ParsedVtu {
  std::map<std::string, std::string> vtkfile;  // <VTKFile ...> attributes
  std::size_t points = 0;
  std::size_t cells = 0;
  // Keyed "Section/Name"; the unnamed Points array is "Points/".
  std::map<std::string, ArrayInfo> arrays;
  std::string content;
  std::size_t data_start = 0;  // first byte after '_'

  std::uint64_t le(std::size_t at, int bytes) const {
    if (at + static_cast<std::size_t>(bytes) > content.size()) throw std::runtime_error("test: read past end");
    std::uint64_t v = 0;
    for (int k = 0; k < bytes; ++k) {
      v |= std::uint64_t{static_cast<unsigned char>(content[at + static_cast<std::size_t>(k)])} << (8 * k);
    }
    return v;
  }

  /// Raw little-endian words of one array, after checking its UInt64 byte count.
  std::vector<std::uint64_t> words(const std::string& key, const std::string& type, int word_bytes,
                                   std::size_t expected_count) {
    const auto it = arrays.find(key);
    if (it == arrays.end()) throw std::runtime_error("test: no array " + key);
    EXPECT_EQ(it->second.type, type) << key;
    const std::size_t start = data_start + it->second.offset;
    const std::uint64_t nbytes = le(start, 8);
    EXPECT_EQ(nbytes, expected_count * static_cast<std::uint64_t>(word_bytes)) << key;
    std::vector<std::uint64_t> r;
    for (std::uint64_t b = 0; b < nbytes; b += static_cast<std::uint64_t>(word_bytes)) {
      r.push_back(le(start + 8 + b, word_bytes));
    }
    return r;
  }
  std::vector<double> f64(const std::string& key, std::size_t count) {
    std::vector<double> r;
    for (std::uint64_t w : words(key, "Float64", 8, count)) r.push_back(std::bit_cast<double>(w));
    return r;
  }
  std::vector<std::int64_t> i64(const std::string& key, std::size_t count) {
    std::vector<std::int64_t> r;
    for (std::uint64_t w : words(key, "Int64", 8, count)) r.push_back(std::bit_cast<std::int64_t>(w));
    return r;
  }
  std::vector<std::int32_t> i32(const std::string& key, std::size_t count) {
    std::vector<std::int32_t> r;
    for (std::uint64_t w : words(key, "Int32", 4, count)) {
      r.push_back(std::bit_cast<std::int32_t>(static_cast<std::uint32_t>(w)));
    }
    return r;
  }
  std::vector<std::uint8_t> u8(const std::string& key, std::size_t count) {
    std::vector<std::uint8_t> r;
    for (std::uint64_t w : words(key, "UInt8", 1, count)) r.push_back(static_cast<std::uint8_t>(w));
    return r;
  }
};

ParsedVtu parse_vtu(const fs::path& p) {
  ParsedVtu v;
  v.content = read_all(p);
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const std::size_t appended = v.content.find(marker);
  if (appended == std::string::npos) throw std::runtime_error("test: no AppendedData");
  const std::size_t underscore = v.content.find('_', appended + marker.size());
  if (underscore == std::string::npos) throw std::runtime_error("test: no '_'");
  v.data_start = underscore + 1;
  const std::string header = v.content.substr(0, appended);

  std::smatch m;
  static const std::regex vtkfile(R"re(<VTKFile([^>]*)>)re");
  if (std::regex_search(header, m, vtkfile)) v.vtkfile = attributes(m[1].str());
  static const std::regex piece(R"re(<Piece([^>]*)>)re");
  if (!std::regex_search(header, m, piece)) throw std::runtime_error("test: no Piece");
  const auto pa = attributes(m[1].str());
  v.points = std::stoull(pa.at("NumberOfPoints"));
  v.cells = std::stoull(pa.at("NumberOfCells"));

  // Track which section a DataArray sits in: Points' array has no Name.
  static const std::regex tag(R"re(<(PointData|CellData|Points|Cells)[ >]|<DataArray([^>]*)/>)re");
  std::string section;
  for (auto it = std::sregex_iterator(header.begin(), header.end(), tag); it != std::sregex_iterator(); ++it) {
    if ((*it)[1].matched) {
      section = (*it)[1].str();
      continue;
    }
    const auto a = attributes((*it)[2].str());
    EXPECT_EQ(a.at("format"), "appended");
    ArrayInfo info;
    info.type = a.at("type");
    if (a.count("NumberOfComponents")) info.components = std::stoi(a.at("NumberOfComponents"));
    info.offset = std::stoull(a.at("offset"));
    const std::string name = a.count("Name") ? a.at("Name") : "";
    v.arrays[section + "/" + name] = info;
  }
  return v;
}

/// A fresh, uniquely named folder per test, removed afterwards.
class VtuWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    dir_ = fs::temp_directory_path() / ("latdem_vtu_" + name + "_" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

// Awkward doubles: not exactly representable in decimal, tiny, subnormal, negative zero.
const std::vector<Vec2> kPoints = {{0.1, 1.0 / 3.0}, {-2.5e-300, 7.0}, {4.9e-324, -0.0}};

void expect_same_bits(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(got[k]), std::bit_cast<std::uint64_t>(want[k])) << "index " << k;
  }
}

std::vector<double> xyz(const std::vector<Vec2>& v) {
  std::vector<double> r;
  for (const Vec2& p : v) {
    r.push_back(p.x);
    r.push_back(p.y);
    r.push_back(0.0);
  }
  return r;
}

/// The appended blocks must tile the data exactly, from offset 0 with no gaps
/// or overlaps, and end right where the closing tags begin.
void expect_well_terminated(const ParsedVtu& v) {
  const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
  ASSERT_GE(v.content.size(), tail.size());
  EXPECT_EQ(v.content.substr(v.content.size() - tail.size()), tail);
  std::vector<std::uint64_t> offsets;
  for (const auto& [key, info] : v.arrays) offsets.push_back(info.offset);
  std::sort(offsets.begin(), offsets.end());
  std::uint64_t end = 0;
  for (std::uint64_t off : offsets) {
    EXPECT_EQ(off, end);
    end = off + 8 + v.le(v.data_start + off, 8);
  }
  EXPECT_EQ(v.data_start + end, v.content.size() - tail.size());
}

}  // namespace

TEST_F(VtuWriterTest, ParticleFileRoundTrips) {
  const std::vector<Vec2> velocity = {{1.0, -1.0}, {std::numeric_limits<double>::max(), 0.2}, {-0.3, 1e-17}};
  const std::vector<Vec2> force = {{3.0, 4.0}, {5.0, 6.0}, {std::numeric_limits<double>::infinity(), -7.0}};
  const std::vector<double> radius = {0.005, 0.1 + 0.2, std::numeric_limits<double>::denorm_min()};

  VtuPieces pieces;
  pieces.points = kPoints;
  pieces.point_vectors = {{"velocity", velocity}, {"force", force}};
  pieces.point_scalars = {{"radius", radius}};
  const fs::path file = dir_ / "particles_000000.vtu";
  write_vtu(file, pieces);

  EXPECT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir_ / "particles_000000.vtu.tmp"));
  ParsedVtu v = parse_vtu(file);
  EXPECT_EQ(v.vtkfile.at("type"), "UnstructuredGrid");
  EXPECT_EQ(v.vtkfile.at("byte_order"), "LittleEndian");
  EXPECT_EQ(v.vtkfile.at("header_type"), "UInt64");
  EXPECT_EQ(v.points, 3U);
  EXPECT_EQ(v.cells, 3U);

  EXPECT_EQ(v.arrays.at("Points/").components, 3);
  EXPECT_EQ(v.arrays.at("PointData/velocity").components, 3);
  EXPECT_EQ(v.arrays.at("PointData/force").components, 3);
  EXPECT_EQ(v.arrays.at("PointData/radius").components, 1);
  expect_same_bits(v.f64("Points/", 9), xyz(kPoints));
  expect_same_bits(v.f64("PointData/velocity", 9), xyz(velocity));
  expect_same_bits(v.f64("PointData/force", 9), xyz(force));
  expect_same_bits(v.f64("PointData/radius", 3), radius);

  EXPECT_EQ(v.i64("Cells/connectivity", 3), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(v.i64("Cells/offsets", 3), (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(v.u8("Cells/types", 3), (std::vector<std::uint8_t>{1, 1, 1}));  // VTK_VERTEX
  expect_well_terminated(v);
}

TEST_F(VtuWriterTest, LineFileRoundTrips) {
  const std::vector<NodeId> li = {0, 1};
  const std::vector<NodeId> lj = {1, 2};
  const std::vector<double> spring_force = {-1.0 / 7.0, 2.0e5};
  const std::vector<std::int32_t> broken = {0, std::numeric_limits<std::int32_t>::min()};

  VtuPieces pieces;
  pieces.points = kPoints;
  pieces.line_i = li;
  pieces.line_j = lj;
  pieces.cell_scalars = {{"spring_force", spring_force}};
  pieces.cell_ints = {{"broken", broken}};
  const fs::path file = dir_ / "springs.vtu";
  write_vtu(file, pieces);

  ParsedVtu v = parse_vtu(file);
  EXPECT_EQ(v.points, 3U);
  EXPECT_EQ(v.cells, 2U);
  expect_same_bits(v.f64("Points/", 9), xyz(kPoints));
  expect_same_bits(v.f64("CellData/spring_force", 2), spring_force);
  EXPECT_EQ(v.i32("CellData/broken", 2), broken);
  EXPECT_EQ(v.i64("Cells/connectivity", 4), (std::vector<std::int64_t>{0, 1, 1, 2}));
  EXPECT_EQ(v.i64("Cells/offsets", 2), (std::vector<std::int64_t>{2, 4}));
  EXPECT_EQ(v.u8("Cells/types", 2), (std::vector<std::uint8_t>{3, 3}));  // VTK_LINE
  expect_well_terminated(v);
}

TEST_F(VtuWriterTest, OverwritesAnExistingFile) {
  const fs::path file = dir_ / "again.vtu";
  VtuPieces pieces;
  pieces.points = kPoints;
  write_vtu(file, pieces);
  pieces.points = std::span<const Vec2>(kPoints).first(1);
  write_vtu(file, pieces);
  ParsedVtu v = parse_vtu(file);
  EXPECT_EQ(v.points, 1U);
  expect_same_bits(v.f64("Points/", 3), xyz({kPoints[0]}));
  expect_well_terminated(v);
}

TEST_F(VtuWriterTest, EmptyPiecesGiveAValidFile) {
  const fs::path file = dir_ / "empty.vtu";
  write_vtu(file, VtuPieces{});
  ParsedVtu v = parse_vtu(file);
  EXPECT_EQ(v.points, 0U);
  EXPECT_EQ(v.cells, 0U);
  EXPECT_TRUE(v.f64("Points/", 0).empty());
  EXPECT_TRUE(v.u8("Cells/types", 0).empty());
  expect_well_terminated(v);
}

TEST_F(VtuWriterTest, FieldNamesAreXmlEscaped) {
  const std::vector<double> s = {1.0, 2.0, 3.0};
  VtuPieces pieces;
  pieces.points = kPoints;
  pieces.point_scalars = {{"a<b & \"c\"", s}};
  const fs::path file = dir_ / "escaped.vtu";
  write_vtu(file, pieces);
  const std::string text = read_all(file);
  EXPECT_NE(text.find("Name=\"a&lt;b &amp; &quot;c&quot;\""), std::string::npos);
}

TEST_F(VtuWriterTest, MismatchedSizesThrowInvalidArgument) {
  const std::vector<double> two = {1.0, 2.0};
  const std::vector<double> three = {1.0, 2.0, 3.0};
  const std::vector<Vec2> two_vec = {{1.0, 2.0}, {3.0, 4.0}};
  const std::vector<std::int32_t> three_int = {1, 2, 3};
  const std::vector<NodeId> li = {0, 1};
  const std::vector<NodeId> lj = {1, 2};
  const std::vector<NodeId> lj_short = {1};
  const std::vector<NodeId> lj_bad = {1, 3};
  const fs::path file = dir_ / "bad.vtu";

  VtuPieces p1;
  p1.points = kPoints;
  p1.point_scalars = {{"s", two}};
  EXPECT_THROW(write_vtu(file, p1), std::invalid_argument);

  VtuPieces p2;
  p2.points = kPoints;
  p2.point_vectors = {{"v", two_vec}};
  EXPECT_THROW(write_vtu(file, p2), std::invalid_argument);

  VtuPieces p3;  // vertex cells: one per point, so 2 cell values are wrong
  p3.points = kPoints;
  p3.cell_scalars = {{"c", two}};
  EXPECT_THROW(write_vtu(file, p3), std::invalid_argument);

  VtuPieces p4;  // 2 lines, 3 cell ints
  p4.points = kPoints;
  p4.line_i = li;
  p4.line_j = lj;
  p4.cell_ints = {{"i", three_int}};
  EXPECT_THROW(write_vtu(file, p4), std::invalid_argument);

  VtuPieces p5;
  p5.points = kPoints;
  p5.line_i = li;
  p5.line_j = lj_short;
  EXPECT_THROW(write_vtu(file, p5), std::invalid_argument);

  VtuPieces p6;
  p6.points = kPoints;
  p6.line_i = li;
  p6.line_j = lj_bad;
  EXPECT_THROW(write_vtu(file, p6), std::invalid_argument);

  VtuPieces p7;
  p7.points = kPoints;
  p7.point_scalars = {{"", three}};  // right size, no name
  EXPECT_THROW(write_vtu(file, p7), std::invalid_argument);

  EXPECT_FALSE(fs::exists(file));
  EXPECT_FALSE(fs::exists(dir_ / "bad.vtu.tmp"));
}

TEST_F(VtuWriterTest, MissingDirectoryThrowsRuntimeErrorNamingThePathAndTheCause) {
  const fs::path file = dir_ / "no_such_dir" / "x.vtu";
  VtuPieces pieces;
  pieces.points = kPoints;
  try {
    write_vtu(file, pieces);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::strerror(ENOENT)), std::string::npos) << e.what();
  }

  PvdCollection pvd(dir_ / "no_such_dir" / "run.pvd");
  EXPECT_THROW(pvd.add(0.0, "x.vtu"), std::runtime_error);
}

TEST_F(VtuWriterTest, PvdListsFilesAndTimesInOrderAfterEveryAdd) {
  PvdCollection pvd(dir_ / "run.pvd");
  EXPECT_EQ(pvd.path(), dir_ / "run.pvd");
  const std::vector<double> times = {0.0, 0.1, 1.0 / 3.0, 2.5e-7};
  const std::vector<std::string> files = {"vtu/p_0.vtu", "vtu/p_1.vtu", "vtu/p_2.vtu", "vtu/s_2.vtu"};
  const std::vector<int> parts = {0, 0, 0, 1};

  static const std::regex dataset(R"re(<DataSet([^>]*)/>)re");
  for (std::size_t n = 0; n < times.size(); ++n) {
    pvd.add(times[n], files[n], parts[n]);
    EXPECT_FALSE(fs::exists(dir_ / "run.pvd.tmp"));
    const std::string text = read_all(pvd.path());

    // Well-formed: one Collection inside one VTKFile, closed in order at the end.
    const std::size_t open_file = text.find("<VTKFile type=\"Collection\"");
    const std::size_t open_coll = text.find("<Collection>");
    const std::size_t close_coll = text.find("</Collection>");
    const std::size_t close_file = text.find("</VTKFile>");
    ASSERT_NE(open_file, std::string::npos);
    ASSERT_NE(open_coll, std::string::npos);
    ASSERT_NE(close_coll, std::string::npos);
    ASSERT_NE(close_file, std::string::npos);
    EXPECT_LT(open_file, open_coll);
    EXPECT_LT(open_coll, close_coll);
    EXPECT_LT(close_coll, close_file);
    EXPECT_EQ(text.find("<Collection>", open_coll + 1), std::string::npos);
    EXPECT_EQ(text.find("</VTKFile>", close_file + 1), std::string::npos);
    EXPECT_NE(text.find("?>"), std::string::npos);

    std::vector<std::map<std::string, std::string>> sets;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), dataset); it != std::sregex_iterator(); ++it) {
      EXPECT_GT(static_cast<std::size_t>(it->position()), open_coll);
      EXPECT_LT(static_cast<std::size_t>(it->position()), close_coll);
      sets.push_back(attributes((*it)[1].str()));
    }
    ASSERT_EQ(sets.size(), n + 1);
    for (std::size_t k = 0; k <= n; ++k) {
      EXPECT_EQ(sets[k].at("file"), files[k]);
      EXPECT_EQ(std::stoi(sets[k].at("part")), parts[k]);
      // {:.17g} must give the same double back.
      EXPECT_EQ(std::bit_cast<std::uint64_t>(std::stod(sets[k].at("timestep"))), std::bit_cast<std::uint64_t>(times[k]))
          << sets[k].at("timestep");
    }
  }
}
