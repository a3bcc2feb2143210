// Checkpoints through the real command: a fracture run with random
// strengths, killed with SIGKILL at random moments (often in the middle of a
// checkpoint write) and resumed each time, ends bitwise as the run that was
// never interrupted; SIGTERM stops it cleanly; corrupt, truncated,
// future-version and foreign checkpoints are refused; a write failure keeps
// the last good checkpoint; a blow-up stops with status 3.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "latdem_io/run/checkpoint.hpp"
#include "support/cli.hpp"
#include "support/files.hpp"

using latdem::test::read_file;

extern char** environ;
namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kCase = {LATDEM_SOURCE_DIR "/cases/plate-fracture-heterogeneous.toml",
                                        "--set",
                                        "lattice.subdivisions=60",
                                        "--set",
                                        "lattice.rows=19",
                                        "--set",
                                        "defects[0].radius=0.0167",
                                        "--set",
                                        "defects[0].centre=[0.2,0.0519615]",
                                        "--set",
                                        "fracture.strength=40e6",
                                        "--set",
                                        "fracture.standard_deviation=4e6",
                                        "--set",
                                        "time.end_time=2.5e-3",
                                        "--set",
                                        "time.safety=0.1",
                                        "--set",
                                        "output.snapshot_interval=5e-4",
                                        "-q"};

pid_t spawn_latdem(std::vector<std::string> args) {
  args.insert(args.begin(), LATDEM_BINARY);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, LATDEM_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int wait_for(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1);
}

std::vector<std::string> run_args(const fs::path& out) {
  std::vector<std::string> a = {"run"};
  a.insert(a.end(), kCase.begin(), kCase.end());
  a.insert(a.end(), {"--out", out.string()});
  return a;
}

/// Whether a run in `out` has finished writing a checkpoint. A kill can
/// land after the folder exists and before the first is complete: a resume
/// would then find none, so the run starts afresh instead.
bool has_checkpoint(const fs::path& out) {
  return !latdem::io::checkpoint_files(out / "checkpoints").empty();
}

void expect_same_results(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(read_file(a / "history.csv"), read_file(b / "history.csv"));
  EXPECT_EQ(read_file(a / "breaks.csv"), read_file(b / "breaks.csv"));
  EXPECT_EQ(read_file(a / "particles.pvd"), read_file(b / "particles.pvd"));
  const auto sa = nlohmann::json::parse(read_file(a / "summary.json"));
  const auto sb = nlohmann::json::parse(read_file(b / "summary.json"));
  for (const char* key : {"probes", "walls", "fracture", "energy", "steps", "status"})
    EXPECT_EQ(sa[key], sb[key]) << key;
}

}  // namespace

class Checkpoints : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new latdem::test::TempDir("checkpoints");
    const auto t0 = std::chrono::steady_clock::now();
    reference_status_ = wait_for(spawn_latdem(run_args(reference())));
    reference_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  static void TearDownTestSuite() { delete tmp_; }
  static fs::path reference() { return tmp_->path() / "reference"; }
  static latdem::test::TempDir* tmp_;
  static int reference_status_;
  static double reference_ms_;  ///< the uninterrupted run's wall time on this machine, now
};
latdem::test::TempDir* Checkpoints::tmp_ = nullptr;
int Checkpoints::reference_status_ = -1;
double Checkpoints::reference_ms_ = 0.0;

