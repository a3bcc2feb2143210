#include "latdem_io/run/checkpoint.hpp"

#include "latdem_io/output/atomic_file.hpp"
#include "latdem_io/output/output_files.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <type_traits>

namespace latdem::io {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'L', 'A', 'T', 'D', 'E', 'M', 'C', 'K'};
constexpr char kTrailer[9] = {'L', 'A', 'T', 'D', 'E', 'M', 'E', 'N', 'D'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
enum Tag : std::uint32_t { kSimulation = 1, kDriver = 2, kLayout = 3, kPiece = 4 };

class Writer {
 public:
  template <class T>
  void put(const T& x) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const std::uint8_t*>(&x);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const std::uint8_t*>(v.data());
    bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(T));
  }
  void put_raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + n);
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size, std::string what)
      : p_(data), end_(data + size), what_(std::move(what)) {}
  template <class T>
  T get() {
    T x;
    need(sizeof(T));
    std::memcpy(&x, p_, sizeof(T));
    p_ += sizeof(T);
    return x;
  }
  template <class T>
  std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T)) fail("an array longer than its section");
    std::vector<T> v(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(v.data(), p_, static_cast<std::size_t>(n) * sizeof(T));
    p_ += n * sizeof(T);
    return v;
  }
  const std::uint8_t* take(std::size_t n) {
    need(n);
    const std::uint8_t* at = p_;
    p_ += n;
    return at;
  }
  [[nodiscard]] std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(what_ + ": " + why); }

 private:
  void need(std::size_t n) const {
    if (n > static_cast<std::size_t>(end_ - p_)) fail("truncated");
  }
  const std::uint8_t* p_;
  const std::uint8_t* end_;
  std::string what_;
};

std::vector<std::uint8_t> simulation_section(const SimulationState& s) {
  Writer w;
  w.put(s.steps);
  w.put_vector(s.u);
  w.put_vector(s.v);
  w.put_vector(s.f);
  w.put_vector(s.reactions);
  w.put(s.energy.external_work);
  w.put(s.energy.damping_work);
  w.put(s.energy.damping_power);
  w.put(s.energy.fracture_energy);
  w.put_vector(s.broken);
  // Field by field: the struct's padding bytes would make the file's bytes vary.
  w.put<std::uint64_t>(s.breaks.size());
  for (const SpringBreak& b : s.breaks) {
    w.put(b.time);
    w.put(b.spring);
    w.put(b.force);
    w.put(b.energy);
  }
  w.put_vector(s.peak_elongation);
  w.put_vector(s.softening_onset);
  return std::move(w.bytes());
}

SimulationState read_simulation(Reader& r) {
  SimulationState s;
  s.steps = r.get<std::int64_t>();
  s.u = r.get_vector<Vec2>();
  s.v = r.get_vector<Vec2>();
  s.f = r.get_vector<Vec2>();
  s.reactions = r.get_vector<Vec2>();
  s.energy.external_work = r.get<double>();
  s.energy.damping_work = r.get<double>();
  s.energy.damping_power = r.get<double>();
  s.energy.fracture_energy = r.get<double>();
  s.broken = r.get_vector<std::uint8_t>();
  const auto n = r.get<std::uint64_t>();
  if (n > r.left() / 28) r.fail("a break log longer than its section");
  s.breaks.resize(static_cast<std::size_t>(n));
  for (SpringBreak& b : s.breaks) {
    b.time = r.get<double>();
    b.spring = r.get<std::uint32_t>();
    b.force = r.get<double>();
    b.energy = r.get<double>();
  }
  s.peak_elongation = r.get_vector<double>();
  // Softening triangle springs' onsets: absent from checkpoints written before them.
  if (r.left() > 0) s.softening_onset = r.get_vector<double>();
  return s;
}

std::vector<std::uint8_t> driver_section(const DriverState& d) {
  Writer w;
  w.put_vector(d.average_integral);
  w.put_vector(d.average_last);
  w.put(d.history_bytes);
  w.put(d.breaks_bytes);
  w.put(d.breaks_written);
  w.put_vector(d.wall_peak);
  w.put_vector(d.wall_peak_time);
  w.put_vector(d.wall_fell_below_at);
  w.put(d.peak_tension_stress);
  w.put(d.peak_tension_ratio);
  w.put(d.peak_tension_time);
  w.put(d.peak_tension_spring);
  w.put_vector(d.snapshot_times);
  w.put_vector(d.history_rows);
  return std::move(w.bytes());
}

