#pragma once
// The names of what a run writes in its result folder, said once: the
// writers name their files by these, prepare_output_dir refuses to mix a
// new run with another's files by the list, and docs/case-files.md's table
// of outputs (held to the program by tests/docs) describes each.
#include <array>
#include <string_view>

namespace latdem::io::output_files {

inline constexpr std::string_view history = "history.csv";
inline constexpr std::string_view summary = "summary.json";
/// The case as run; also what marks a folder as a run's result folder.
inline constexpr std::string_view resolved_case = "resolved-case.toml";
inline constexpr std::string_view particles_series = "particles.pvd";
inline constexpr std::string_view springs_series = "springs.pvd";
inline constexpr std::string_view triangles_series = "triangles.pvd";
/// The folder of the snapshots the .pvd series list.
inline constexpr std::string_view snapshots = "vtu";
inline constexpr std::string_view breaks = "breaks.csv";
inline constexpr std::string_view crack = "crack.csv";
/// Sequentially linear analysis: each event's load factor and walls' displacements.
inline constexpr std::string_view events = "events.csv";
inline constexpr std::string_view particles = "particles.csv";
inline constexpr std::string_view checkpoints = "checkpoints";
inline constexpr std::string_view blowup = "blowup.json";

/// Every name above.
inline constexpr std::array all = {
    history, summary, resolved_case, particles_series, springs_series, triangles_series, snapshots, breaks,
    crack,   events,  particles,     checkpoints,      blowup};

}  // namespace latdem::io::output_files
