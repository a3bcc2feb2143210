#include "latdem_io/output/history_csv.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace latdem::io {

HistoryCsv::HistoryCsv(const std::filesystem::path& path, std::vector<std::string> columns)
    : path_(path), columns_(columns.size()) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  const std::string header = fmt::format("{}\n", fmt::join(columns, ","));
  if (std::fputs(header.c_str(), file_) < 0) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  bytes_ = header.size();
}

HistoryCsv::HistoryCsv(const std::filesystem::path& path, std::size_t columns, std::uint64_t keep_bytes)
    : path_(path), columns_(columns), bytes_(keep_bytes) {
  std::error_code ec;
  if (std::filesystem::file_size(path, ec) < keep_bytes || ec) {
    throw std::runtime_error(fmt::format("{} is shorter than at the checkpoint", path.string()));
  }
  std::filesystem::resize_file(path, keep_bytes);
  file_ = std::fopen(path.c_str(), "a");
  if (file_ == nullptr) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

HistoryCsv::~HistoryCsv() {
  if (file_ != nullptr) std::fclose(file_);
}

void HistoryCsv::sync() {
  if (std::fflush(file_) != 0 || ::fsync(::fileno(file_)) != 0) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
}

void HistoryCsv::write_row(const std::vector<double>& values) {
  if (values.size() != columns_) throw std::logic_error("history row has the wrong number of values");
  line_.clear();
  for (std::size_t k = 0; k < values.size(); ++k) {
    // 17 significant digits: the file round-trips doubles exactly.
    if (k > 0) line_ += ',';
    fmt::format_to(std::back_inserter(line_), "{:.17g}", values[k]);
  }
  line_ += '\n';
  if (std::fputs(line_.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    throw std::runtime_error(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  }
  bytes_ += line_.size();
}

}  // namespace latdem::io