TEST_F(Checkpoints, TwelveKillNinesAtRandomMomentsThenResumesEndBitwiseAsTheUninterruptedRun) {
  ASSERT_EQ(reference_status_, 0);
  ASSERT_GT(nlohmann::json::parse(read_file(reference() / "summary.json"))["fracture"]["broken_springs"].get<int>(),
            100);
  const fs::path out = tmp_->path() / "killed";
  std::mt19937 gen(20071207);
  // Kills 20 ms to a sixth of the whole run's time after each start: twelve
  // of them then take about the run's time, less each start's (reading the
  // case, building, loading the checkpoint), so the run is still going at the
  // twelfth on a fast machine as on a slow or busy one (fixed delays of
  // 20-160 ms let a quiet machine finish it after nine).
  std::uniform_int_distribution<int> delay_ms(20, std::max(40, static_cast<int>(reference_ms_ / 6.0)));
  // Checkpoints every 40 steps: writes are frequent, so many kills land inside one.
  std::vector<std::string> first = run_args(out);
  first.insert(first.end(), {"--checkpoint-every", "40"});
  const std::vector<std::string> again = {"run", "--resume", out.string(), "-q", "--checkpoint-every", "40"};
  int kills = 0, finished_early = 0;
  for (int attempt = 0; kills < 12 && attempt < 40; ++attempt) {
    const pid_t pid = spawn_latdem(attempt == 0 || !has_checkpoint(out) ? first : again);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(gen)));
    if (kill(pid, SIGKILL) == 0) {
      const int status = wait_for(pid);
      if (status == 128 + SIGKILL) ++kills;
      if (status == 0) ++finished_early;
      if (status != 0 && status != 128 + SIGKILL) FAIL() << "unexpected exit " << status;
    }
    if (fs::exists(out / "summary.json")) break;  // it got to the end between kills
  }
  RecordProperty("kills", kills);
  EXPECT_GE(kills, 10);
  if (!fs::exists(out / "summary.json") ||
      nlohmann::json::parse(read_file(out / "summary.json"))["status"] != "completed") {
    ASSERT_EQ(wait_for(spawn_latdem(has_checkpoint(out) ? again : first)), 0);
  }
  expect_same_results(reference(), out);
}

TEST_F(Checkpoints, SigtermWritesACheckpointExitsZeroAndTheRunResumes) {
  const fs::path out = tmp_->path() / "sigterm";
  const pid_t pid = spawn_latdem(run_args(out));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(wait_for(pid), 0);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  const auto s = nlohmann::json::parse(read_file(out / "summary.json"));
  ASSERT_EQ(s["status"], "interrupted");
  EXPECT_TRUE(fs::exists(out / "checkpoints"));
  EXPECT_EQ(wait_for(spawn_latdem({"run", "--resume", out.string(), "-q"})), 0);
  expect_same_results(reference(), out);
}

TEST_F(Checkpoints, CorruptTruncatedFutureAndForeignCheckpointsAreRefused) {
  const fs::path out = tmp_->path() / "damaged";
  std::vector<std::string> args = run_args(out);
  args.insert(args.end(), {"--checkpoint-every", "3000"});
  const pid_t pid = spawn_latdem(args);
  ASSERT_EQ(wait_for(pid), 0);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(out / "checkpoints")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_EQ(files.size(), 2u);  // the newest two are kept
  const std::string good_new = read_file(files[1]), good_old = read_file(files[0]);
  const auto resume = [&] { return latdem::test::run_latdem("run --resume '" + out.string() + "' -q"); };
  const auto write = [](const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; };

  // A flipped byte in the newest: its checksum fails, the older one is used.
  std::string flipped = good_new;
  flipped[flipped.size() / 2] ^= 0x40;
  write(files[1], flipped);
  auto r = resume();
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("latdem: notice: skipped"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("checksum"), std::string::npos) << r.output;
  // -q's one line says how many steps this run ran, and from where.
  EXPECT_NE(r.output.find(" steps (6001 to "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resumed from step 6000)"), std::string::npos) << r.output;
  expect_same_results(reference(), out);

  // Both unusable: truncated, and from a future format version.
  write(files[1], good_new.substr(0, good_new.size() - 100));
  std::string future = good_old;
  future[8] = 99;  // the version field follows the 8-byte magic
  write(files[0], future);
  r = resume();
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("format version 99"), std::string::npos) << r.output;

  // Good files again, but the case was edited after the run started.
  write(files[1], good_new);
  write(files[0], good_old);
  std::string resolved = read_file(out / "resolved-case.toml");
  resolved.replace(resolved.find("strength = "), 11, "strength = 1");
  write(out / "resolved-case.toml", resolved);
  r = resume();
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("another case"), std::string::npos) << r.output;
}