DriverState read_driver(Reader& r) {
  DriverState d;
  d.average_integral = r.get_vector<double>();
  d.average_last = r.get_vector<double>();
  d.history_bytes = r.get<std::uint64_t>();
  d.breaks_bytes = r.get<std::uint64_t>();
  d.breaks_written = r.get<std::uint64_t>();
  d.wall_peak = r.get_vector<double>();
  d.wall_peak_time = r.get_vector<double>();
  d.wall_fell_below_at = r.get_vector<double>();
  d.peak_tension_stress = r.get<double>();
  d.peak_tension_ratio = r.get<double>();
  d.peak_tension_time = r.get<double>();
  d.peak_tension_spring = r.get<std::uint32_t>();
  d.snapshot_times = r.get_vector<double>();
  d.history_rows = r.get_vector<double>();
  return d;
}

}  // namespace

std::vector<fs::path> checkpoint_files(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with("checkpoint-") && e.path().extension() == ".lck") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());  // zero-padded step numbers: oldest first
  return files;
}

std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const std::uint8_t*>(data);
  for (std::size_t k = 0; k < size; ++k) {
    h ^= p[k];
    h *= 0x100000001b3ull;
  }
  return h;
}

namespace {

using Section = std::pair<Tag, std::vector<std::uint8_t>>;

std::vector<std::uint8_t> encode_sections(std::uint64_t case_hash, const std::vector<Section>& sections) {
  Writer w;
  w.put_raw(kMagic, sizeof kMagic);
  w.put(kCheckpointVersion);
  w.put(kByteOrder);
  w.put(case_hash);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(sections.size()));
  for (const auto& [tag, body] : sections) {
    w.put<std::uint32_t>(tag);
    w.put<std::uint64_t>(body.size());
    w.put_raw(body.data(), body.size());
    w.put<std::uint64_t>(fnv1a64(body.data(), body.size()));
  }
  w.put_raw(kTrailer, sizeof kTrailer);
  return std::move(w.bytes());
}

/// Checks the frame and each section's checksum, and gives each section to
/// `read` (which reads it to its end); returns the case hash.
template <class Read>
std::uint64_t decode_sections(const std::uint8_t* data, std::size_t size, const std::string& what, Read read) {
  Reader r(data, size, what);
  if (std::memcmp(r.take(sizeof kMagic), kMagic, sizeof kMagic) != 0) r.fail("not a latdem checkpoint (bad magic)");
  const auto version = r.get<std::uint32_t>();
  const auto order = r.get<std::uint32_t>();
  if (order != kByteOrder) r.fail("written on a machine of the other byte order");
  // Version 3 is version 4 without pieces.
  if (version != kCheckpointVersion && version != 3) {
    r.fail(fmt::format("format version {} is not {} (this latdem reads versions 3 and {})", version, kCheckpointVersion,
                       kCheckpointVersion));
  }
  const auto case_hash = r.get<std::uint64_t>();
  const auto sections = r.get<std::uint32_t>();
  for (std::uint32_t k = 0; k < sections; ++k) {
    const auto tag = r.get<std::uint32_t>();
    const auto bytes = r.get<std::uint64_t>();
    if (bytes > r.left()) r.fail(fmt::format("section {} is truncated", k));
    const std::uint8_t* body = r.take(static_cast<std::size_t>(bytes));
    if (r.get<std::uint64_t>() != fnv1a64(body, static_cast<std::size_t>(bytes)))
      r.fail(fmt::format("section {} fails its checksum", k));
    Reader section(body, static_cast<std::size_t>(bytes), fmt::format("{} section {}", what, k));
    if (!read(tag, section)) r.fail(fmt::format("unknown section tag {}", tag));
    if (section.left() != 0) r.fail(fmt::format("section {} has {} bytes too many", k, section.left()));
  }
  if (r.left() != sizeof kTrailer || std::memcmp(r.take(sizeof kTrailer), kTrailer, sizeof kTrailer) != 0) {
    r.fail("no trailing magic (truncated or appended to)");
  }
  return case_hash;
}

