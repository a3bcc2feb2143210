// The result folder a run prepares (run_case.hpp, prepare_output_dir): a
// folder a latdem run wrote is cleared and taken again, even where a run
// was killed while it cleared it or before it wrote its marker; a folder
// with anything a user may have made in it is refused, and that file stays.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "latdem_io/case/case_error.hpp"
#include "latdem_io/run/run_case.hpp"
#include "support/cli.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;

namespace {

void touch(const fs::path& p, const std::string& text = "x") {
  std::ofstream(p) << text;
}

}  // namespace

TEST(OutputFolder, AFolderALatdemRunWroteIsClearedAndTakenAgain) {
  latdem::test::TempDir dir("out-folder");
  const fs::path out = dir.path() / "run";
  fs::create_directories(out / "checkpoints");
  touch(out / "resolved-case.toml");
  touch(out / "history.csv");
  touch(out / "checkpoints" / "checkpoint-000000000040.lck");
  latdem::io::prepare_output_dir(out);
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(OutputFolder, WhatARunKilledWhilePreparingTheFolderLeavesIsTakenAgain) {
  // Killed after the clearing took the marker, or while writing the marker
  // anew: the write probe and temporaries of latdem's own files are left.
  latdem::test::TempDir dir("out-folder");
  for (const char* left : {".latdem-write-test", "resolved-case.toml.tmp", "history.csv.tmp"}) {
    const fs::path out = dir.path() / left;
    fs::create_directories(out);
    touch(out / left);
    EXPECT_NO_THROW(latdem::io::prepare_output_dir(out)) << left;
    EXPECT_TRUE(fs::is_empty(out)) << left;
  }
}

TEST(OutputFolder, AFolderWithAUsersFileAndNoMarkerIsRefusedAndKeepsIt) {
  latdem::test::TempDir dir("out-folder");
  for (const char* users : {"notes.txt", "history.csv", "checkpoints"}) {
    const fs::path out = dir.path() / (std::string("with-") + users);
    fs::create_directories(out);
    touch(out / users, "the user's");
    touch(out / ".latdem-write-test");
    EXPECT_THROW(latdem::io::prepare_output_dir(out), latdem::io::CaseError) << users;
    EXPECT_EQ(latdem::test::read_file(out / users), "the user's") << users;
  }
}
