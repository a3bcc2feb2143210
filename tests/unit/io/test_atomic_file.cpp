// Files written whole or not at all: what a user had at the path stays until
// the new file is complete, a failure leaves no temporary behind and names
// the path and the cause.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "latdem_io/output/atomic_file.hpp"
#include "support/cli.hpp"
#include "support/files.hpp"

using latdem::test::read_file;

using namespace latdem::io;
namespace fs = std::filesystem;

TEST(AtomicFile, WritesTheWholeFileAndLeavesNoTemporary) {
  latdem::test::TempDir dir("atomic");
  const fs::path path = dir.path() / "summary.json";
  write_file_atomically(path, std::string_view("{\"steps\": 1}\n"));
  EXPECT_EQ(read_file(path), "{\"steps\": 1}\n");
  write_file_atomically(path, std::string_view("second"), Durability::synced);
  EXPECT_EQ(read_file(path), "second");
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
  EXPECT_EQ(read_file(path), "the user's file");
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
