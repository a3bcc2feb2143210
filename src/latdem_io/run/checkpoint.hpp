#pragma once
// Checkpoints: the full state of a run in one binary file, so a run killed
// at any moment (kill -9 included) continues bitwise as if it had not been.
//
// Layout (little-endian on the machines latdem runs on; the marker refuses
// any other):
//   "LATDEMCK"  u32 format version  u32 0x01020304 (byte order)
//   u64 FNV-1a hash of resolved-case.toml   u32 section count
//   per section: u32 tag, u64 size, size bytes, u64 FNV-1a of those bytes
//   "LATDEMEND"
// Written to a temporary file, fsynced, renamed into place (and the folder
// fsynced); the previous checkpoint is kept, so a crash during a write
// leaves the last good one.
//
// Over MPI ranks every rank writes its particles' and springs' state into a
// piece file of its own (checkpoint-<step>.rank-<r>.lcp, the same layout with
// one section), and rank 0, once all are written, the checkpoint with the
// rest and where each piece goes. A run resumes from the pieces on any
// number of ranks, or on one process.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "latdem/dem/simulation.hpp"

namespace latdem::io {

// 2: softening springs' peak elongations; 3: the history rows of a run that
// keeps them in memory; 4: the state in pieces, one per MPI rank (3 is read too)
constexpr std::uint32_t kCheckpointVersion = 4;

/// What the run driver keeps beside the simulation: partial sums and where
/// its files stood, to cut them back on resume.
struct DriverState {
  std::vector<double> average_integral, average_last;
  std::uint64_t history_bytes = 0;  ///< size of history.csv at the checkpoint
  std::uint64_t breaks_bytes = 0;   ///< size of breaks.csv (0 without fracture)
  std::uint64_t breaks_written = 0;
  std::vector<double> wall_peak, wall_peak_time, wall_fell_below_at;
  double peak_tension_stress = 0.0, peak_tension_ratio = 0.0, peak_tension_time = 0.0;
  std::uint32_t peak_tension_spring = 0;
  std::vector<double> snapshot_times;  ///< one per VTU snapshot written
  /// Every history row so far, row after row, when the run keeps them in
  /// memory (the Python module); empty when history.csv holds them.
  std::vector<double> history_rows;
};

/// One MPI rank's part of the state: the u, v, f of its particles from
/// node_begin on, and the broken flags and peak elongations of their springs
/// from spring_begin on.
struct CheckpointPiece {
  std::int64_t steps = 0;
  std::uint32_t rank = 0, ranks = 1;
  std::uint64_t node_begin = 0, spring_begin = 0;
  std::vector<Vec2> u, v, f;
  std::vector<std::uint8_t> broken;
  std::vector<double> peak_elongation;
  std::vector<double> softening_onset;
};

struct Checkpoint {
  std::uint64_t case_hash = 0;
  /// In pieces (piece_node_begin not empty), without the per-particle and
  /// per-spring arrays: those are in the pieces.
  SimulationState simulation;
  DriverState driver;
  /// Where each rank's piece starts, and (last) the ends: ranks + 1 entries;
  /// empty when the checkpoint holds the whole state.
  std::vector<std::uint64_t> piece_node_begin, piece_spring_begin;
  /// This rank's piece, to write beside the checkpoint (write_checkpoint_piece).
  std::optional<CheckpointPiece> piece;
  /// The whole lattice's id of simulation.u[0]: not 0 where only a range of
  /// the particles was read (CheckpointReading::nodes). Not written.
  std::uint64_t state_node_begin = 0;
};

/// FNV-1a, 64 bits.
std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t seed = 0xcbf29ce484222325ull);

/// The checkpoint as bytes, and back. decode throws std::runtime_error
/// naming what is wrong (magic, version, byte order, a checksum, a size).
std::vector<std::uint8_t> encode_checkpoint(const Checkpoint& c);
Checkpoint decode_checkpoint(const std::uint8_t* data, std::size_t size);

/// Writes DIR/checkpoints/checkpoint-<step>.lck (tmp + fsync + rename) and
/// keeps the newest two (and their pieces). Throws std::runtime_error on any
/// I/O failure, leaving the earlier checkpoints as they were. Over MPI ranks,
/// rank 0 calls it once every rank's write_checkpoint_piece has returned.
std::filesystem::path write_checkpoint(const std::filesystem::path& run_dir, const Checkpoint& c);
/// Writes this rank's piece, c.piece, beside where write_checkpoint writes c.
std::filesystem::path write_checkpoint_piece(const std::filesystem::path& run_dir, const Checkpoint& c);
/// The complete checkpoints in a checkpoints folder (write_checkpoint's
/// checkpoint-<step>.lck, each there whole or not at all), oldest first;
/// none where the folder is missing.
std::vector<std::filesystem::path> checkpoint_files(const std::filesystem::path& dir);

struct LoadedCheckpoint {
  Checkpoint checkpoint;
  std::filesystem::path file;
  std::vector<std::string> skipped;  ///< newer files refused, with why
};
/// The newest checkpoint in DIR/checkpoints that reads back whole, with all
/// its pieces, and whose case hash is `case_hash`, with the state of its
/// pieces put together (the whole state, as one process's); throws std::runtime_error listing every file
/// refused when none does.
LoadedCheckpoint load_newest_checkpoint(const std::filesystem::path& run_dir, std::uint64_t case_hash);

/// What a rank holding only its window reads of a checkpoint.
struct CheckpointReading {
  /// The particles [first, second) of the whole lattice: u, v and f of these
  /// alone are read, and of a checkpoint in pieces only the pieces that hold
  /// them (every piece must still be there).
  std::pair<std::uint64_t, std::uint64_t> nodes;
  /// The springs, as ranges of the whole lattice's ids in the order the
  /// state holds them (CaseWindow::springs): their flags alone are read, and
  /// only the pieces that hold them. Empty: every spring.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> springs;
  /// The newest step to take: ranks that disagree on the newest usable
  /// checkpoint (one of them found its piece damaged) take the oldest of theirs.
  std::int64_t newest_step = std::numeric_limits<std::int64_t>::max();
};
LoadedCheckpoint load_newest_checkpoint(const std::filesystem::path& run_dir, std::uint64_t case_hash,
                                        const CheckpointReading& reading);

}  // namespace latdem::io
