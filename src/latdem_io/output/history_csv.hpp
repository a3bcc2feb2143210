#pragma once
// The time-history table: one row per history step, columns named once in
// the header. Written as the run goes, flushed row by row, so a run that
// stops early leaves every row written so far complete.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace latdem::io {

class HistoryCsv {
 public:
  HistoryCsv(const std::filesystem::path& path, std::vector<std::string> columns);
  /// Continues an existing file: cut back to `keep_bytes` (the size it had at
  /// a checkpoint), then appends.
  HistoryCsv(const std::filesystem::path& path, std::size_t columns, std::uint64_t keep_bytes);
  /// Makes what was written durable (fflush + fsync), before a checkpoint records bytes().
  void sync();
  /// Bytes written so far (header included).
  [[nodiscard]] std::uint64_t bytes() const { return bytes_; }
  ~HistoryCsv();
  HistoryCsv(const HistoryCsv&) = delete;
  HistoryCsv& operator=(const HistoryCsv&) = delete;

  /// One value per column, in header order. Throws std::runtime_error on a write error.
  void write_row(const std::vector<double>& values);
  [[nodiscard]] std::size_t column_count() const { return columns_; }

 private:
  std::FILE* file_ = nullptr;
  std::filesystem::path path_;
  std::size_t columns_ = 0;
  std::uint64_t bytes_ = 0;
  std::string line_;
};

}  // namespace latdem::io