TEST_F(Checkpoints, AWriteFailureIsAClearErrorAndKeepsTheLastGoodCheckpoint) {
  // A file size limit makes writes fail as a full disk does (EFBIG instead of ENOSPC).
  const fs::path out = tmp_->path() / "full";
  std::string command = "trap '' XFSZ; ulimit -f 300; exec '" + std::string(LATDEM_BINARY) + "' run";
  for (const auto& a : kCase) command += " '" + a + "'";
  command += " --set output.vtu=false --out '" + out.string() + "' --checkpoint-every 200 2>&1";
  FILE* p = popen(("cd '" + std::string(LATDEM_SOURCE_DIR) + "' && sh -c \"" + command + "\"").c_str(), "r");
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) output += buf;
  const int status = pclose(p);
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("cannot "), std::string::npos) << output;
  EXPECT_NE(output.find("File too large"), std::string::npos) << output;
  // The last checkpoint that was written whole still resumes the run to its end.
  ASSERT_TRUE(fs::exists(out / "checkpoints"));
  for (const auto& e : fs::directory_iterator(out / "checkpoints")) EXPECT_NE(e.path().extension(), ".tmp");
  const auto r = latdem::test::run_latdem("run --resume '" + out.string() + "' -q");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  const fs::path a = reference(), b = out;
  EXPECT_EQ(read_file(a / "history.csv"), read_file(b / "history.csv"));
  EXPECT_EQ(read_file(a / "breaks.csv"), read_file(b / "breaks.csv"));
}

TEST(BlowUp, ARunThatLeavesThePlateStopsWithStatusThreeAndValidRows) {
  latdem::test::TempDir tmp("blowup");
  // A wall flung at 1e5 m/s toward 100 m: after 0.5 ms it is far outside any plate.
  const auto r = latdem::test::run_latdem(
      "run cases/plate-elastic.toml --set lattice.subdivisions=24 -q --set time.steps=20000 "
      "--set 'walls[1].ux={ velocity = 1.0e5, end_displacement = 100.0 }' --out '" +
          (tmp.path() / "out").string() + "'",
      LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 3) << r.output;
  EXPECT_NE(r.output.find("blew up at step"), std::string::npos) << r.output;
  const auto j = nlohmann::json::parse(read_file(tmp.path() / "out" / "blowup.json"));
  EXPECT_EQ(j["status"], "blew_up");
  EXPECT_GT(j["step"].get<int>(), 0);
  std::ifstream h(tmp.path() / "out" / "history.csv");
  std::string line;
  std::getline(h, line);
  int rows = 0;
  while (std::getline(h, line)) {
    ++rows;
    EXPECT_EQ(line.find("nan"), std::string::npos) << line;
    EXPECT_EQ(line.find("inf"), std::string::npos) << line;
  }
  EXPECT_GT(rows, 1);
}

TEST(SequentiallyLinearCheckpoints, AreRefusedByNameBeforeTheFolderIsTouched) {
  // A sequentially linear analysis keeps its factorisation, not a checkpoint:
  // asking for checkpoints is an input error, and nothing is written.
  latdem::test::TempDir tmp("sla-checkpoint");
  const fs::path out = tmp.path() / "out";
  const auto r = latdem::test::run_latdem(
      "run cases/notched-beam-3pb-fracture.toml --set solver=static --set time.damping=0 --set stop.breaks=3 "
      "--checkpoint-every 2 -q --out '" +
          out.string() + "'",
      LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("--checkpoint-every"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sequentially linear analysis"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written";
}