std::vector<std::uint8_t> piece_section(const CheckpointPiece& p) {
  Writer w;
  w.put(p.steps);
  w.put(p.rank);
  w.put(p.ranks);
  w.put(p.node_begin);
  w.put(p.spring_begin);
  w.put_vector(p.u);
  w.put_vector(p.v);
  w.put_vector(p.f);
  w.put_vector(p.broken);
  w.put_vector(p.peak_elongation);
  w.put_vector(p.softening_onset);
  return std::move(w.bytes());
}

CheckpointPiece read_piece(Reader& r) {
  CheckpointPiece p;
  p.steps = r.get<std::int64_t>();
  p.rank = r.get<std::uint32_t>();
  p.ranks = r.get<std::uint32_t>();
  p.node_begin = r.get<std::uint64_t>();
  p.spring_begin = r.get<std::uint64_t>();
  p.u = r.get_vector<Vec2>();
  p.v = r.get_vector<Vec2>();
  p.f = r.get_vector<Vec2>();
  p.broken = r.get_vector<std::uint8_t>();
  p.peak_elongation = r.get_vector<double>();
  if (r.left() > 0) p.softening_onset = r.get_vector<double>();
  return p;
}

fs::path piece_path(const fs::path& dir, std::int64_t steps, std::uint32_t rank) {
  return dir / fmt::format("checkpoint-{:012d}.rank-{:05d}.lcp", steps, rank);
}

/// The springs a reading asks for: its ranges, or every spring's.
std::vector<std::pair<std::uint64_t, std::uint64_t>> springs_asked(const CheckpointReading& reading,
                                                                   std::uint64_t springs) {
  if (reading.springs.empty()) return {{0, springs}};
  for (const auto& [first, end] : reading.springs)
    if (first > end || end > springs) throw std::runtime_error("it holds none of the springs asked for");
  return reading.springs;
}

/// Copies what a part of the whole's springs [e0, e1) holds of the springs
/// asked for into their places in `out` (of the ranges' total size).
template <class T>
void copy_asked(const std::vector<T>& part, std::uint64_t e0,
                const std::vector<std::pair<std::uint64_t, std::uint64_t>>& asked, std::vector<T>& out) {
  const std::uint64_t e1 = e0 + part.size();
  std::size_t place = 0;
  for (const auto& [first, end] : asked) {
    const std::uint64_t from = std::max(first, e0), to = std::min(end, e1);
    if (from < to)
      std::copy(part.begin() + static_cast<std::ptrdiff_t>(from - e0),
                part.begin() + static_cast<std::ptrdiff_t>(to - e0),
                out.begin() + static_cast<std::ptrdiff_t>(place + (from - first)));
    place += end - first;
  }
}

std::size_t asked_count(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& asked) {
  std::size_t n = 0;
  for (const auto& [first, end] : asked) n += end - first;
  return n;
}

bool asks_any_of(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& asked, std::uint64_t e0,
                 std::uint64_t e1) {
  for (const auto& [first, end] : asked)
    if (first < e1 && e0 < end) return true;
  return false;
}

