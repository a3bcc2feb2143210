#pragma once
// Every file latdem writes whole (summary.json, resolved-case.toml, VTU
// snapshots, the PVD index, checkpoints) is written to PATH.tmp and renamed
// over PATH: a reader, or a run killed half-way, never sees half a file, and
// what a user already had at PATH stays until the new file is complete.
#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace latdem::io {

/// How far a written file must have gone before the call returns.
enum class Durability {
  ordinary,  ///< in the page cache: enough for results
  synced,    ///< data and folder entry on disk (fsync): a checkpoint must survive a power cut
};

/// Writes `bytes` to `path` atomically. On any failure the temporary is
/// removed and std::runtime_error names the path and the cause (errno's text:
/// no space left, permission, ...).
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes,
                           Durability durability = Durability::ordinary);

/// The same for a file produced by streaming into `write` (large VTU files).
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                           Durability durability = Durability::ordinary);

}  // namespace latdem::io
