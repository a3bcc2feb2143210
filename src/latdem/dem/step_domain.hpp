#pragma once
// What a distributed run gives the fused step (latdem_mpi): the bands this
// process owns, the halo of its two boundaries, and the completion of what
// the other processes computed. Every process calls these at the same points
// of every step, in the same order, so each particle still gets its forces
// in the serial order, and every global sum is an exactly rounded one
// (core/exact_sum.hpp: one reduction, whatever the order): the results are
// bitwise those of one process. The engine itself stays free of
// MPI: one process steps with a SerialDomain (serial_domain.hpp), whose
// sums are its own and whose halos are empty, so the step is written once.
//
// A process steps its bands [first_band, end_band) and the two boundary
// crossings beside them (the one below is computed by both neighbours, each
// for its own particles); it reads the u and v of the neighbours' particles
// those crossings touch (the halo, exchanged after the edge bands' drift
// while the interior forces are computed) and nothing else of theirs. Its
// arrays have the size of the whole lattice, whose other processes' entries
// it never reads, or of its window alone (model_window.hpp): its slab and
// that halo, its particle 0 the whole lattice's node_offset().
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "latdem/core/exact_sum.hpp"
#include "latdem/core/vec2.hpp"
#include "latdem/dem/indexed_springs.hpp"
#include "latdem/dem/lattice_forces.hpp"

namespace latdem {

class StepDomain {
 public:
  virtual ~StepDomain() = default;
  /// This process's place among the processes, and their number.
  [[nodiscard]] virtual int rank() const = 0;
  [[nodiscard]] virtual int ranks() const = 0;
  /// The particles process `rank` owns, [first, second): its bands'. A
  /// spring or triangle is the owner's of its lowest particle, which is where
  /// the output pieces and checkpoints put it (its state is current there).
  [[nodiscard]] virtual std::pair<NodeId, NodeId> owned_nodes(int rank) const = 0;
  /// The springs of those particles, [first, second) (springs are node-major).
  [[nodiscard]] virtual std::pair<std::size_t, std::size_t> owned_springs(int rank) const = 0;
  /// The whole lattice's ids of this process's particle 0 and of its first
  /// own spring less its index here: its ids are the whole's less these.
  [[nodiscard]] virtual NodeId node_offset() const { return 0; }
  [[nodiscard]] virtual std::size_t spring_offset() const { return 0; }
  /// Whether this process holds only its window of the lattice (its arrays
  /// are the window's), not the whole lattice.
  [[nodiscard]] virtual bool holds_window() const { return false; }
  /// This process's id of the whole lattice's spring `whole`, or none where it does not hold it.
  [[nodiscard]] virtual std::optional<std::size_t> local_spring(std::uint64_t whole) const {
    return static_cast<std::size_t>(whole);
  }
  /// The u of watched particle k (the constructor's list) after the last step, m.
  [[nodiscard]] virtual Vec2 watched_displacement(std::size_t k) const = 0;
  /// Returns once every process has called it.
  virtual void barrier() = 0;
  /// The exactly rounded sum of every process's `own` (core/exact_sum.hpp),
  /// on every process: one reduction (log P messages), and the same bits on
  /// any number of processes.
  [[nodiscard]] virtual double exact_sum(const ExactSum& own) = 0;
  /// Terms each computed by one process (zero on the others), made whole on
  /// every process: a term plus zeros is the term, exactly.
  virtual void sum_owned_terms(std::span<double> terms) = 0;
  /// After the step: receives into v and f those the upper neighbour's
  /// particles have now, for the particles its crossing touches (the halo's
  /// upper half), and sends it this process's likewise.
  virtual void exchange_upper_halo(std::span<Vec2> v, std::span<Vec2> f) = 0;
  /// With another internal force law (the FEM's elements, stepped by
  /// passes): the elements with a particle of this process's, ascending,
  /// and the exchange of u for the particles of theirs the neighbours own.
  [[nodiscard]] virtual std::span<const std::uint32_t> elements() const = 0;
  virtual void exchange_element_halo(std::span<Vec2> u) = 0;
  /// After such a step: gives every process the u of the watched particles (watched_displacement).
  virtual void complete_watched(std::span<const Vec2> u) = 0;
  /// Whether any process says so; the largest value; the smallest.
  [[nodiscard]] virtual bool any(bool mine) = 0;
  [[nodiscard]] virtual double max(double mine) = 0;
  [[nodiscard]] virtual std::uint64_t min(std::uint64_t mine) = 0;
  /// Every process's `mine` (of any length), concatenated in rank order, into `all` on every process.
  virtual void gather_all(std::span<const double> mine, std::vector<double>& all) = 0;
  [[nodiscard]] virtual std::size_t first_band() const = 0;
  [[nodiscard]] virtual std::size_t end_band() const = 0;
  /// Starts sending this process's halo nodes' u and v to its neighbours and
  /// receiving theirs into u and v.
  virtual void start_halo(std::span<Vec2> u, std::span<Vec2> v) = 0;
  /// With the indexed pass (an irregular lattice), after the edge bands'
  /// inside passes: starts sending what they measured for the crossings at
  /// this process's edges (IndexedSprings' region parts) and receiving the
  /// neighbours' into `region_h`.
  virtual void start_region_halo(std::span<double> region_h, const IndexedSprings& springs) = 0;
  /// With rupture and triangle terms (area or couplings), after the edge
  /// bands' inside passes: starts sending the broken flags of the springs
  /// inside them that the triangles of the crossing at that edge read
  /// (springs the step may just have broken), and receiving the neighbours'
  /// into `broken`, so that each crossing sees the breaks one process would.
  virtual void start_broken_halo(std::span<std::uint8_t> broken) = 0;
  /// The same for the indexed pass, whose crossings read the broken state
  /// per slot of the springs their region shares with the inside passes
  /// (D_hi and D_lo, indexed_springs.hpp): `broken_slot` is sent and
  /// received, and `broken` follows it.
  virtual void start_broken_slot_halo(std::span<std::uint8_t> broken_slot, std::span<std::uint8_t> broken,
                                      const IndexedSprings& springs) = 0;
  /// Lets the halo's messages move on while the interior is computed (an
  /// MPI library may move a large message only inside its calls).
  virtual void progress() = 0;
  /// Returns when the neighbours' halo (and region and broken halos) has arrived.
  virtual void finish_halo() = 0;
  /// After this process's bands are done: fills the force pass's slots
  /// (inside slots per band, then crossing slots per boundary) and the band
  /// reactions (`stride` entries per band) that other processes own; sums
  /// the load work terms (each owned by one process, zero elsewhere) over
  /// the processes; and gives every process the u of the watched particles
  /// (watched_displacement). The slots' breaks then name their springs by
  /// the whole lattice's ids (this process's own plus spring_offset()), the
  /// break log's ids on every process.
  virtual void complete_step(std::span<ForceWorkspace::Slot> slots, std::span<Vec2> band_reactions, std::size_t stride,
                             std::span<double> load_work_terms, std::span<const Vec2> u) = 0;
};

}  // namespace latdem
