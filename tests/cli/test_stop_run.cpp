// [stop]: a breaking run ends once its specimen has failed, instead of at an
// end time the user guessed. A tension bar with an edge slit, pulled apart
// at its top: the crack runs from the slit across it and cuts it in two.
// Stopping changes nothing of the physics before the stop (the rows up to
// it are the full run's, bit for bit); at the stop the condition holds (a
// bar in two pieces carries no load; the load has fallen below the fraction
// of its peak; N springs have broken) and the summary says why.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"
#include "support/csv.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;

namespace {

/// 100 x 40 x 10 mm, L = 2 mm (1150 particles), concrete's f_t = 3 MPa on
/// the single spring at nu = 1/3 (where tensile_strength is exact), a slit
/// from the left edge to a fifth of the width at mid-height; the bottom is
/// held and the top pulled up at 50 mm/s to 10 um (2.5 times the
/// elongation at f_t), then held.
constexpr const char* kTensionBar = R"(
[plate]
length = 0.1
height = 0.04
thickness = 0.01
[lattice]
subdivisions = 50
[material]
youngs_modulus = 30e9
poisson_ratio = 0.3333333333333333
density = 2400.0
[time]
dt = "auto"
end_time = 4e-4
[fracture]
tensile_strength = 3e6
[[defects]]
kind = "slit"
from = [-0.001, 0.0201]
to = [0.02, 0.0201]
[[walls]]
name = "bottom"
nodes = "bottom"
ux = "fixed"
uy = "fixed"
[[walls]]
name = "top"
nodes = "top"
ux = "fixed"
uy = { velocity = 0.05, end_displacement = 1e-5 }
[output]
vtu = false
history_interval = 1e-6
)";

struct BarRun {
  int exit_status = -1;
  std::string output;
  nlohmann::json summary;
  std::vector<std::vector<std::string>> history;
};

BarRun run_bar(const fs::path& dir, const std::string& stop_table, const std::string& sets = "",
               bool breakable = true) {
  const fs::path case_file = dir / "bar.toml";
  std::string text = kTensionBar;
  if (!breakable) text.erase(text.find("[fracture]"), std::string("[fracture]\ntensile_strength = 3e6\n").size());
  std::ofstream(case_file) << text << stop_table;
  const fs::path out = dir / "out";
  BarRun r;
  const auto result = latdem::test::run_latdem(
      fmt::format("run '{}' --out '{}' -q --threads 1 {}", case_file.string(), out.string(), sets));
  r.exit_status = result.exit_status;
  r.output = result.output;
  if (r.exit_status == 0) {
    std::ifstream in(out / "summary.json");
    r.summary = nlohmann::json::parse(in);
    r.history = latdem::test::read_csv_rows(out / "history.csv");
  }
  return r;
}

std::size_t column(const BarRun& r, const std::string& name) {
  const auto& head = r.history.front();
  return static_cast<std::size_t>(std::find(head.begin(), head.end(), name) - head.begin());
}

/// The full run (no [stop]) and one stopped run: every row the stopped
/// one wrote before its last is the full run's, to the byte.
void expect_same_rows_until_the_stop(const BarRun& full, const BarRun& stopped) {
  ASSERT_LT(stopped.history.size(), full.history.size()) << "the stopped run ends early";
  for (std::size_t k = 0; k + 1 < stopped.history.size(); ++k) ASSERT_EQ(stopped.history[k], full.history[k]) << k;
}

double value(const BarRun& r, std::size_t row, const std::string& name) {
  return std::stod(r.history[row][column(r, name)]);
}

class StopRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new latdem::test::TempDir("stop-full");
    full_ = new BarRun(run_bar(dir_->path(), ""));
  }
  static void TearDownTestSuite() {
    delete full_;
    delete dir_;
  }
  static latdem::test::TempDir* dir_;
  static BarRun* full_;
};
latdem::test::TempDir* StopRun::dir_ = nullptr;
BarRun* StopRun::full_ = nullptr;

}  // namespace

TEST_F(StopRun, TheFullRunCutsTheBarInTwoAndItsLoadFallsToNothing) {
  ASSERT_EQ(full_->exit_status, 0) << full_->output;
  EXPECT_EQ(full_->summary["status"], "completed");
  EXPECT_TRUE(full_->summary["stop_reason"].is_null());
  const double peak = full_->summary["fracture"]["walls"]["top"]["peak_reaction"].get<double>();
  EXPECT_GT(peak, 0.0);
  const std::size_t last = full_->history.size() - 1;
  EXPECT_LT(std::abs(value(*full_, last, "top_Ry")), 0.02 * peak) << "a bar in two pieces carries no load";
}

