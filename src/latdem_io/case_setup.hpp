#pragma once
// From a checked case to the objects the engine runs: the lattice, its node
// sets, the DEM model, walls, loads, probes and the time step. Problems that
// need the lattice to see (an empty node set, a dt above the stability bound,
// a lattice too big for memory) are reported here, still as CaseError.
#include <cstdint>
#include <map>

#include "latdem/dem/simulation.hpp"
#include "latdem_io/case_spec.hpp"

namespace latdem::io {

struct Probe {
  std::string name;
  NodeId node = 0;
};

struct BuiltCase {
  HexLattice lattice;
  std::map<std::string, NodeSet> node_sets;
  SimulationSetup setup;
  std::vector<Probe> probes;
  double dt_bound = 0.0;  ///< s, the stability bound of the lattice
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

/// Bytes a run of this lattice holds in memory (approximate, for refusing
/// lattices too big for this machine before allocating them).
std::uint64_t estimated_memory_bytes(const LatticeCounts& counts);

BuiltCase build_case(const CaseSpec& spec);

}  // namespace latdem::io
