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

namespace latdem::io {

/// Whole spring e's ends and midpoint, the model's (X_i + X_j) / 2 to the bit.
struct SpringPlace {
  std::uint64_t i = 0, j = 0;
  Vec2 midpoint{};
};
/// `window_plate`: the plate where `sim` holds a window of it alone (an MPI
/// rank's), whose springs are named by the whole plate's ids; null: `sim`'s own.
[[nodiscard]] SpringPlace spring_place(const Simulation& sim, const HexPlate* window_plate, std::uint64_t spring);

class FractureRecorder {
 public:
  /// `effective_area`: A_eff of Eq. 27, to turn spring forces into stresses.
  /// An empty `dir`: no files, only the summary's records. `window_plate`:
  /// the plate (with its holes) where `sim` holds a window of it alone (an
  /// MPI rank's): it places the springs and particles, row by row.
  FractureRecorder(const std::filesystem::path& dir, const Simulation& sim, double effective_area,
                   const HexPlate* window_plate = nullptr);
  /// Continues from a checkpoint: breaks.csv cut back to what it held then.
  FractureRecorder(const std::filesystem::path& dir, const Simulation& sim, double effective_area,
                   const struct DriverState& saved, const HexPlate* window_plate = nullptr);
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
    return spring_place(sim, window_plate_ ? &*window_plate_ : nullptr, spring);
  }

  std::optional<HexPlate> window_plate_;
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
