// A reduced Section 5 fracture case through the real command: the break
// log, the reference lattice for crack pictures, the fracture summary and
// the energy columns are written and agree with each other.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"
#include "support/csv.hpp"
#include "support/files.hpp"

namespace fs = std::filesystem;

TEST(FractureRun, ReducedHomogeneousCaseWritesItsBreaksAndClosesItsBalance) {
  latdem::test::TempDir tmp("fracture");
  const std::string reduced =
      "--set lattice.subdivisions=60 --set lattice.rows=19 --set defects[0].radius=0.0167 "
      "--set 'defects[0].centre=[0.2, 0.05196152422706632]' --set fracture.strength=40e6 --set time.end_time=2.5e-3 "
      "--set time.safety=0.1 --set output.snapshot_interval=5e-4 -q";
  const auto r = latdem::test::run_latdem(
      "run cases/plate-fracture-homogeneous.toml " + reduced + " --out '" + (tmp.path() / "out").string() + "'",
      LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const fs::path out = tmp.path() / "out";
  std::ifstream summary_file(out / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  const auto& f = summary["fracture"];
  const auto breaks = latdem::test::read_csv_rows(out / "breaks.csv");
  ASSERT_EQ(breaks[0], (std::vector<std::string>{"time", "spring", "node_i", "node_j", "x", "y", "force", "energy"}));
  EXPECT_EQ(breaks.size() - 1, f["breaks"].get<std::size_t>());
  EXPECT_EQ(f["broken_springs"].get<std::size_t>(), f["breaks"].get<std::size_t>());  // no slit: all broke in the run
  EXPECT_GT(f["broken_springs"].get<std::size_t>(), 100u);
  // The first debond is the first row of the log, near the hole.
  EXPECT_DOUBLE_EQ(std::stod(breaks[1][0]), f["first_break"]["time"].get<double>());
  const double x = f["first_break"]["x"].get<double>(), y = f["first_break"]["y"].get<double>();
  EXPECT_LT(std::hypot(x - 0.2, y - 0.052), 0.05);
  // Particles: 19 rows of 61/60 minus the hole.
  EXPECT_EQ(latdem::test::read_csv_rows(out / "particles.csv").size() - 1,
            summary["lattice"]["particles"].get<std::size_t>());
  // History: broken count rises to the final count; the balance closes to the
  // O(dt^2) error of this coarse step (1e-4).
  const auto h = latdem::test::read_csv_rows(out / "history.csv");
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h[0].begin(), h[0].end(), name) - h[0].begin());
  };
  double worst = 0.0;
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double balance = std::stod(h[k][col("kinetic_energy")]) + std::stod(h[k][col("elastic_energy")]) +
                           std::stod(h[k][col("fracture_energy")]) - std::stod(h[k][col("external_work")]);
    worst = std::max(worst, std::abs(balance));
  }
  EXPECT_LT(worst, 1e-4 * std::stod(h.back()[col("external_work")]));
  EXPECT_EQ(std::stod(h.back()[col("broken_springs")]), f["broken_springs"].get<double>());
  EXPECT_GT(std::stod(h.back()[col("fracture_energy")]), 0.0);
  // The reaction peaks and falls: the duration is measured.
  EXPECT_GT(f["walls"]["AB"]["fracture_duration"].get<double>(), 0.0);
  // The cracks: crack.csv has a row per break; every break is in one crack;
  // the material's Rayleigh speed is that of plane stress: Rayleigh's
  // equation at nu' = nu / (1 + nu) = 0.248, c_R = 0.919 c_S.
  const auto& c = f["cracks"];
  const auto crack_rows = latdem::test::read_csv_rows(out / "crack.csv");
  ASSERT_EQ(crack_rows[0], (std::vector<std::string>{"time", "crack", "tip", "x", "y", "length", "speed"}));
  EXPECT_EQ(crack_rows.size() - 1, f["breaks"].get<std::size_t>());
  std::size_t springs = 0;
  for (const auto& k : c["cracks"]) springs += k["springs"].get<std::size_t>();
  EXPECT_EQ(springs, f["broken_springs"].get<std::size_t>());
  const double c_s = std::sqrt(17.1e9 / (2 * (1 + 0.33)) / 2500.0);
  EXPECT_NEAR(c["shear_wave_speed"].get<double>(), c_s, 1e-9 * c_s);
  EXPECT_NEAR(c["rayleigh_speed"].get<double>() / c_s, 0.919, 0.001);
  // This plate fails in compression by many short cracks: no tip runs the
  // 16 springs a speed needs, so the tip speed is not measured - null, and
  // the note says why, never a speed of 0 (tips are counted).
  EXPECT_GT(c["tips"].get<std::size_t>(), 0u);
  if (c["peak_crack_speed"].is_null()) {
    EXPECT_TRUE(c["peak_crack_speed_over_rayleigh"].is_null());
    EXPECT_NE(c["peak_crack_speed_note"].get<std::string>().find("not measured"), std::string::npos);
  } else {
    EXPECT_GT(c["peak_crack_speed"].get<double>(), 0.0);
    EXPECT_LT(c["peak_crack_speed_over_rayleigh"].get<double>(), 1.0);
  }
  // The front speed asks no tip to run long: it is measured from the breaks,
  // and a crack's front cannot outrun the P wave that loads it.
  if (c["front_speed"].is_object()) {
    EXPECT_GT(c["front_speed"]["speed"].get<double>(), 0.0);
    EXPECT_LT(c["front_speed"]["speed"].get<double>(), c["p_wave_speed"].get<double>());
  }
  // The crack pictures are drawn from these outputs.
  const std::string plot =
      fmt::format("'{}' '{}' '{}' > /dev/null 2>&1", (fs::path(LATDEM_SOURCE_DIR) / "tools/plot_cracks.py").string(),
                  out.string(), (out / "figures").string());
  ASSERT_EQ(std::system(plot.c_str()), 0) << plot;
  for (const char* png : {"cracks-time.png", "crack-speed.png", "reaction.png"})
    EXPECT_GT(fs::file_size(out / "figures" / png), 10000u) << png;
  // Snapshots carry the spring state.
  std::ifstream vtu(out / "vtu" / "springs_000005.vtu");
  const std::string text((std::istreambuf_iterator<char>(vtu)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Name=\"broken\""), std::string::npos);
  // ... and the particles their damage, the fraction of their springs broken.
  EXPECT_NE(latdem::test::read_file(out / "vtu" / "particles_000005.vtu").find("Name=\"damage\""), std::string::npos);
}

