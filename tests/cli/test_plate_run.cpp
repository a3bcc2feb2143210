// A reduced Section 4 plate (nx = 24, 7 rows) through the real command: the
// result folder holds what the docs promise, the numbers in it are
// consistent with each other and with energy conservation, and the
// resolved case reruns to the same result.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table read_csv(const fs::path& path) {
  Table t;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.columns.push_back(c);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::vector<double> values;
    for (std::string v; std::getline(row, v, ',');) values.push_back(std::stod(v));
    EXPECT_EQ(values.size(), t.columns.size()) << line;
    t.rows.push_back(values);
  }
  return t;
}

json read_json(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

const char* kReduced = "--set lattice.subdivisions=24 -q";

}  // namespace

class PlateRun : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new latdem::test::TempDir("plate-run");
    const auto r = latdem::test::run_latdem(
        std::string("run cases/plate-elastic.toml ") + kReduced + " --out '" + out().string() + "'", LATDEM_SOURCE_DIR);
    status_ = r.exit_status;
    output_ = r.output;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static fs::path out() { return tmp_->path() / "out"; }
  static latdem::test::TempDir* tmp_;
  static int status_;
  static std::string output_;
};
latdem::test::TempDir* PlateRun::tmp_ = nullptr;
int PlateRun::status_ = -1;
std::string PlateRun::output_;

TEST_F(PlateRun, SucceedsAndPrintsTheCounts) {
  ASSERT_EQ(status_, 0) << output_;
  // 4 rows of 25 + 3 rows of 24 particles; 4*24 + 3*23 + 6*48 springs.
  EXPECT_NE(output_.find("172 particles, 453 springs, 344 degrees of freedom"), std::string::npos) << output_;
  EXPECT_NE(output_.find("stability bound"), std::string::npos);
}

TEST_F(PlateRun, WritesEveryResultFile) {
  for (const char* f : {"history.csv", "summary.json", "resolved-case.toml", "particles.pvd", "springs.pvd"})
    EXPECT_TRUE(fs::exists(out() / f)) << f;
  // Snapshots every 1e-4 s (2204 steps) of 44069: the first, 19 between, the last.
  std::size_t vtu = 0;
  for (const auto& e : fs::directory_iterator(out() / "vtu")) vtu += e.path().extension() == ".vtu";
  EXPECT_EQ(vtu, 2u * 21u);
  std::ifstream pvd(out() / "particles.pvd");
  const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("vtu/particles_000020.vtu"), std::string::npos);
  for (const auto& e : fs::directory_iterator(out())) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}

TEST_F(PlateRun, HistoryHasOneRowPerIntervalAndEnergyIsConserved) {
  const Table h = read_csv(out() / "history.csv");
  // history every 22 steps (1e-6 s / 4.538e-8 s) of 44069: rows 0, 22, ..., 44066, and 44069.
  EXPECT_EQ(h.rows.size(), 2003u + 2u);
  EXPECT_EQ(h.rows.back()[h.column("step")], 44069.0);
  const std::size_t ke = h.column("kinetic_energy"), pe = h.column("elastic_energy"), w = h.column("external_work");
  double worst = 0.0;
  for (const auto& r : h.rows) worst = std::max(worst, std::abs(r[ke] + r[pe] - r[w]));
  // Undamped: kinetic + elastic = work of the walls, to the trapezoidal rule's O(dt^2).
  EXPECT_LT(worst, 1e-6 * h.rows.back()[w]);
  EXPECT_GT(h.rows.back()[w], 0.0);
}

TEST_F(PlateRun, SummaryAgreesWithTheHistory) {
  const json s = read_json(out() / "summary.json");
  const Table h = read_csv(out() / "history.csv");
  EXPECT_EQ(s["lattice"]["particles"], 172);
  EXPECT_EQ(s["lattice"]["degrees_of_freedom"], 344);
  EXPECT_EQ(s["steps"], 44069);
  EXPECT_LT(s["dt"].get<double>(), s["dt_bound"].get<double>());
  const auto& last = h.rows.back();
  EXPECT_DOUBLE_EQ(s["probes"]["E"]["final"]["ux"].get<double>(), last[h.column("E_ux")]);
  EXPECT_DOUBLE_EQ(s["walls"]["AB"]["final_reaction"]["Rx"].get<double>(), last[h.column("AB_Rx")]);
  // The summary's averages use every step; the trapezoid over the history
  // rows (every 22 steps) must come close.
  const std::size_t ux = h.column("E_ux"), t = h.column("time");
  double integral = 0.0;
  for (std::size_t k = 1; k < h.rows.size(); ++k)
    integral += 0.5 * (h.rows[k][t] - h.rows[k - 1][t]) * (h.rows[k][ux] + h.rows[k - 1][ux]);
  const double average = integral / last[t];
  EXPECT_NEAR(average, s["probes"]["E"]["time_average"]["ux"].get<double>(), 1e-3 * std::abs(average));
  // Compression: CD pushes in, E moves toward AB, the plate bulges outward
  // at the top edge, and AB is pushed toward -x.
  EXPECT_LT(last[ux], 0.0);
  EXPECT_GT(last[h.column("E_uy")], 0.0);
  EXPECT_LT(last[h.column("AB_Rx")], 0.0);
}

TEST_F(PlateRun, ResolvedCaseRerunsToTheSameResult) {
  const fs::path again = tmp_->path() / "again";
  const auto r = latdem::test::run_latdem("run '" + (out() / "resolved-case.toml").string() + "' -q --out '" +
                                          again.string() + "'");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const json a = read_json(out() / "summary.json"), b = read_json(again / "summary.json");
  EXPECT_EQ(a["probes"], b["probes"]);
  EXPECT_EQ(a["walls"], b["walls"]);
  EXPECT_EQ(a["steps"], b["steps"]);
}

TEST_F(PlateRun, ASecondRunReplacesAnEarlierRunInTheSameFolder) {
  const auto r = latdem::test::run_latdem(
      std::string("run cases/plate-elastic.toml ") + kReduced + " --set time.steps=100 --out '" + out().string() + "'",
      LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(read_json(out() / "summary.json")["steps"], 100);
  std::size_t vtu = 0;
  for (const auto& e : fs::directory_iterator(out() / "vtu")) vtu += e.path().extension() == ".vtu";
  EXPECT_EQ(vtu, 4u);  // no snapshot of the earlier run is left behind
}

TEST(PlateCheck, CheckPrintsTheSetupAndWritesNothing) {
  latdem::test::TempDir tmp("check");
  const auto r = latdem::test::run_latdem("check '" + std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml'",
                                          tmp.path());
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("4681 particles, 13716 springs, 9362 degrees of freedom"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(tmp.path()));
}

TEST(PlateCheck, VersionAndHelpExitZero) {
  EXPECT_EQ(latdem::test::run_latdem("--version").exit_status, 0);
  const auto help = latdem::test::run_latdem("run --help");
  EXPECT_EQ(help.exit_status, 0);
  EXPECT_NE(help.output.find("--set"), std::string::npos);
}
