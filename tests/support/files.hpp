#pragma once
// Reading a whole file back, for tests that check what latdem wrote.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace latdem::test {

/// The file's bytes; empty when it cannot be read.
inline std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace latdem::test