TEST(FractureRun, FractureInputIsChecked) {
  latdem::test::TempDir tmp("fracture-bad");
  struct Bad {
    std::string set, expected;
  };
  for (const Bad& b : std::vector<Bad>{
           {"fracture.strength=-1", "fracture.strength"},
           {"fracture.alpha=1.0", "fracture.alpha"},
           {"fracture.distribution=weibul", "did you mean 'weibull'"},
           {"defects[0].radius=1e-6", "removes no particle: it falls between"},
           {"defects[0].centre=[0.5,0.05]", "removes no particle: it lies outside the plate [0, 0.4] x [0, 0.1"},
           {"solver=fem", "no springs to break"},
           {"solver=static --set springs.kinematics=small", "sequentially linear analysis"}}) {
    const auto r = latdem::test::run_latdem(
        "run cases/plate-fracture-heterogeneous.toml --set " + b.set + " --out '" + (tmp.path() / "out").string() + "'",
        LATDEM_SOURCE_DIR);
    EXPECT_EQ(r.exit_status, 2) << b.set << "\n" << r.output;
    EXPECT_NE(r.output.find(b.expected), std::string::npos) << b.set << "\n" << r.output;
    EXPECT_FALSE(fs::exists(tmp.path() / "out")) << b.set;
  }
}

namespace {

/// cases/plate-fracture-homogeneous.toml with its `strength = 250.0e6` line
/// replaced by `table`, written as dir/case.toml.
fs::path homogeneous_case_with_fracture(const fs::path& dir, const std::string& table) {
  std::string text = latdem::test::read_file(fs::path(LATDEM_SOURCE_DIR) / "cases/plate-fracture-homogeneous.toml");
  const auto at = text.find("strength = 250.0e6");
  EXPECT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, table);
  const fs::path file = dir / "case.toml";
  std::ofstream(file) << text;
  return file;
}

/// A [fracture] table (and --set options) that `latdem run` must refuse
/// with exit 2 and `expected` in its message, writing no output folder.
struct BadFracture {
  std::string table, set, expected;
};

void expect_each_refused(const fs::path& dir, const std::vector<BadFracture>& cases) {
  for (const BadFracture& b : cases) {
    const fs::path file = homogeneous_case_with_fracture(dir, b.table);
    const auto r = latdem::test::run_latdem(
        "run '" + file.string() + "' " + b.set + " --out '" + (dir / "out").string() + "'", LATDEM_SOURCE_DIR);
    EXPECT_EQ(r.exit_status, 2) << b.table << " " << b.set << "\n" << r.output;
    EXPECT_NE(r.output.find(b.expected), std::string::npos) << b.table << " " << b.set << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir / "out")) << b.table;
  }
}

}  // namespace