/// Puts the pieces of checkpoint `main` (in `dir`) into its simulation
/// state: their particles' u, v, f in [nodes.first, nodes.second), and the
/// flags of the springs asked for. Pieces holding none of those are only
/// looked for.
void read_pieces(const fs::path& dir, Checkpoint& c, const CheckpointReading& reading) {
  const auto ranks = static_cast<std::uint32_t>(c.piece_node_begin.size() - 1);
  SimulationState& s = c.simulation;
  const auto asked = springs_asked(reading, c.piece_spring_begin.back());
  const std::size_t springs = asked_count(asked);
  const std::size_t a = reading.nodes.first, b = std::min<std::size_t>(reading.nodes.second, c.piece_node_begin.back());
  if (a >= b) throw std::runtime_error("it holds none of the particles asked for");
  c.state_node_begin = a;
  s.u.resize(b - a);
  s.v.resize(b - a);
  s.f.resize(b - a);
  for (std::uint32_t r = 0; r < ranks; ++r) {
    const fs::path file = piece_path(dir, s.steps, r);
    if (!fs::exists(file)) throw std::runtime_error(fmt::format("its piece {} is missing", file.filename().string()));
  }
  for (std::uint32_t r = 0; r < ranks; ++r) {
    const fs::path file = piece_path(dir, s.steps, r);
    const std::size_t n0 = c.piece_node_begin[r], n1 = c.piece_node_begin[r + 1];
    const std::size_t e0 = c.piece_spring_begin[r], e1 = c.piece_spring_begin[r + 1];
    if ((n1 <= a || n0 >= b) && !asks_any_of(asked, e0, e1)) continue;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error(fmt::format("its piece {} is missing", file.filename().string()));
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::optional<CheckpointPiece> p;
    const auto hash =
        decode_sections(bytes.data(), bytes.size(), file.filename().string(), [&](std::uint32_t tag, Reader& sr) {
          if (tag != kPiece) return false;
          p = read_piece(sr);
          return true;
        });
    const auto fits = [&](std::size_t got, std::size_t want) { return got == want || (want > 0 && got == 0); };
    if (!p || hash != c.case_hash || p->steps != s.steps || p->rank != r || p->ranks != ranks || p->node_begin != n0 ||
        p->spring_begin != e0 || p->u.size() != n1 - n0 || p->v.size() != n1 - n0 || p->f.size() != n1 - n0 ||
        !fits(p->broken.size(), e1 - e0) || !fits(p->peak_elongation.size(), e1 - e0) ||
        !fits(p->softening_onset.size(), e1 - e0)) {
      throw std::runtime_error(fmt::format("its piece {} does not fit it", file.filename().string()));
    }
    // The piece's particles among those asked for.
    const std::size_t from = std::max(n0, a), to = std::min(n1, b);
    for (auto [field, whole] : {std::pair{&p->u, &s.u}, std::pair{&p->v, &s.v}, std::pair{&p->f, &s.f}}) {
      if (from < to)
        std::copy(field->begin() + static_cast<std::ptrdiff_t>(from - n0),
                  field->begin() + static_cast<std::ptrdiff_t>(to - n0),
                  whole->begin() + static_cast<std::ptrdiff_t>(from - a));
    }
    // Every rank has rupture or none does; likewise softening.
    if (!p->broken.empty()) {
      s.broken.resize(springs);
      copy_asked(p->broken, e0, asked, s.broken);
    }
    if (!p->peak_elongation.empty()) {
      s.peak_elongation.resize(springs);
      copy_asked(p->peak_elongation, e0, asked, s.peak_elongation);
    }
    if (!p->softening_onset.empty()) {
      s.softening_onset.resize(springs);
      copy_asked(p->softening_onset, e0, asked, s.softening_onset);
    }
  }
}

}  // namespace

std::vector<std::uint8_t> encode_checkpoint(const Checkpoint& c) {
  std::vector<Section> sections = {{kSimulation, simulation_section(c.simulation)},
                                   {kDriver, driver_section(c.driver)}};
  if (!c.piece_node_begin.empty()) {
    Writer w;
    w.put_vector(c.piece_node_begin);
    w.put_vector(c.piece_spring_begin);
    sections.emplace_back(kLayout, std::move(w.bytes()));
  }
  return encode_sections(c.case_hash, sections);
}

Checkpoint decode_checkpoint(const std::uint8_t* data, std::size_t size) {
  Checkpoint c;
  bool have_simulation = false, have_driver = false;
  c.case_hash = decode_sections(data, size, "checkpoint", [&](std::uint32_t tag, Reader& section) {
    if (tag == kSimulation) {
      c.simulation = read_simulation(section);
      have_simulation = true;
    } else if (tag == kDriver) {
      c.driver = read_driver(section);
      have_driver = true;
    } else if (tag == kLayout) {
      c.piece_node_begin = section.get_vector<std::uint64_t>();
      c.piece_spring_begin = section.get_vector<std::uint64_t>();
      if (c.piece_node_begin.size() < 2 || c.piece_spring_begin.size() != c.piece_node_begin.size())
        section.fail("a piece layout of no pieces");
    } else {
      return false;
    }
    return true;
  });
  if (!have_simulation || !have_driver) throw std::runtime_error("checkpoint: a section is missing");
  return c;
}

