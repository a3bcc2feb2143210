#include "latdem_io/history_csv.hpp"

#include <fmt/format.h>
#include <stdexcept>

namespace latdem::io {

HistoryCsv::HistoryCsv(const std::filesystem::path& path, std::vector<std::string> columns)
    : path_(path), columns_(columns.size()) {
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
  const std::string header = fmt::format("{}\n", fmt::join(columns, ","));
  if (std::fputs(header.c_str(), file_) < 0) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

HistoryCsv::~HistoryCsv() {
  if (file_ != nullptr) std::fclose(file_);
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
    throw std::runtime_error(fmt::format("cannot write {}", path_.string()));
  }
}

}  // namespace latdem::io
