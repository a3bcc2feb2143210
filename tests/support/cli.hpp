#pragma once
// Runs the real latdem binary for end-to-end tests and captures what it says.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace latdem::test {

struct CommandResult {
  int exit_status = -1;
  std::string output;  ///< stdout and stderr together
};

/// Runs `latdem <arguments>` through the shell from `working_dir`.
inline CommandResult run_latdem(const std::string& arguments, const std::filesystem::path& working_dir = {}) {
  std::string command;
  if (!working_dir.empty()) command = "cd '" + working_dir.string() + "' && ";
  command += std::string("'") + LATDEM_BINARY + "' " + arguments + " 2>&1 < /dev/null";
  CommandResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return result;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) result.output += buffer.data();
  const int status = pclose(pipe);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// A fresh, empty folder under the system temp dir, removed when it goes out of scope.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("latdem-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

}  // namespace latdem::test