fs::path write_checkpoint_piece(const fs::path& run_dir, const Checkpoint& c) {
  const fs::path dir = run_dir / output_files::checkpoints;
  fs::create_directories(dir);
  const fs::path target = piece_path(dir, c.piece->steps, c.piece->rank);
  const std::vector<std::uint8_t> bytes = encode_sections(c.case_hash, {{kPiece, piece_section(*c.piece)}});
  write_file_atomically(target, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                        Durability::synced);
  return target;
}

fs::path write_checkpoint(const fs::path& run_dir, const Checkpoint& c) {
  const fs::path dir = run_dir / output_files::checkpoints;
  fs::create_directories(dir);
  const fs::path target = dir / fmt::format("checkpoint-{:012d}.lck", c.simulation.steps);
  const std::vector<std::uint8_t> bytes = encode_checkpoint(c);
  write_file_atomically(target, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                        Durability::synced);
  // Keep the newest two: if the newest is ever unreadable the one before it is still there.
  auto files = checkpoint_files(dir);
  std::error_code ec;
  for (std::size_t k = 0; k + 2 < files.size(); ++k) fs::remove(files[k], ec);
  // And their pieces only: older ones, and those a killed run wrote for a
  // checkpoint it did not finish, go (none newer than this one exists yet).
  std::vector<std::string> kept;
  for (std::size_t k = files.size() < 2 ? 0 : files.size() - 2; k < files.size(); ++k)
    kept.push_back(files[k].stem().string());
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".lcp") continue;
    if (std::find(kept.begin(), kept.end(), name.substr(0, name.find('.'))) == kept.end()) stale.push_back(e.path());
  }
  for (const fs::path& p : stale) fs::remove(p, ec);
  return target;
}

LoadedCheckpoint load_newest_checkpoint(const fs::path& run_dir, std::uint64_t case_hash) {
  return load_newest_checkpoint(run_dir, case_hash, {{0, std::numeric_limits<std::uint64_t>::max()}, {}});
}

LoadedCheckpoint load_newest_checkpoint(const fs::path& run_dir, std::uint64_t case_hash,
                                        const CheckpointReading& reading) {
  auto files = checkpoint_files(run_dir / output_files::checkpoints);
  LoadedCheckpoint out;
  for (auto it = files.rbegin(); it != files.rend(); ++it) {
    std::ifstream in(*it, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      Checkpoint c = decode_checkpoint(bytes.data(), bytes.size());
      bytes = {};
      if (c.simulation.steps > reading.newest_step) continue;
      if (c.case_hash != case_hash) throw std::runtime_error("written for another case (resolved-case.toml changed)");
      if (!c.piece_node_begin.empty()) {
        read_pieces(it->parent_path(), c, reading);
      } else if (reading.nodes.first > 0 || reading.nodes.second < c.simulation.u.size() || !reading.springs.empty()) {
        // A whole checkpoint: the range of it.
        const std::size_t a = reading.nodes.first,
                          b = std::min<std::size_t>(reading.nodes.second, c.simulation.u.size());
        if (a >= b) throw std::runtime_error("it holds none of the particles asked for");
        for (std::vector<Vec2>* field : {&c.simulation.u, &c.simulation.v, &c.simulation.f})
          *field = std::vector<Vec2>(field->begin() + static_cast<std::ptrdiff_t>(a),
                                     field->begin() + static_cast<std::ptrdiff_t>(b));
        c.state_node_begin = a;
        // And the springs asked for, where it holds their state (rupture; softening's peaks).
        SimulationState& s = c.simulation;
        const auto cut = [&](auto& field) {
          if (field.empty()) return;
          const auto asked = springs_asked(reading, field.size());
          std::remove_reference_t<decltype(field)> part(asked_count(asked));
          copy_asked(field, 0, asked, part);
          field = std::move(part);
        };
        cut(s.broken);
        cut(s.peak_elongation);
        cut(s.softening_onset);
      }
      out.checkpoint = std::move(c);
      out.file = *it;
      return out;
    } catch (const std::exception& e) {
      out.skipped.push_back(fmt::format("{}: {}", it->filename().string(), e.what()));
    }
  }
  std::string why = fmt::format("no usable checkpoint in {}", (run_dir / output_files::checkpoints).string());
  for (const auto& s : out.skipped) why += "\n  " + s;
  throw std::runtime_error(why);
}

}  // namespace latdem::io
