// latdem study through the real command, on a reduced plate: every
// (nu, model) pair runs, refusals are recorded rather than fatal, the FEM
// column is the reference, and the single spring's q_E ignores nu while the
// FEM's follows it (the paper's Fig. 7 in miniature).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support/cli.hpp"
#include "support/csv.hpp"

namespace fs = std::filesystem;

TEST(StudyCommand, RunsEveryPairTabulatesAgainstFemAndPlots) {
  latdem::test::TempDir tmp("study");
  std::ofstream(tmp.path() / "study.toml") << "case = '" << LATDEM_SOURCE_DIR << "/cases/plate-elastic.toml'\n"
                                           << "poisson_ratios = [0.2, 0.4]\n"
                                           << "models = ['k1', 'normal_shear', 'fem']\n"
                                           << "set = ['lattice.subdivisions=24', 'time.steps=8000']\n"
                                           << "[output]\ndir = 'out'\n";
  const auto r = latdem::test::run_latdem("study study.toml -j 2", tmp.path());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  // The terminal says, before anything runs, what is refused and why, and
  // which runs show the lattice's nu rather than the material's.
  EXPECT_NE(r.output.find("2 Poisson's ratios x 3 models = 6 pairs: 5 to run, 1 refused"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("refused     normal_shear at nu = 0.40: springs.model = \"normal_shear\" needs"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("notice      k1 at nu = 0.20, 0.40: a single-spring lattice has nu = 1/3"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("notice      normal_shear"), std::string::npos) << r.output;
  const fs::path out = tmp.path() / "out";
  for (const char* f : {"table.csv", "table.md", "runs.json", "study.toml", "figures/fig4-uE-histories.png",
                        "figures/fig5-uE-average.png", "figures/fig6-qE-histories.png", "figures/fig7-qE-average.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;

  const auto rows = latdem::test::read_csv_rows(out / "table.csv");
  ASSERT_EQ(rows.size(), 1u + 2u * 3u);
  const auto& header = rows[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto value = [&](const std::string& nu, const std::string& model, const std::string& column) {
    for (const auto& row : rows)
      if (row[0] == nu && row[1] == model) return row[col(column)];
    return std::string("missing");
  };
  // normal+shear cannot take nu = 0.4: recorded, not run.
  EXPECT_EQ(value("0.40", "normal_shear", "qE_average"), "");
  EXPECT_NE(value("0.40", "normal_shear", "note").find("1/3"), std::string::npos);
  // FEM is its own reference.
  EXPECT_EQ(std::stod(value("0.20", "fem", "qE_average_relative_to_fem")), 0.0);
  // The single spring keeps Poisson's ratio 1/3: its q_E barely moves with nu
  // while the FEM's grows with it; normal+shear follows the FEM.
  const double k1_02 = std::stod(value("0.20", "k1", "qE_average")),
               k1_04 = std::stod(value("0.40", "k1", "qE_average"));
  const double fem_02 = std::stod(value("0.20", "fem", "qE_average")),
               fem_04 = std::stod(value("0.40", "fem", "qE_average"));
  EXPECT_NEAR(k1_04 / k1_02, 1.0, 0.02);
  EXPECT_GT(fem_04 / fem_02, 1.7);
  EXPECT_LT(std::abs(std::stod(value("0.20", "normal_shear", "qE_average_relative_to_fem"))), 0.02);

  // A second study into the same folder replaces the first.
  EXPECT_EQ(latdem::test::run_latdem("study study.toml -j 2 --no-plots", tmp.path()).exit_status, 0);
  // A study file with an unknown model is refused before anything runs.
  std::ofstream(tmp.path() / "bad.toml") << "case = '" << LATDEM_SOURCE_DIR << "/cases/plate-elastic.toml'\n"
                                         << "poisson_ratios = [0.2]\nmodels = ['k3']\n[output]\ndir = 'bad'\n";
  const auto bad = latdem::test::run_latdem("study bad.toml", tmp.path());
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_NE(bad.output.find("did you mean 'k1'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "bad"));
  // A study's folder is [output] dir, as in a case file; the old spelling is refused by name.
  std::ofstream(tmp.path() / "old.toml") << "case = '" << LATDEM_SOURCE_DIR << "/cases/plate-elastic.toml'\n"
                                         << "poisson_ratios = [0.2]\nmodels = ['k1']\noutput_dir = 'old'\n";
  const auto old = latdem::test::run_latdem("study old.toml", tmp.path());
  EXPECT_EQ(old.exit_status, 2);
  EXPECT_NE(old.output.find("output_dir: the study's folder is written [output] dir"), std::string::npos) << old.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "old"));
}