TEST_F(StopRun, CrackSpansEndsTheRunWhenTheBarIsInTwoPieces) {
  latdem::test::TempDir tmp("stop-spans");
  const BarRun r = run_bar(tmp.path(), "[stop]\ncrack_spans = true\n");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  ASSERT_EQ(full_->exit_status, 0);
  EXPECT_EQ(r.summary["status"], "stopped");
  EXPECT_NE(r.summary["stop_reason"].get<std::string>().find("span"), std::string::npos);
  EXPECT_NE(r.output.find("stopped at t = "), std::string::npos) << r.output;
  EXPECT_LT(r.summary["end_time"].get<double>(), full_->summary["end_time"].get<double>());
  expect_same_rows_until_the_stop(*full_, r);
  // Cut in two, the top half is free: what the top wall still feels is the
  // top half's own inertia, far below the peak.
  const double peak = r.summary["fracture"]["walls"]["top"]["peak_reaction"].get<double>();
  EXPECT_LT(std::abs(value(r, r.history.size() - 1, "top_Ry")), 0.5 * peak);
  // The last row is the stop's step: the row the stopped run adds.
  EXPECT_EQ(std::stoll(r.history.back()[0]), r.summary["steps"].get<long long>());
}

TEST_F(StopRun, LoadFractionEndsTheRunOnceTheLoadHasFallenBelowItAfterABreak) {
  latdem::test::TempDir tmp("stop-load");
  const BarRun r = run_bar(tmp.path(), "[stop]\nload_fraction = 0.3\n");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "stopped");
  EXPECT_NE(r.summary["stop_reason"].get<std::string>().find("wall top"), std::string::npos)
      << "the default load is the wall that moves";
  expect_same_rows_until_the_stop(*full_, r);
  const double peak = r.summary["fracture"]["walls"]["top"]["peak_reaction"].get<double>();
  const std::size_t last = r.history.size() - 1;
  const double load = std::hypot(value(r, last, "top_Rx"), value(r, last, "top_Ry"));
  EXPECT_LT(load, 0.3 * peak);
  EXPECT_GT(r.summary["fracture"]["breaks"].get<int>(), 0);
  // The post-peak curve down to the stop is kept: the rows between the peak and it.
  const double peak_time = r.summary["fracture"]["walls"]["top"]["peak_time"].get<double>();
  EXPECT_LT(peak_time, r.summary["end_time"].get<double>());
}

TEST_F(StopRun, BreaksEndsTheRunAtTheStepOfTheNthBreak) {
  latdem::test::TempDir tmp("stop-breaks");
  const BarRun r = run_bar(tmp.path(), "[stop]\nbreaks = 5\n");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.summary["status"], "stopped");
  const auto breaks = latdem::test::read_csv_rows(tmp.path() / "out" / "breaks.csv");
  ASSERT_GE(breaks.size(), 6u);  // the header and at least 5
  EXPECT_LT(breaks.size() - 1, full_->summary["fracture"]["breaks"].get<std::size_t>());
  // The 5th break fell in the last step run.
  const double t5 = std::stod(breaks[5][0]), end = r.summary["end_time"].get<double>(), dt = r.summary["dt"];
  EXPECT_LE(t5, end + 1e-12 * end);
  EXPECT_GT(t5, end - 1.5 * dt);
  expect_same_rows_until_the_stop(*full_, r);
}

TEST(StopInput, IsCheckedNamingTheKeyAndNothingIsWritten) {
  latdem::test::TempDir tmp("stop-bad");
  struct Bad {
    std::string stop, sets, expected;
    bool breakable = true;
  };
  for (const Bad& b : std::vector<Bad>{
           {"[stop]\nload_fraction = 1.5\n", "", "stop.load_fraction: must be in (0, 1), got 1.5"},
           {"[stop]\nload_fraction = 0.1\nwall = \"tpo\"\n", "",
            "no wall named 'tpo'; the case's walls: 'bottom', 'top'"},
           {"[stop]\nbreaks = 0\n", "", "stop.breaks: must be >= 1"},
           {"[stop]\ncrack_spans = 1\n", "", "stop.crack_spans"},
           {"[stop]\nbreaks = 3\nload = 0.1\n", "", "unknown key 'load'"},
           {"[stop]\nbreaks = 3\n", "", "has no [fracture]", false},
           {"[stop]\nload_fraction = 0.1\n", "--set 'walls[1].uy=\"fixed\"'", "no wall of the case moves"}}) {
    const BarRun r = run_bar(tmp.path(), b.stop, b.sets, b.breakable);
    EXPECT_EQ(r.exit_status, 2) << b.stop << b.sets << "\n" << r.output;
    EXPECT_NE(r.output.find(b.expected), std::string::npos) << b.stop << b.sets << "\n" << r.output;
    EXPECT_FALSE(fs::exists(tmp.path() / "out")) << b.stop;
  }
}
