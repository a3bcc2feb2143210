#pragma once
// A run over MPI ranks, each stepping a slab of the lattice's bands
// (band_schedule.hpp) and exchanging its halo with its two neighbours
// (step_domain.hpp says what the step asks of it). The slabs are whole bands,
// so every particle gets its forces in the serial order and every sum is
// taken in the serial order: the run is bitwise the serial one for any
// number of ranks.
#include <mpi.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include "latdem/dem/lattice_model.hpp"
#include "latdem/dem/step_domain.hpp"

namespace latdem::mpi {

using latdem::slab_bands;

/// The particles of the neighbour across boundary b (between bands b and b+1)
/// that crossing(b) reads: [begin, end) below the boundary (band b's) and above it (band b+1's).
struct BoundaryHalo {
  NodeId below_begin = 0, below_end = 0;
  NodeId above_begin = 0, above_end = 0;
};
BoundaryHalo boundary_halo(const LatticeModel& model, std::size_t boundary);

class MpiDomain : public StepDomain {
 public:
  /// `watched`: the particles whose u every rank needs after every step (the probes).
  MpiDomain(MPI_Comm comm, const LatticeModel& model, std::vector<NodeId> watched);
  /// A rank that holds only its window of the lattice (model_window.hpp):
  /// `window` in its own ids, its particle 0 the whole lattice's
  /// `window_begin`; `whole` the whole lattice's bands, in the whole's ids;
  /// `whole_springs` the whole's ids of the window's springs, as ranges in
  /// their order (CaseWindow::springs).
  MpiDomain(MPI_Comm comm, const LatticeModel& window, const BandSchedule& whole, NodeId window_begin,
            std::vector<NodeId> watched, std::vector<std::pair<std::uint64_t, std::uint64_t>> whole_springs);
  /// For the FEM (elements stepped by passes, not springs): slabs of the
  /// `partition`'s bands, and the elements `element_nodes` (3 particles each,
  /// sorted by their lowest particle) of each slab's particles. On a rank
  /// that holds only its window of the mesh, `element_nodes` are the
  /// window's, in its ids, its particle 0 the whole's `window_begin`.
  MpiDomain(MPI_Comm comm, const BandSchedule& partition, std::span<const NodeId> element_nodes,
            std::vector<NodeId> watched, std::optional<NodeId> window_begin = std::nullopt);

  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int ranks() const override { return size_; }
  [[nodiscard]] std::pair<NodeId, NodeId> owned_nodes(int rank) const override {
    return {node_begin_of(rank), node_begin_of(rank + 1)};
  }
  [[nodiscard]] std::pair<std::size_t, std::size_t> owned_springs(int rank) const override {
    return {spring_begin_of(rank), spring_begin_of(rank + 1)};
  }
  [[nodiscard]] NodeId node_offset() const override { return node_offset_; }
  [[nodiscard]] bool holds_window() const override { return window_; }
  [[nodiscard]] std::size_t spring_offset() const override { return spring_offset_; }
  [[nodiscard]] std::optional<std::size_t> local_spring(std::uint64_t whole) const override;
  /// The whole lattice's id of this process's spring `local`.
  [[nodiscard]] std::uint64_t whole_spring(std::size_t local) const;
  [[nodiscard]] Vec2 watched_displacement(std::size_t k) const override { return watched_u_[k]; }
  void barrier() override { MPI_Barrier(comm_); }
  [[nodiscard]] double exact_sum(const ExactSum& own) override;
  void sum_owned_terms(std::span<double> terms) override;
  void exchange_upper_halo(std::span<Vec2> v, std::span<Vec2> f) override;
  [[nodiscard]] std::span<const std::uint32_t> elements() const override { return elements_; }
  void exchange_element_halo(std::span<Vec2> u) override;
  void complete_watched(std::span<const Vec2> u) override;
  [[nodiscard]] bool any(bool mine) override;
  [[nodiscard]] double max(double mine) override;
  [[nodiscard]] std::uint64_t min(std::uint64_t mine) override;
  void gather_all(std::span<const double> mine, std::vector<double>& all) override;
  [[nodiscard]] std::size_t first_band() const override { return first_[static_cast<std::size_t>(rank_)]; }
  [[nodiscard]] std::size_t end_band() const override { return first_[static_cast<std::size_t>(rank_) + 1]; }
  void start_halo(std::span<Vec2> u, std::span<Vec2> v) override;
  void start_region_halo(std::span<double> region_h, const IndexedSprings& springs) override;
  void start_broken_halo(std::span<std::uint8_t> broken) override;
  void start_broken_slot_halo(std::span<std::uint8_t> broken_slot, std::span<std::uint8_t> broken,
                              const IndexedSprings& springs) override;
  void progress() override;
  void finish_halo() override;
  void complete_step(std::span<ForceWorkspace::Slot> slots, std::span<Vec2> band_reactions, std::size_t stride,
                     std::span<double> load_work_terms, std::span<const Vec2> u) override;

