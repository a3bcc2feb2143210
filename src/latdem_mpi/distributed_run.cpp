#include "latdem_mpi/distributed_run.hpp"

#include <fmt/format.h>

#include <optional>
#include <stdexcept>

#include "latdem_io/case/case_error.hpp"
#include "latdem_io/setup/fem_partition.hpp"
#include "latdem_io/setup/memory_estimate.hpp"
#include "latdem_mpi/mpi_domain.hpp"
#include "latdem_mpi/rank_reductions.hpp"

namespace latdem::mpi {

namespace {

/// Below this many particles a rank, a run over MPI ranks is likely slower than one process.
constexpr std::uint64_t kLeastParticlesPerRank = 10000;

}  // namespace

io::BuiltCase DistributedRun::build(const io::CaseSpec& spec) const {
  if (ranks() > 1 && !io::window_build_refusal(spec))
    return io::build_case_window(spec, rank_reductions(MPI_COMM_WORLD), places_);
  return io::build_case(spec);
}

io::LoadedCheckpoint DistributedRun::load_checkpoint(const std::filesystem::path& dir, std::uint64_t case_hash,
                                                     const io::BuiltCase& built) const {
  if (!built.window) return io::Ranks::load_checkpoint(dir, case_hash, built);
  io::CheckpointReading reading{{built.window->node_begin, built.window->node_begin + built.setup.model.node_count()},
                                built.window->springs};
  const auto over = rank_reductions(MPI_COMM_WORLD);
  std::optional<io::LoadedCheckpoint> loaded;
  std::vector<std::string> passed_over;  // by the rank that went furthest back
  for (;;) {
    // A rank that finds no usable checkpoint: every rank gives its reason.
    io::agreed_over_ranks(over, [&] {
      try {
        loaded = io::load_newest_checkpoint(dir, case_hash, reading);
      } catch (const std::runtime_error& e) {
        throw io::CaseError(dir.string(), "", e.what());
      }
    });
    const auto steps = static_cast<std::uint64_t>(loaded->checkpoint.simulation.steps);
    const std::uint64_t oldest = over.min(steps);
    if (session_->all(steps == oldest)) {
      if (!passed_over.empty()) loaded->skipped = passed_over;
      return std::move(*loaded);
    }
    // Every rank then says what the rank that went furthest back passed over, and why.
    const auto root = static_cast<int>(
        over.min(steps == oldest ? static_cast<std::uint64_t>(rank()) : static_cast<std::uint64_t>(ranks())));
    std::string why;
    for (const auto& line : loaded->skipped) why += line + "\n";
    why = over.broadcast(why, root);
    for (std::size_t at = 0, next; (next = why.find('\n', at)) != std::string::npos; at = next + 1)
      passed_over.push_back(why.substr(at, next - at));
    reading.newest_step = static_cast<std::int64_t>(oldest);
  }
}

std::string DistributedRun::distribute(const io::CaseSpec& spec, io::BuiltCase& built, io::RunOptions& options) {
  if (ranks() == 1) return {};
  const std::string where = "mpirun -np " + std::to_string(ranks());
  if (const auto refusal = distributed_step_refusal(built.setup)) throw io::CaseError(where, "", *refusal);
  std::vector<NodeId> probes;
  for (const auto& p : built.probes) probes.push_back(p.node);
  try {
    if (built.setup.internal_forces) {
      // The FEM: its elements are the lattice's triangles (a window's, or the whole's), in slabs of the lattice's
      // bands.
      domain_ = built.window
                    ? std::make_shared<MpiDomain>(MPI_COMM_WORLD, built.window->whole_schedule,
                                                  built.lattice.triangle_nodes, probes, built.window->node_begin)
                    : std::make_shared<MpiDomain>(MPI_COMM_WORLD, io::fem_partition(spec, built),
                                                  built.lattice.triangle_nodes, probes);
    } else if (built.window) {
      domain_ = std::make_shared<MpiDomain>(MPI_COMM_WORLD, built.setup.model, built.window->whole_schedule,
                                            built.window->node_begin, probes, built.window->springs);
    } else {
      domain_ = std::make_shared<MpiDomain>(MPI_COMM_WORLD, built.setup.model, probes);
    }
  } catch (const std::invalid_argument& e) {
    throw io::CaseError(where, "", e.what());
  }
  const auto particles = built.counts.nodes;
  const auto ranks_u64 = static_cast<std::uint64_t>(ranks());
  // Too few particles a rank: each step's halo exchange then costs more than the
  // rank's share of the work (a 1148-particle plate: 5.3 s on 2 ranks, 1.2 s on one).
  if (particles < kLeastParticlesPerRank * ranks_u64)
    built.notices.push_back(
        fmt::format("this case of {} particles will likely run slower on {} ranks than on one process: each rank steps "
                    "about {} particles, and below about {} a rank the halo exchange of every step costs more than the "
                    "work it shares (docs/parallel.md); run it without mpirun, or use --threads",
                    particles, ranks(), particles / ranks_u64, kLeastParticlesPerRank));
  // What each rank holds: its window, or the whole lattice (and why).
  const auto over = rank_reductions(MPI_COMM_WORLD);
  const auto held = static_cast<std::uint64_t>(built.setup.model.node_count());
  const auto most = static_cast<std::uint64_t>(over.max(static_cast<double>(held)));  // exact below 2^53
  // An irregular lattice's windows: every rank built the whole triangulation first, and rank 0 may keep it.
  const auto bytes = built.window && !built.window->plate
                         ? static_cast<std::uint64_t>(over.max(static_cast<double>(
                               io::estimated_window_bytes(held, particles, spec, built.window->lattice != nullptr))))
                         : io::estimated_memory_bytes(most, spec);
  std::string out = fmt::format("mpi         {}\n", domain_->describe(built.setup.walls.size()));
  const auto why = io::window_build_refusal(spec);
  out += built.window
             ? fmt::format(
                   "memory      each rank holds its window: at most {} of the {} particles, about {}{}\n", most,
                   particles, io::memory_words(bytes),
                   built.window->plate ? "" : " at its peak (each built the whole triangulation first, then let it go)")
             : fmt::format(
                   "memory      each rank holds the whole lattice ({} particles): "
                   "windows do not take {} yet\n",
                   particles, why ? *why : std::string("this case"));
  options.domain = domain_;
  options.writes_files = rank() == 0;
  options.agree = [session = session_](bool mine) { return session->agree(mine); };
  return out;
}

void DistributedRun::prepare_output_dir(const std::filesystem::path& dir) const {
  if (ranks() == 1) return io::Ranks::prepare_output_dir(dir);
  io::agreed_over_ranks(rank_reductions(MPI_COMM_WORLD), [&] {
    if (rank() == 0) io::Ranks::prepare_output_dir(dir);
  });
}

std::string DistributedRun::time_report(const nlohmann::json& summary) {
  return domain_ ? domain_->time_report(summary["wall_time_s"].get<double>()) : std::string();
}

}  // namespace latdem::mpi
