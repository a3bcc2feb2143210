#pragma once
// The step's domain on one process (as ExaMiniMD's serial Comm): it owns
// every particle, spring and band, a sum over processes is its own sum, and
// there is no halo to send or complete. The Simulation starts with one, so
// the step reads the same on one process as on many, with no null domain to
// test for.
#include <cstddef>

#include "latdem/dem/step_domain.hpp"

namespace latdem {

class SerialDomain final : public StepDomain {
 public:
  /// A lattice of `nodes` particles, `springs` springs and `bands` bands (1 without a schedule).
  SerialDomain(std::size_t nodes, std::size_t springs, std::size_t bands)
      : nodes_(nodes), springs_(springs), bands_(bands) {}

  [[nodiscard]] int rank() const override { return 0; }
  [[nodiscard]] int ranks() const override { return 1; }
  [[nodiscard]] std::pair<NodeId, NodeId> owned_nodes(int) const override { return {0, static_cast<NodeId>(nodes_)}; }
  [[nodiscard]] std::pair<std::size_t, std::size_t> owned_springs(int) const override { return {0, springs_}; }
  /// One process reads its own u: the I/O layer asks a domain only over several.
  [[nodiscard]] Vec2 watched_displacement(std::size_t) const override;
  void barrier() override {}
  [[nodiscard]] double exact_sum(const ExactSum& own) override { return own.rounded(); }
  void sum_owned_terms(std::span<double>) override {}
  void exchange_upper_halo(std::span<Vec2>, std::span<Vec2>) override {}
  /// One process steps the FEM's elements all at once (InternalForces::compute), not as a part.
  [[nodiscard]] std::span<const std::uint32_t> elements() const override;
  void exchange_element_halo(std::span<Vec2>) override {}
  void complete_watched(std::span<const Vec2>) override {}
  [[nodiscard]] bool any(bool mine) override { return mine; }
  [[nodiscard]] double max(double mine) override { return mine; }
  [[nodiscard]] std::uint64_t min(std::uint64_t mine) override { return mine; }
  void gather_all(std::span<const double> mine, std::vector<double>& all) override {
    all.assign(mine.begin(), mine.end());
  }
  [[nodiscard]] std::size_t first_band() const override { return 0; }
  [[nodiscard]] std::size_t end_band() const override { return bands_; }
  void start_halo(std::span<Vec2>, std::span<Vec2>) override {}
  void start_region_halo(std::span<double>, const IndexedSprings&) override {}
  void start_broken_halo(std::span<std::uint8_t>) override {}
  void start_broken_slot_halo(std::span<std::uint8_t>, std::span<std::uint8_t>, const IndexedSprings&) override {}
  void progress() override {}
  void finish_halo() override {}
  void complete_step(std::span<ForceWorkspace::Slot>, std::span<Vec2>, std::size_t, std::span<double>,
                     std::span<const Vec2>) override {}

 private:
  std::size_t nodes_, springs_, bands_;
};

}  // namespace latdem
