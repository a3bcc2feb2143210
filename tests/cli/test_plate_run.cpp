// A reduced Section 4 plate (nx = 24, 7 rows) through the real command: the
// result folder holds what the docs promise, the numbers in it are
// consistent with each other and with energy conservation, and the
// resolved case reruns to the same result.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <algorithm>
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

const char* kReduced = "--set lattice.subdivisions=24";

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
  // The result block names its case and folder: runs side by side can be told apart.
  EXPECT_NE(output_.find("done        cases/plate-elastic.toml -> " + out().string() + ": 44069 steps in "),
            std::string::npos)
      << output_;
  EXPECT_EQ(output_.find("notice"), std::string::npos) << "nu = 0.33 is the lattice's 1/3 within 1 %: " << output_;
}

TEST_F(PlateRun, QuietPrintsOneLineNamingTheCaseAndItsResults) {
  const fs::path quiet = tmp_->path() / "quiet";
  const auto r = latdem::test::run_latdem(
      std::string("run cases/plate-elastic.toml ") + kReduced + " -q --out '" + quiet.string() + "'",
      LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_EQ(r.output.rfind("cases/plate-elastic.toml -> " + quiet.string() + ": done, 44069 steps in ", 0), 0u)
      << r.output;
  const json s = read_json(quiet / "summary.json");
  // The line's numbers are the summary's.
  EXPECT_NE(r.output.find(fmt::format("E: ux = {:.6e} m", s["probes"]["E"]["final"]["ux"].get<double>())),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(fmt::format("AB: Rx = {:.6e} N", s["walls"]["AB"]["final_reaction"]["Rx"].get<double>())),
            std::string::npos)
      << r.output;
}

TEST_F(PlateRun, QuietWorksForACaseWithoutProbesOrWalls) {
  // A free plate: nothing to report but the steps, and the summary still
  // holds (empty) probes and walls.
  const fs::path quiet = tmp_->path() / "free";
  const auto r = latdem::test::run_latdem(std::string("run cases/plate-elastic.toml ") + kReduced +
                                              " --set walls=[] --set probes=[] -q --out '" + quiet.string() + "'",
                                          LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find(": done, 44069 steps in "), std::string::npos) << r.output;
  const json s = read_json(quiet / "summary.json");
  EXPECT_TRUE(s["probes"].is_object() && s["probes"].empty());
  EXPECT_TRUE(s["walls"].is_object() && s["walls"].empty());
}

TEST_F(PlateRun, SummaryReportsTheThreadsTheStepRanOn) {
  // 172 particles run on one thread whatever --threads allows (a second
  // costs more than it gives below 30000 particles): the summary says so.
  const json small = read_json(out() / "summary.json");
  EXPECT_EQ(small["threads"], 1);
  const fs::path large = tmp_->path() / "large";
  const auto r = latdem::test::run_latdem(
      "run cases/plate-elastic.toml --set lattice.subdivisions=330 --set "
      "time.steps=4 --set output.vtu=false --threads 2 -q --out '" +
          large.string() + "'",
      LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const json s = read_json(large / "summary.json");
  ASSERT_GE(s["lattice"]["particles"].get<int>(), 30000);
  EXPECT_EQ(s["threads"], 2);
  EXPECT_EQ(s["threads_available"], 2);
}

TEST_F(PlateRun, WritesEveryResultFile) {
  for (const char* f :
       {"history.csv", "summary.json", "resolved-case.toml", "particles.pvd", "springs.pvd", "triangles.pvd"})
    EXPECT_TRUE(fs::exists(out() / f)) << f;
  // Snapshots every 1e-4 s (2204 steps) of 44069: the first, 19 between, the
  // last; each of particles, springs and triangles.
  std::size_t vtu = 0;
  for (const auto& e : fs::directory_iterator(out() / "vtu")) vtu += e.path().extension() == ".vtu";
  EXPECT_EQ(vtu, 3u * 21u);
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
  EXPECT_EQ(vtu, 6u);  // no snapshot of the earlier run is left behind
}

TEST(PlateCheck, CheckPrintsTheSetupAndWritesNothing) {
  latdem::test::TempDir tmp("check");
  const auto r =
      latdem::test::run_latdem("check '" + std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml'", tmp.path());
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("4681 particles, 13716 springs, 9362 degrees of freedom"), std::string::npos) << r.output;
  // 37 rows in bands of 2 rows: 18 bands, one MPI rank each at most.
  EXPECT_NE(r.output.find("ranks       up to 18 over MPI"), std::string::npos) << r.output;
  // Over MPI each rank builds its window of the plate alone, for the DEM and the FEM alike.
  EXPECT_NE(r.output.find("each rank builds and holds only its window"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(tmp.path()));
  const auto fem = latdem::test::run_latdem(
      "check '" + std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml' --set solver=fem", tmp.path());
  // The FEM's elements go in slabs of the same bands.
  EXPECT_NE(fem.output.find("ranks       up to 18 over MPI"), std::string::npos) << fem.output;
  EXPECT_NE(fem.output.find("each rank builds and holds only its window"), std::string::npos) << fem.output;
}

TEST(PlateCheck, ASingleSpringGivenAPoissonRatioItCannotHaveSaysSo) {
  const std::string plate = "check '" + std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml' ";
  // K1 at nu = 0.25 is a lattice of nu = 1/3 and E = 8 E / (9 (1 - nu^2)) = 16.21 GPa.
  const auto k1 = latdem::test::run_latdem(plate + "--set material.poisson_ratio=0.25");
  EXPECT_EQ(k1.exit_status, 0) << k1.output;
  EXPECT_NE(k1.output.find("latdem: notice: springs.model = \"k1\" is a single-spring lattice, whose Poisson's ratio "
                           "is 0.3333 (plane stress)"),
            std::string::npos)
      << k1.output;
  EXPECT_NE(k1.output.find("E = 1.621e+10 Pa, nu = 0.3333, not as the case's E = 1.71e+10 Pa, nu = 0.25"),
            std::string::npos)
      << k1.output;
  EXPECT_NE(k1.output.find("springs.model = \"central_area\" or \"normal_shear\" honours nu = 0.25"), std::string::npos)
      << k1.output;
  // Above 1/3 normal + shear cannot help: only central_area is offered.
  const auto k2 = latdem::test::run_latdem(plate + "--set material.poisson_ratio=0.4 --set springs.model=k2");
  EXPECT_NE(k2.output.find("\"k2\" is a single-spring lattice"), std::string::npos) << k2.output;
  EXPECT_NE(k2.output.find("springs.model = \"central_area\" honours nu = 0.4"), std::string::npos) << k2.output;
  // In plane strain the same lattice has nu = 1/4: a case of nu = 0.25 is honoured.
  const auto strain = latdem::test::run_latdem(plate + "--set material.poisson_ratio=0.25 --set material.plane=strain");
  EXPECT_EQ(strain.output.find("notice"), std::string::npos) << strain.output;
  const auto strain_off =
      latdem::test::run_latdem(plate + "--set material.poisson_ratio=0.3 --set material.plane=strain");
  EXPECT_NE(strain_off.output.find("Poisson's ratio is 0.25 (plane strain)"), std::string::npos) << strain_off.output;
  // Models that honour nu, and the FEM, say nothing.
  for (const char* set : {"--set springs.model=central_area", "--set springs.model=normal_shear", "--set solver=fem"}) {
    const auto r = latdem::test::run_latdem(plate + "--set material.poisson_ratio=0.25 " + set);
    EXPECT_EQ(r.exit_status, 0) << r.output;
    EXPECT_EQ(r.output.find("notice"), std::string::npos) << set << ": " << r.output;
  }
}

TEST(PlateCheck, CommandLineErrorsReadLikeLatdemsOtherErrors) {
  const auto r = latdem::test::run_latdem("run cases/plate-elastic.toml --threads 0", LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_EQ(r.output.rfind("latdem: error: --threads", 0), 0u) << r.output;
  const auto unknown = latdem::test::run_latdem("run cases/plate-elastic.toml --frobnicate", LATDEM_SOURCE_DIR);
  EXPECT_EQ(unknown.exit_status, 2);
  EXPECT_EQ(unknown.output.rfind("latdem: error: ", 0), 0u) << unknown.output;
  EXPECT_NE(unknown.output.find("--frobnicate"), std::string::npos) << unknown.output;
}

TEST(PlateCheck, VersionAndHelpExitZero) {
  EXPECT_EQ(latdem::test::run_latdem("--version").exit_status, 0);
  const auto help = latdem::test::run_latdem("run --help");
  EXPECT_EQ(help.exit_status, 0);
  EXPECT_NE(help.output.find("--set"), std::string::npos);
}
