#include "latdem_io/run/ranks.hpp"

namespace latdem::io {

LoadedCheckpoint Ranks::load_checkpoint(const std::filesystem::path& dir, std::uint64_t case_hash,
                                        const BuiltCase&) const {
  return load_newest_checkpoint(dir, case_hash);
}

std::string Ranks::distribute(const CaseSpec&, BuiltCase&, RunOptions&) {
  return {};
}

void Ranks::prepare_output_dir(const std::filesystem::path& dir) const {
  io::prepare_output_dir(dir);
}

std::string Ranks::time_report(const nlohmann::json&) {
  return {};
}

}  // namespace latdem::io
