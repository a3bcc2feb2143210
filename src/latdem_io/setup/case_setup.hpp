#pragma once
// From a checked case to the objects the engine runs: the lattice, its node
// sets, the DEM model, walls, loads, probes and the time step. Problems that
// need the lattice to see (an empty node set, a dt above the stability bound,
// a lattice too big for memory) are reported here, still as CaseError.
#include <bit>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "latdem/dem/simulation.hpp"
#include "latdem/lattice/hex_plate.hpp"
#include "latdem_io/case/case_spec.hpp"
#include "latdem_io/output/whole_lattice.hpp"

namespace latdem::io {

struct Probe {
  std::string name;
  NodeId node = 0;  ///< the whole lattice's id
  Vec2 position;    ///< its reference position, m
};

/// What one MPI rank built of a lattice it does not hold whole
/// (build_case_window): its window, the slab it steps and the rows of its
/// neighbours its crossings read, numbered from 0.
struct CaseWindow {
  NodeId node_begin = 0;                      ///< the whole lattice's id of the window's particle 0
  BandSchedule whole_schedule;                ///< the whole lattice's bands, in its ids
  std::vector<std::uint64_t> wall_particles;  ///< each wall's particles in the whole lattice
  /// The whole lattice's ids of the window's springs, in ranges [first,
  /// second) in the window's order: its springs from the row below its slab
  /// to its slab's top row are one range, its top row's ones each.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> springs;
  /// The whole plate, row by row without building it (its holes' rows built once).
  std::shared_ptr<const HexPlate> plate;
  /// The whole lattice where it is not the hex plate (random, meshed,
  /// clipped...), on the rank that writes the break log and the crack record
  /// (rank 0) of a case that breaks; null on the others and on the plate.
  std::shared_ptr<const Triangulation> lattice;
  /// The whole lattice's springs its slits cut (started broken), ascending.
  std::vector<std::uint64_t> initially_broken;
};

struct BuiltCase {
  /// The lattice (any: hex, random, clipped, meshed), or with a window the
  /// rows of it this rank holds.
  Triangulation lattice;
  /// The regular lattice's rows (a window's: the rows it holds), the fast
  /// path of spring runs and bands; none on any other lattice.
  std::optional<HexRows> hex_rows;
  /// L, m: the regular lattice's spacing, or the mean spacing of any other
  /// (lattice.spacing; a mesh's mean edge): what tolerances, calibrations
  /// and the crack front's reach scale with.
  double spacing = 0.0;
  LatticeCounts counts;  ///< of the whole lattice
  std::optional<CaseWindow> window;
  std::map<std::string, NodeSet> node_sets;
  SimulationSetup setup;
  std::vector<Probe> probes;
  double dt_bound = 0.0;      ///< s, the stability bound of the lattice
  std::string dt_bound_from;  ///< what gave it (stability.hpp's bounds, top_frequency.hpp's estimate)
  /// solver = "static": the equilibrium at the end time (static_equilibrium.hpp),
  /// solved here so that walls that leave the lattice free are refused before a run writes anything.
  std::vector<Vec2> static_displacement;
  double static_solve_seconds = 0.0;  ///< the wall time that solve took, s
  /// solver = "static": the time its walls and loads are taken at (steps x dt), s.
  double static_end_time = 0.0;
  /// The steps a run plans; with solver = "static" and [fracture], its events
  /// (one break each): at most stop.breaks, or the springs.
  std::int64_t steps = 0;
  std::int64_t history_every = 1;   ///< steps between history rows
  std::int64_t snapshot_every = 0;  ///< steps between VTU snapshots; 0 = first and last only
  /// What the user should know before trusting the results (a lattice whose
  /// Poisson's ratio is not the material's), one sentence each.
  std::vector<std::string> notices;
};

/// The notice for a single-spring model given a Poisson's ratio its lattice
/// cannot have, naming the lattice's real E and nu and the models that honour
/// the material's (empty when there is nothing to say).
std::optional<std::string> spring_model_notice(SpringModel model, const Material& material);

/// The bytes this process may hold: the machine's memory, or less where
/// ulimit -v or a cgroup's memory.max says so (0: unknown).
std::uint64_t usable_memory_bytes();

BuiltCase build_case(const CaseSpec& spec);

/// What `built` knows of the whole lattice's geometry for the fracture
/// records: none needed on the whole lattice; on a window its plate, or
/// (rank 0 of a case that breaks) the whole triangulation.
WholeLattice whole_lattice(const BuiltCase& built);

/// Why `spec` cannot be built a window per MPI rank (build_case_window), or
/// nothing when it can: so far the DEM on the rectangular hex plate, with
/// its defects, breaking or not.
std::optional<std::string> window_build_refusal(const CaseSpec& spec);

/// What the window build asks of the ranks: every rank calls each at the same points.
struct RankReductions {
  int rank = 0, ranks = 1;
  std::function<double(double)> max;
  std::function<std::uint64_t(std::uint64_t)> min;
  std::function<std::uint64_t(std::uint64_t)> sum;
  /// The sum over the ranks below this one (0 on rank 0).
  std::function<std::uint64_t(std::uint64_t)> sum_below;
  /// The text `root` has, on every rank.
  std::function<std::string(const std::string&, int root)> broadcast;
  /// Every rank's `mine`, in rank order, into `all` on every rank.
  std::function<void(std::span<const double> mine, std::vector<double>& all)> all_gather;
};

/// Runs `work` on every rank; if it throws a CaseError on any, every rank
/// throws the lowest such rank's (a rank that finds bad input the others do
/// not see, and they, refuse it alike). Every rank calls it at the same point.
void agreed_over_ranks(const RankReductions& over, const std::function<void()>& work);

/// Where a case part (parts/: walls, loads, initial velocities) is set up:
/// the whole lattice on one process (build_case), or one MPI rank's window
/// of it (build_case_window). A part's setup is written once, against this;
/// what differs between the two is here: how many of a node set's particles
/// the whole lattice holds, how a check that may throw is agreed on, and
/// the window's ranks and its record of the whole lattice.
struct PartSite {
  /// The whole lattice, `into` holding it all.
  PartSite(const CaseSpec& of, BuiltCase& into) : spec(of), built(into) {}
  /// Rank ranks.rank's window, `into` holding its rows, of which it steps
  /// the particles [first, end) (the window's ids).
  PartSite(const CaseSpec& of, BuiltCase& into, const RankReductions& ranks, CaseWindow& record, NodeId first,
           NodeId end)
      : spec(of), built(into), over(&ranks), window(&record), own_begin(first), own_end(end) {}

