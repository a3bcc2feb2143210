#pragma once
// What a run with breakable springs writes beside the usual results:
// breaks.csv (every break, as it happens), particles.csv (the reference
// lattice, for crack pictures), and a fracture section of summary.json
// (first debond, broken count, fracture duration per wall).
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "latdem/dem/simulation.hpp"
#include "latdem/lattice/hex_plate.hpp"
#include "latdem_io/output/whole_lattice.hpp"

namespace latdem::io {

/// Whole spring e's ends and midpoint, the model's (X_i + X_j) / 2 to the bit.
struct SpringPlace {
  std::uint64_t i = 0, j = 0;
  Vec2 midpoint{};
};
/// `whole`: where `sim` holds a window alone (an MPI rank's), whose springs
/// are named by the whole lattice's ids, what places them. A window's rank
/// that holds no whole geometry (WholeLattice::placed) gets ends 0 and a
/// NaN midpoint: it writes no record.
[[nodiscard]] SpringPlace spring_place(const Simulation& sim, const WholeLattice& whole, std::uint64_t spring);

class FractureRecorder {
 public:
  /// `effective_area`: A_eff of Eq. 27, to turn spring forces into stresses.
  /// An empty `dir`: no files, only the summary's records. `whole`: where
  /// `sim` holds a window alone (an MPI rank's), what places the whole's
  /// springs and particles (a `dir` needs it placed); its triangulation, if
  /// any, must outlive the recorder.
  FractureRecorder(const std::filesystem::path& dir, const Simulation& sim, double effective_area,
                   const WholeLattice& whole = {});
  /// Continues from a checkpoint: breaks.csv cut back to what it held then.
  FractureRecorder(const std::filesystem::path& dir, const Simulation& sim, double effective_area,
                   const struct DriverState& saved, const WholeLattice& whole = {});
  /// Its part of a checkpoint; makes breaks.csv durable first.
  void save(struct DriverState& out);
  ~FractureRecorder();
  FractureRecorder(const FractureRecorder&) = delete;
  FractureRecorder& operator=(const FractureRecorder&) = delete;

  /// Writes the breaks since the last call and follows the wall reactions.
  void after_step(const Simulation& sim);
  [[nodiscard]] nlohmann::json summary(const Simulation& sim) const;
  /// The largest |R| of wall w so far, N (followed by after_step).
  [[nodiscard]] double wall_peak(std::size_t w) const { return walls_[w].peak; }

  /// The largest tensile stress F/A_eff of an intact spring now, Pa, and its
  /// ratio to that spring's strength; also kept as the run's peak.
  struct Tension {
    double stress = 0.0;
    double ratio = 0.0;
  };
  /// `domain`: over MPI ranks, each measures its own springs and they agree on the largest.
  Tension measure_tension(const Simulation& sim, StepDomain* domain = nullptr);

 private:
  struct WallTrack {
    double peak = 0.0;  ///< largest |R| so far, N
    double peak_time = 0.0;
    double fell_below_at = -1.0;  ///< first time after the peak with |R| < 5 % of it; -1: not yet
  };
  [[nodiscard]] SpringPlace place(const Simulation& sim, std::uint64_t spring) const {
    return spring_place(sim, whole_, spring);
  }
  /// Takes `whole`, its plate copied into plate_ (whole_.plate then points there).
  void hold(const WholeLattice& whole);

  WholeLattice whole_;
  std::optional<HexPlate> plate_;  ///< a copy of the plate given (the recorder is neither copied nor moved)
  std::FILE* breaks_ = nullptr;
  std::filesystem::path breaks_path_;
  std::size_t written_ = 0;
  std::uint64_t breaks_bytes_ = 0;
  std::vector<WallTrack> walls_;
  double effective_area_;
  Tension peak_;
  double peak_time_ = 0.0;
  SpringId peak_spring_ = 0;
};

}  // namespace latdem::io
