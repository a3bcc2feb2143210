// Files written whole or not at all: what a user had at the path stays until
// the new file is complete, a failure leaves no temporary behind and names
// the path and the cause.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "latdem_io/atomic_file.hpp"
#include "support/cli.hpp"

using namespace latdem::io;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  latdem::test::TempDir dir("atomic");
  const fs::path path = dir.path() / "summary.json";
  write_file_atomically(path, std::string_view("{\"steps\": 1}\n"));
  EXPECT_EQ(read(path), "{\"steps\": 1}\n");
  write_file_atomically(path, std::string_view("second"), Durability::synced);
  EXPECT_EQ(read(path), "second");
  EXPECT_FALSE(fs::exists(dir.path() / "summary.json.tmp"));
}

TEST(AtomicFile, AWriterThatFailsHalfWayLeavesTheOldFileAndNoTemporary) {
  latdem::test::TempDir dir("atomic");
  const fs::path path = dir.path() / "particles.vtu";
  write_file_atomically(path, std::string_view("the user's file"));
  EXPECT_THROW(write_file_atomically(path,
                                     [](std::ostream& out) {
                                       out << "half of a new file";
                                       throw std::runtime_error("disk gone");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read(path), "the user's file");
  EXPECT_FALSE(fs::exists(dir.path() / "particles.vtu.tmp"));
}

TEST(AtomicFile, AFolderThatCannotBeWrittenIsNamedWithTheCause) {
  latdem::test::TempDir dir("atomic");
  const fs::path path = dir.path() / "no-such-folder" / "summary.json";
  try {
    write_file_atomically(path, std::string_view("x"));
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}