  const CaseSpec& spec;
  BuiltCase& built;                      ///< the lattice, its node sets and the setup the parts add to
  const RankReductions* over = nullptr;  ///< the window's ranks; null on the whole lattice
  CaseWindow* window = nullptr;          ///< what the window holds of the whole lattice; null on the whole lattice
  /// The particles this process steps, in its lattice's ids: on the whole lattice all of them.
  NodeId own_begin = 0, own_end = 0xffffffffu;

  [[nodiscard]] bool owns(NodeId n) const { return n >= own_begin && n < own_end; }
  /// How many of `set`'s particles the whole lattice holds: on a window each
  /// rank counts its own (every rank calls it at the same point).
  [[nodiscard]] std::uint64_t whole_size(const NodeSet& set) const;
  /// Node set `name`, given at `origin`: refused when the whole lattice holds
  /// none of its particles.
  [[nodiscard]] const NodeSet& used(const std::string& name, const KeyOrigin& origin) const;
  /// Runs `check`: on a window by agreed_over_ranks, so that every rank
  /// throws the same CaseError if it throws on any.
  void agreed(const std::function<void()>& check) const;
};

/// The boundary of the case's shape at the lattice's resolution: its
/// [domain], or [plate]'s rectangle (a lattice part clips or meshes it).
DomainBoundary case_domain_boundary(const CaseSpec& spec);

/// Refuses a lattice of about `nodes` particles that would not fit in memory
/// (a lattice part's estimate, before it builds the lattice).
void require_memory_for(std::uint64_t nodes, const CaseSpec& spec);

/// The value of the one rank that `holds` it, on every rank, bit for bit
/// (NaN and -0 too): the others give all ones, which no value's bits are,
/// and `min` (a minimum over the ranks of 64-bit integers) keeps the holder's.
template <typename Min>
double from_holder(Min&& min, bool holds, double value) {
  return std::bit_cast<double>(min(holds ? std::bit_cast<std::uint64_t>(value) : ~std::uint64_t{0}));
}

/// Which ranks of an irregular lattice's breaking case keep the whole
/// triangulation (CaseWindow::lattice) to place breaks: rank 0, which
/// writes the records, or every rank (the Python module, whose every rank
/// returns the breaks and the summary).
enum class BreakPlaces { rank_zero, every_rank };

/// The case as this rank of `over_ranks` holds it: on the hex plate the rows
/// of its slab of the bands and one row of each neighbour's, built alone,
/// never the whole lattice; on any other lattice its window of the whole
/// triangulation, which it builds first and lets go. The model is the whole
/// model's window (model_window.hpp) bit for bit, walls and initial
/// velocities hold the window's particles, probes the whole lattice's
/// nearest particles, and dt the whole lattice's. Bad input is refused on
/// every rank with the same CaseError.
BuiltCase build_case_window(const CaseSpec& spec, const RankReductions& over_ranks,
                            BreakPlaces places = BreakPlaces::rank_zero);

}  // namespace latdem::io
