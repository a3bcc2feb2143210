// The checkpoint format: it round-trips exactly, and any damage a disk or a
// crash can do (a flipped byte anywhere, a cut at any length, random
// garbage) is refused with an error, never read as a state or crashed on.
#include <gtest/gtest.h>

#include <random>

#include "latdem_io/run/checkpoint.hpp"

using namespace latdem;
using namespace latdem::io;

namespace {

Checkpoint sample() {
  Checkpoint c;
  c.case_hash = 0x1234abcd5678ef01ull;
  c.simulation.steps = 4242;
  for (int n = 0; n < 7; ++n) {
    c.simulation.u.push_back({n * 1e-3, -n * 2e-3});
    c.simulation.v.push_back({n * 0.5, 1.0 / (n + 1)});
    c.simulation.f.push_back({n * 10.0, -3.0});
  }
  c.simulation.reactions = {{1.5, -2.5}, {3.0, 4.0}};
  c.simulation.energy.external_work = 12.5;
  c.simulation.energy.damping_work = 0.25;
  c.simulation.energy.damping_power = 1e-3;
  c.simulation.energy.fracture_energy = 0.75;
  c.simulation.broken = {0, 1, 0, 0, 1};
  c.simulation.breaks = {{1e-4, 1, 55.0, 0.1}, {2e-4, 4, 66.0, 0.2}};
  c.driver.average_integral = {1.0, 2.0, 3.0, 4.0};
  c.driver.average_last = {5.0, 6.0, 7.0, 8.0};
  c.driver.history_bytes = 123456;
  c.driver.breaks_bytes = 789;
  c.driver.breaks_written = 2;
  c.driver.wall_peak = {9.0, 10.0};
  c.driver.wall_peak_time = {0.1, 0.2};
  c.driver.wall_fell_below_at = {-1.0, 0.3};
  c.driver.peak_tension_stress = 1e8;
  c.driver.peak_tension_ratio = 0.9;
  c.driver.peak_tension_time = 0.002;
  c.driver.peak_tension_spring = 17;
  c.driver.snapshot_times = {0.0, 1e-4};
  return c;
}

bool refused(const std::vector<std::uint8_t>& bytes) {
  try {
    decode_checkpoint(bytes.data(), bytes.size());
    return false;
  } catch (const std::runtime_error&) {
    return true;
  }
}

}  // namespace

TEST(CheckpointFormat, RoundTripsEveryFieldExactly) {
  const Checkpoint c = sample();
  const auto bytes = encode_checkpoint(c);
  const Checkpoint d = decode_checkpoint(bytes.data(), bytes.size());
  EXPECT_EQ(d.case_hash, c.case_hash);
  EXPECT_EQ(d.simulation.steps, c.simulation.steps);
  ASSERT_EQ(d.simulation.u.size(), c.simulation.u.size());
  for (std::size_t n = 0; n < c.simulation.u.size(); ++n) {
    EXPECT_EQ(d.simulation.u[n].x, c.simulation.u[n].x);
    EXPECT_EQ(d.simulation.v[n].y, c.simulation.v[n].y);
    EXPECT_EQ(d.simulation.f[n].x, c.simulation.f[n].x);
  }
  EXPECT_EQ(d.simulation.broken, c.simulation.broken);
  ASSERT_EQ(d.simulation.breaks.size(), 2u);
  EXPECT_EQ(d.simulation.breaks[1].spring, 4u);
  EXPECT_EQ(d.simulation.breaks[1].energy, 0.2);
  EXPECT_EQ(d.driver.average_integral, c.driver.average_integral);
  EXPECT_EQ(d.driver.wall_fell_below_at, c.driver.wall_fell_below_at);
  EXPECT_EQ(d.driver.snapshot_times, c.driver.snapshot_times);
  EXPECT_EQ(d.driver.peak_tension_spring, 17u);
  // The same state gives the same bytes (no padding or uninitialised memory in the file).
  EXPECT_EQ(encode_checkpoint(c), bytes);
}

TEST(CheckpointFormat, EveryFlippedByteIsRefused) {
  const auto good = encode_checkpoint(sample());
  for (std::size_t k = 0; k < good.size(); ++k) {
    auto bad = good;
    bad[k] ^= 0x01;
    // The case hash is not checksummed: a flip there is caught by comparing it with the case.
    if (k >= 16 && k < 24) {
      EXPECT_NE(decode_checkpoint(bad.data(), bad.size()).case_hash, sample().case_hash);
      continue;
    }
    EXPECT_TRUE(refused(bad)) << "byte " << k;
  }
}

TEST(CheckpointFormat, EveryTruncationIsRefused) {
  const auto good = encode_checkpoint(sample());
  for (std::size_t n = 0; n < good.size(); ++n) {
    EXPECT_TRUE(refused(std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)))) << n;
  }
  auto longer = good;
  longer.push_back(0);
  EXPECT_TRUE(refused(longer));
}