// fracture.fracture_energy (J/m^2) instead of fracture.strength: checked as
// strictly as the strength, and never beside it.
TEST(FractureRun, FractureEnergyInputIsChecked) {
  latdem::test::TempDir tmp("fracture-energy-bad");
  expect_each_refused(tmp.path(),
                      {{"fracture_energy = 0.0", "", "fracture.fracture_energy"},
                       {"fracture_energy = -5.0", "", "fracture.fracture_energy"},
                       {"strength = 250.0e6", "--set fracture.fracture_energy=40", "not both"},
                       {"fracture_energy = 40.0",
                        "--set fracture.distribution=gaussian --set fracture.alpha=0.2 "
                        "--set fracture.standard_deviation=1e6",
                        "fracture.standard_deviation"},
                       {"", "", "missing key 'fracture.strength' (Pa): give it, 'fracture.tensile_strength' (Pa) or"},
                       {"fracture_energi = 40.0", "", "did you mean 'fracture_energy'"}});
  // A good one is accepted and read back from its resolved case.
  const fs::path good = homogeneous_case_with_fracture(tmp.path(), "fracture_energy = 40.0");
  const auto r = latdem::test::run_latdem("check '" + good.string() + "'", LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 0) << r.output;
}

// fracture.softening = "linear": a strength (the peak) and one of a fracture
// energy or a softening length, each refused with its key when wrong.
TEST(FractureRun, SofteningInputIsChecked) {
  latdem::test::TempDir tmp("softening-bad");
  const std::string linear = "strength = 20e6\nsoftening = \"linear\"\n";
  expect_each_refused(
      tmp.path(),
      {{linear + "softening_length = -1e-6", "", "fracture.softening_length: must be > 0 (m), got -1e-06"},
       {linear + "softening_length = 0.0", "", "fracture.softening_length: must be > 0"},
       {"strength = 20e6\nsoftening_length = 1e-6", "",
        "fracture.softening_length: applies to fracture.softening = \"linear\" only"},
       {"fracture_energy = 600.0\nsoftening = \"linear\"", "",
        "missing key 'fracture.strength' or 'fracture.tensile_strength' (Pa)"},
       {linear, "", "missing key 'fracture.fracture_energy' (J/m^2) or 'fracture.softening_length' (m)"},
       {linear + "fracture_energy = 600.0\nsoftening_length = 1e-6", "", "not both"},
       // sqrt(2 K e) / A_eff = sqrt(sqrt(3) E G_F / ((1 - nu) L)) here (k1, e = G_F s L / 2).
       {"strength = 250e6\nsoftening = \"linear\"\nfracture_energy = 40.0", "",
        "fracture.strength: must be below 3.261e+07 Pa"},
       {linear + "fracture_energy = 600.0", "--set springs.model=central_area --set material.poisson_ratio=0.2",
        "fracture.softening: softening springs are central springs or triangle springs"},
       // The other curves, and the other criteria, are the triangle springs'.
       {"strength = 20e6\nsoftening = \"exponential\"\nfracture_energy = 600.0", "",
        "fracture.softening: the \"exponential\" curve is for springs.model = \"triangle_springs\""},
       {linear + "fracture_energy = 600.0\ncriterion = \"rankine\"", "",
        "fracture.criterion: \"rankine\" is for softening triangle springs"},
       {linear + "fracture_energy = 600.0\ncriterion = \"stress\"", "",
        "'stress' is not one of: spring, energy, rankine"},
       {linear + "fracture_energy = 600.0\nfriction_angle = 30.0", "",
        "fracture.friction_angle: applies with fracture.compressive_strength (Pa) only"},
       {linear + "fracture_energy = 600.0\ncompressive_strength = 30e6", "",
        "fracture.compressive_strength: caps the \"rankine\" criterion of softening triangle springs only"}});
  for (const std::string& good : {linear + "fracture_energy = 600.0", linear + "softening_length = 2e-6"}) {
    const auto r = latdem::test::run_latdem("check '" + homogeneous_case_with_fracture(tmp.path(), good).string() + "'",
                                            LATDEM_SOURCE_DIR);
    EXPECT_EQ(r.exit_status, 0) << good << "\n" << r.output;
  }
}
