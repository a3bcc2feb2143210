#include "latdem_io/output/atomic_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace latdem::io {
namespace {

namespace fs = std::filesystem;

std::string errno_text() {
  return errno != 0 ? std::strerror(errno) : "unknown error";
}

/// Removes the temporary and throws, naming the final path.
[[noreturn]] void fail(const fs::path& tmp, const fs::path& path, const std::string& why) {
  std::error_code ignored;
  fs::remove(tmp, ignored);
  throw std::runtime_error(fmt::format("cannot write '{}': {}", path.string(), why));
}

void sync_file(const fs::path& tmp, const fs::path& path) {
  const int fd = ::open(tmp.c_str(), O_WRONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string why = errno_text();
    if (fd >= 0) ::close(fd);
    fail(tmp, path, "cannot flush it to disk (" + why + ")");
  }
  ::close(fd);
}

/// Renames the finished temporary over the path (and with `synced`, makes
/// the folder's new entry durable too).
void commit(const fs::path& tmp, const fs::path& path, Durability durability) {
  if (durability == Durability::synced) sync_file(tmp, path);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail(tmp, path, "cannot rename its temporary (" + ec.message() + ")");
  if (durability == Durability::synced) {
    const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
      ::fsync(fd);
      ::close(fd);
    }
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::function<void(std::ostream&)>& write,
                           Durability durability) {
  fs::path tmp = path;
  tmp += ".tmp";
  {
    // errno names the cause; iostreams keep it from the failing call on the
    // C libraries latdem uses.
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(tmp, path, "cannot open its temporary (" + errno_text() + ")");
    try {
      write(out);
    } catch (...) {
      out.close();
      std::error_code ignored;
      fs::remove(tmp, ignored);
      throw;
    }
    out.close();
    if (!out) fail(tmp, path, "write failed (" + errno_text() + ")");
  }
  commit(tmp, path, durability);
}

void write_file_atomically(const fs::path& path, std::string_view bytes, Durability durability) {
  write_file_atomically(
      path, [&](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); },
      durability);
}

}  // namespace latdem::io