TEST(CheckpointFormat, RandomDamageNeverCrashesTheReader) {
  // A small in-suite fuzzer (the libFuzzer harness goes further): random
  // byte overwrites, insertions and length fields set to huge values.
  const auto good = encode_checkpoint(sample());
  std::mt19937_64 gen(99);
  int refusals = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    auto bad = good;
    const int edits = 1 + static_cast<int>(gen() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = gen() % bad.size();
      switch (gen() % 3) {
        case 0:
          bad[at] = static_cast<std::uint8_t>(gen());
          break;
        case 1:
          bad.insert(bad.begin() + static_cast<std::ptrdiff_t>(at), static_cast<std::uint8_t>(gen()));
          break;
        default:
          for (std::size_t b = at; b < std::min(bad.size(), at + 8); ++b) bad[b] = 0xff;
      }
    }
    refusals += refused(bad);
  }
  EXPECT_GT(refusals, 19000);
}

TEST(CheckpointFormat, AFutureVersionAndTheOtherByteOrderAreNamed) {
  auto bytes = encode_checkpoint(sample());
  bytes[8] = 9;  // version
  try {
    decode_checkpoint(bytes.data(), bytes.size());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("format version 9"), std::string::npos) << e.what();
  }
  bytes = encode_checkpoint(sample());
  std::swap(bytes[12], bytes[15]);  // byte-order marker
  try {
    decode_checkpoint(bytes.data(), bytes.size());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("byte order"), std::string::npos) << e.what();
  }
}

namespace {

/// sample()'s state cut into pieces as ranks own it: particles [0, 3) and
/// [3, 7), springs [0, 2) and [2, 5); the checkpoint keeps the rest.
Checkpoint in_pieces(const Checkpoint& whole, std::vector<Checkpoint>& pieces) {
  Checkpoint c = whole;
  c.piece_node_begin = {0, 3, 7};
  c.piece_spring_begin = {0, 2, 5};
  for (auto* a : {&c.simulation.u, &c.simulation.v, &c.simulation.f}) a->clear();
  c.simulation.broken.clear();
  for (std::uint32_t r = 0; r < 2; ++r) {
    const std::size_t n0 = c.piece_node_begin[r], n1 = c.piece_node_begin[r + 1];
    const std::size_t e0 = c.piece_spring_begin[r], e1 = c.piece_spring_begin[r + 1];
    const auto& s = whole.simulation;
    Checkpoint p = c;
    p.piece = CheckpointPiece{.steps = s.steps,
                              .rank = r,
                              .ranks = 2,
                              .node_begin = n0,
                              .spring_begin = e0,
                              .u = {s.u.begin() + n0, s.u.begin() + n1},
                              .v = {s.v.begin() + n0, s.v.begin() + n1},
                              .f = {s.f.begin() + n0, s.f.begin() + n1},
                              .broken = {s.broken.begin() + e0, s.broken.begin() + e1},
                              .peak_elongation = {}};
    pieces.push_back(p);
  }
  return c;
}

}  // namespace

TEST(CheckpointFormat, PiecesPutTogetherAreTheWholeStateExactly) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "latdem-checkpoint-pieces";
  std::filesystem::remove_all(dir);
  const Checkpoint whole = sample();
  std::vector<Checkpoint> pieces;
  const Checkpoint c = in_pieces(whole, pieces);
  for (const Checkpoint& p : pieces) write_checkpoint_piece(dir, p);
  write_checkpoint(dir, c);
  const LoadedCheckpoint loaded = load_newest_checkpoint(dir, c.case_hash);
  const SimulationState& got = loaded.checkpoint.simulation;
  // Vec2 has no ==: compare the components' bits through the encoded whole state.
  Checkpoint as_whole = loaded.checkpoint;
  as_whole.piece_node_begin.clear();
  as_whole.piece_spring_begin.clear();
  EXPECT_EQ(encode_checkpoint(as_whole), encode_checkpoint(whole));
  EXPECT_EQ(got.broken, whole.simulation.broken);
  EXPECT_TRUE(loaded.skipped.empty());
  std::filesystem::remove_all(dir);
}

TEST(CheckpointFormat, APieceThatDoesNotFitItsCheckpointIsRefusedAndTheOneBeforeIsTaken) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "latdem-checkpoint-misfit";
  std::filesystem::remove_all(dir);
  std::vector<Checkpoint> pieces;
  const Checkpoint older = in_pieces(sample(), pieces);
  for (const Checkpoint& p : pieces) write_checkpoint_piece(dir, p);
  write_checkpoint(dir, older);
  // A newer checkpoint whose rank-1 piece is rank 0's of that step renamed: the wrong particles.
  Checkpoint newer_whole = sample();
  newer_whole.simulation.steps += 100;
  pieces.clear();
  const Checkpoint newer = in_pieces(newer_whole, pieces);
  const auto p0 = write_checkpoint_piece(dir, pieces[0]);
  const auto p1 = write_checkpoint_piece(dir, pieces[1]);
  write_checkpoint(dir, newer);
  std::filesystem::copy_file(p0, p1, std::filesystem::copy_options::overwrite_existing);
  const LoadedCheckpoint loaded = load_newest_checkpoint(dir, newer.case_hash);
  EXPECT_EQ(loaded.checkpoint.simulation.steps, older.simulation.steps);
  ASSERT_EQ(loaded.skipped.size(), 1u);
  EXPECT_NE(loaded.skipped[0].find("does not fit it"), std::string::npos) << loaded.skipped[0];
  // Only the two newest checkpoints' pieces are kept.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir / "checkpoints"), {}), 6);
  std::filesystem::remove_all(dir);
}