  /// Bytes and messages this rank sends per step in the halo (u and v of
  /// its halo particles, to each neighbour), and the doubles it gives the
  /// completion's all-gather (without breaks).
  [[nodiscard]] std::size_t halo_bytes_per_step() const;
  [[nodiscard]] int halo_messages_per_step() const;
  [[nodiscard]] std::size_t completion_doubles_per_step(std::size_t walls) const;
  /// One line for the run's setup: the ranks, this rank's bands and particles, its halo.
  [[nodiscard]] std::string describe(std::size_t walls) const;
  /// After the run, on every rank (a reduction): how long the ranks waited
  /// for their halos and spent completing steps, the most of any rank, for
  /// a step loop of `loop_seconds`; one line, for rank 0 to print.
  [[nodiscard]] std::string time_report(double loop_seconds);

 private:
  [[nodiscard]] NodeId node_begin_of(int rank) const;
  /// The halos and broken-flag lists of the slab's boundaries, from `model` (whole or window).
  void find_halos(const LatticeModel& model);
  /// Posts (into requests_) a receive or a send of particles [begin, end) of
  /// each of `fields` from or to `peer`, with tags tag, tag + 1, ...
  void post_nodes(bool receive, std::initializer_list<std::span<Vec2>> fields, NodeId begin, NodeId end, int peer,
                  int tag);
  [[nodiscard]] std::size_t spring_begin_of(int rank) const;
  /// MPI_Isend, its bytes counted in neighbour_bytes_.
  void send(const void* data, int count, MPI_Datatype type, int peer, int tag, MPI_Request& request);

  MPI_Comm comm_;
  int rank_ = 0, size_ = 1;
  std::size_t bands_ = 0;
  std::vector<std::size_t> first_;  ///< per rank, then bands
  std::vector<NodeId> node_begin_;  ///< the schedule's
  std::vector<std::size_t> spring_begin_;
  BoundaryHalo below_, above_;  ///< of this rank's lower and upper boundaries, in its own ids
  NodeId node_offset_ = 0;
  bool window_ = false;
  std::size_t spring_offset_ = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> whole_springs_;  ///< a window's; empty: the whole's
  std::vector<std::size_t> whole_springs_before_;                       ///< the window's springs before each range
  std::vector<NodeId> watched_;
  std::vector<Vec2> watched_u_;
  std::vector<MPI_Request> requests_;
  std::vector<double> send_, receive_;
  /// The springs inside an edge band (mine: to send; the neighbour's: to
  /// receive) that the triangles of the crossing between them read, below and above.
  std::vector<SpringId> flags_to_below_, flags_from_below_, flags_to_above_, flags_from_above_;
  std::vector<std::uint8_t> flags_out_below_, flags_in_below_, flags_out_above_, flags_in_above_;
  std::span<std::uint8_t> broken_;  ///< where the received flags go (finish_halo)
  /// With the indexed pass: the slots received [first, second), whose springs' flags follow them.
  std::span<std::uint8_t> broken_slot_;
  const IndexedSprings* indexed_ = nullptr;
  std::vector<std::pair<std::size_t, std::size_t>> slots_in_;
  std::vector<int> counts_, displacements_;
  double halo_wait_s_ = 0.0, completion_s_ = 0.0;  ///< this rank's, so far
  /// What this rank has sent its neighbours (halos, regions, flags), and in how many exchanges (steps).
  std::uint64_t neighbour_bytes_ = 0, halo_rounds_ = 0;
  // The FEM: this rank's elements, and the particles whose u it sends to and
  // receives from the neighbours below and above.
  std::vector<std::uint32_t> elements_;
  std::vector<NodeId> send_below_, receive_below_, send_above_, receive_above_;
  std::vector<double> element_out_below_, element_out_above_, element_in_below_, element_in_above_;
};

}  // namespace latdem::mpi
