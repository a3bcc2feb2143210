// `latdem export lammps` through the real command: the data file holds the
// reduced Section 4 plate's particles and springs with the right masses and
// bond constants (K/2, LAMMPS's harmonic bond being K (r - r0)^2), the input
// script has the case's time step and step count, cases LAMMPS cannot
// reproduce are refused with exit status 2, triangle_springs on a random
// lattice becomes class2 angles (one per coupling, over the two bonds of the
// coupled edges) with per-atom masses, and, where LAMMPS is installed
// (/usr/bin/lmp; not in CI), LAMMPS's run of the export matches latdem's run
// of the case to 1e-6 of the peak of each compared history column (the
// regular plate, a random lattice and a turned hex lattice).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/files.hpp"

using latdem::test::read_file;

namespace {

namespace fs = std::filesystem;
using latdem::test::run_latdem;
using latdem::test::TempDir;

const char* kReducedFinite = "--set lattice.subdivisions=24 --set springs.kinematics=finite";
/// cases/plate-elastic-random.toml reduced to about 200 particles and 0.2 ms.
const char* kRandomReduced = "--set lattice.spacing=0.015 --set time.end_time=2.0e-4";
constexpr const char* kLammps = "/usr/bin/lmp";

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::stringstream in(line);
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

/// A LAMMPS data file: header counts and the lines of each section.
struct DataFile {
  std::map<std::string, long> counts;  ///< "atoms", "bonds", "atom types", "bond types"
  std::map<std::string, std::vector<std::vector<std::string>>> sections;
};

DataFile read_data_file(const fs::path& path) {
  DataFile d;
  const auto lines = split_lines(read_file(path));
  std::string section;
  for (std::size_t k = 1; k < lines.size(); ++k) {  // line 0 is the title
    std::string line = lines[k].substr(0, lines[k].find('#'));
    const auto w = words(line);
    if (w.empty()) continue;
    if (section.empty() && std::isdigit(static_cast<unsigned char>(w[0][0])) && w.size() >= 2 &&
        !std::isdigit(static_cast<unsigned char>(w.back()[0])) && w.back() != "xhi" && w.back() != "yhi" &&
        w.back() != "zhi") {
      std::string what = w[1];
      for (std::size_t j = 2; j < w.size(); ++j) what += " " + w[j];
      d.counts[what] = std::stol(w[0]);
    } else if (!std::isdigit(static_cast<unsigned char>(w[0][0])) && w[0][0] != '-') {
      section = w[0] == "Bond" ? "Bond Coeffs" : w[0];
    } else if (!section.empty()) {
      d.sections[section].push_back(w);
    }
  }
  return d;
}

/// Columns and rows of a history: latdem's CSV or LAMMPS's whitespace table
/// (its first '#' line names the columns).
struct History {
  std::vector<std::string> columns;
  std::map<long, std::vector<double>> by_step;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

History read_history(const fs::path& path, bool csv) {
  History h;
  for (std::string line : split_lines(read_file(path))) {
    if (csv)
      for (char& c : line)
        if (c == ',') c = ' ';
    if (line.empty()) continue;
    if (line[0] == '#' || (csv && h.columns.empty())) {
      if (h.columns.empty()) h.columns = words(line[0] == '#' ? line.substr(1) : line);
      continue;
    }
    std::vector<double> row;
    for (const auto& w : words(line)) row.push_back(std::stod(w));
    EXPECT_EQ(row.size(), h.columns.size()) << line;
    const long step = std::lround(row[0]);
    EXPECT_EQ(h.by_step.count(step), 0u) << "step " << step << " twice in " << path;
    h.by_step[step] = row;
  }
  return h;
}

/// max |LAMMPS - latdem| / peak |latdem| of a column over the steps both hold.
double relative_difference(const History& latdem, const History& lammps, const std::string& column,
                           std::size_t* compared) {
  const std::size_t a = latdem.column(column), b = lammps.column(column);
  double peak = 0.0, worst = 0.0;
  *compared = 0;
  for (const auto& [step, row] : latdem.by_step) {
    peak = std::max(peak, std::abs(row[a]));
    const auto it = lammps.by_step.find(step);
    if (it == lammps.by_step.end()) continue;
    ++*compared;
    worst = std::max(worst, std::abs(row[a] - it->second[b]));
  }
  return peak > 0 ? worst / peak : worst;
}

/// Exports and runs a case with latdem and LAMMPS, and checks that the
/// histories agree on every row latdem writes.
void expect_lammps_matches_latdem(const std::string& case_args, const std::vector<std::string>& columns) {
  TempDir tmp("lammps-run");
  const fs::path dir = tmp.path() / "lammps", out = tmp.path() / "latdem";
  const auto e = run_latdem("export lammps " + case_args + " '" + dir.string() + "'", LATDEM_SOURCE_DIR);
  ASSERT_EQ(e.exit_status, 0) << e.output;
  const auto r =
      run_latdem("run " + case_args + " --set output.vtu=false -q --out '" + out.string() + "'", LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string command =
      "cd '" + dir.string() + "' && " + kLammps + " -in in.latdem -screen none -log log.lammps > lmp.out 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir / "lmp.out") << read_file(dir / "log.lammps");
  const History latdem = read_history(out / "history.csv", true);
  const History lammps = read_history(dir / "lammps-history.txt", false);
  // Same rows: step 0, every history interval, the last step.
  ASSERT_EQ(lammps.by_step.size(), latdem.by_step.size());
  for (const auto& column : columns) {
    std::size_t compared = 0;
    const double rel = relative_difference(latdem, lammps, column, &compared);
    EXPECT_EQ(compared, latdem.by_step.size()) << column;
    EXPECT_LE(rel, 1e-6) << column << ": max |LAMMPS - latdem| / peak |latdem|";
  }
}

}  // namespace

TEST(LammpsExport, DataFileHoldsTheReducedPlate) {
  TempDir tmp("lammps-export");
  const fs::path dir = tmp.path() / "lammps";
  const auto r =
      run_latdem(std::string("export lammps cases/plate-elastic.toml '") + dir.string() + "' " + kReducedFinite,
                 LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("172 atoms of 1 type(s), 453 harmonic bonds of 1 type(s)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("note"), std::string::npos) << "no note for finite kinematics: " << r.output;

  const DataFile d = read_data_file(dir / "lattice.data");
  EXPECT_EQ(d.counts.at("atoms"), 172);
  EXPECT_EQ(d.counts.at("bonds"), 453);
  EXPECT_EQ(d.counts.at("atom types"), 1);
  EXPECT_EQ(d.counts.at("bond types"), 1);
  ASSERT_EQ(d.sections.at("Atoms").size(), 172u);
  ASSERT_EQ(d.sections.at("Bonds").size(), 453u);

  // The paper's boundary: every particle m = sqrt(3)/2 L^2 s rho (Eq. 2) and
  // every spring K1 = 4 sqrt(3) E s / (9 (1 - nu^2)) (Eq. 22), rest length L.
  const double L = 0.4 / 24, s = 0.010, rho = 2500.0, E = 17.1e9, nu = 0.33;
  const double mass = std::sqrt(3.0) / 2 * L * L * s * rho;
  const double k1 = 4 * std::sqrt(3.0) * E * s / (9 * (1 - nu * nu));
  ASSERT_EQ(d.sections.at("Masses").size(), 1u);
  EXPECT_NEAR(std::stod(d.sections.at("Masses")[0][1]), mass, 1e-12 * mass);
  ASSERT_EQ(d.sections.at("Bond Coeffs").size(), 1u);
  const auto& coeff = d.sections.at("Bond Coeffs")[0];
  ASSERT_EQ(coeff.size(), 3u);
  EXPECT_NEAR(std::stod(coeff[1]), k1 / 2, 1e-12 * k1) << "LAMMPS's harmonic K_b is K/2";
  EXPECT_NEAR(std::stod(coeff[2]), L, 1e-12 * L);

  // Every bond joins two distinct atoms of the file, 2D coordinates.
  for (const auto& b : d.sections.at("Bonds")) {
    ASSERT_EQ(b.size(), 4u);
    const long i = std::stol(b[2]), j = std::stol(b[3]);
    EXPECT_TRUE(i >= 1 && i <= 172 && j >= 1 && j <= 172 && i != j);
  }
  for (const auto& a : d.sections.at("Atoms")) EXPECT_EQ(std::stod(a.at(5)), 0.0);

  // The script: 2D, bonds, dt of the case and all 44069 steps.
  const auto script = split_lines(read_file(dir / "in.latdem"));
  double dt = 0.0;
  long steps = 0;
  bool two_d = false, nve = false;
  for (const auto& line : script) {
    const auto w = words(line);
    if (w.empty()) continue;
    if (w[0] == "timestep") dt = std::stod(w.at(1));
    if (w[0] == "run") steps += std::stol(w.at(1));
    if (w[0] == "dimension") two_d = w.at(1) == "2";
    if (w[0] == "fix" && w.size() > 3 && w[3] == "nve") nve = true;
  }
  EXPECT_TRUE(two_d);
  EXPECT_TRUE(nve);
  EXPECT_DOUBLE_EQ(dt, 4.538e-8);
  EXPECT_EQ(steps, 44069);
}

TEST(LammpsExport, RandomLatticeCouplingsAreClass2Angles) {
  // triangle_springs on a random lattice: every coupling M h_k h_l of two
  // edges of a triangle is a class2 angle (i, j, k) over the edges' bonds
  // (i, j) and (j, k) with the edges' rest lengths; every particle has its
  // own mass, so the masses are per atom.
  TempDir tmp("lammps-random");
  const fs::path dir = tmp.path() / "lammps";
  const auto r =
      run_latdem(std::string("export lammps cases/plate-elastic-random.toml '") + dir.string() + "' " + kRandomReduced,
                 LATDEM_SOURCE_DIR);
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("class2 angles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("given per atom"), std::string::npos) << r.output;

  const DataFile d = read_data_file(dir / "lattice.data");
  const long atoms = d.counts.at("atoms"), bonds = d.counts.at("bonds"), angles = d.counts.at("angles");
  EXPECT_GT(atoms, 100);
  EXPECT_EQ(d.counts.at("atom types"), 1);
  EXPECT_EQ(d.sections.count("Masses"), 0u) << "per-atom masses: no Masses section";
  ASSERT_EQ(static_cast<long>(d.sections.at("Atoms").size()), atoms);
  ASSERT_EQ(static_cast<long>(d.sections.at("Bonds").size()), bonds);
  ASSERT_EQ(static_cast<long>(d.sections.at("Angles").size()), angles);
  ASSERT_EQ(static_cast<long>(d.sections.at("PerAtomMasses").size()), atoms);
  // The command's summary counts what it wrote.
  EXPECT_NE(r.output.find(fmt::format("{} atoms of 1 type(s) with per-atom masses, {} harmonic bonds", atoms, bonds)),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(fmt::format(", {} class2 angles of", angles)), std::string::npos) << r.output;
  ASSERT_EQ(static_cast<long>(d.sections.at("Bond Coeffs").size()), d.counts.at("bond types"));
  ASSERT_EQ(static_cast<long>(d.sections.at("BondBond").size()), d.counts.at("angle types"));
  // A random lattice: nearly every spring has its own (K, L); the
  // Delaunay triangulation of N points has about 3N edges and 2N
  // triangles, each of 3 couplings.
  EXPECT_GT(d.counts.at("bond types"), bonds / 2);
  EXPECT_GT(angles, 4 * atoms);
  EXPECT_LE(angles, 3 * (2 * atoms));

  // The masses are the plate's: 0.4 x 0.1 x 0.01 m of 2500 kg/m^3 = 1 kg.
  double total_mass = 0.0;
  for (const auto& m : d.sections.at("PerAtomMasses")) total_mass += std::stod(m.at(1));
  EXPECT_NEAR(total_mass, 1.0, 1e-12);

  // Bonds by atom pair, with their rest length; angles over two bonds that
  // meet at the angle's middle atom, r1 and r2 those bonds' r0.
  std::map<long, double> r0_of_type;
  for (const auto& c : d.sections.at("Bond Coeffs")) r0_of_type[std::stol(c.at(0))] = std::stod(c.at(2));
  std::map<std::pair<long, long>, double> r0_of_pair;
  for (const auto& b : d.sections.at("Bonds")) {
    const long i = std::stol(b.at(2)), j = std::stol(b.at(3));
    r0_of_pair[{std::min(i, j), std::max(i, j)}] = r0_of_type.at(std::stol(b.at(1)));
  }
  std::map<long, std::vector<double>> bb_of_type;
  for (const auto& c : d.sections.at("BondBond"))
    bb_of_type[std::stol(c.at(0))] = {std::stod(c.at(1)), std::stod(c.at(2)), std::stod(c.at(3))};
  for (const auto& a : d.sections.at("Angles")) {
    ASSERT_EQ(a.size(), 5u);
    const long i = std::stol(a[2]), j = std::stol(a[3]), k = std::stol(a[4]);
    const auto ij = r0_of_pair.find({std::min(i, j), std::max(i, j)});
    const auto jk = r0_of_pair.find({std::min(j, k), std::max(j, k)});
    ASSERT_NE(ij, r0_of_pair.end()) << "angle " << a[0] << ": no bond " << i << "-" << j;
    ASSERT_NE(jk, r0_of_pair.end()) << "angle " << a[0] << ": no bond " << j << "-" << k;
    const auto& bb = bb_of_type.at(std::stol(a[1]));
    EXPECT_NE(bb[0], 0.0) << "a zero coupling gives no angle";
    EXPECT_NEAR(bb[1], ij->second, 1e-12 * ij->second);
    EXPECT_NEAR(bb[2], jk->second, 1e-12 * jk->second);
  }

  // Many types are numbered in the order LAMMPS visits them (bonds by their
  // first atom, angles by their middle one), so that it reads its per-type
  // coefficients in sequence: each new type is the next number.
  long last_middle = 0, bond_max = 0, angle_max = 0;
  for (const auto& b : d.sections.at("Bonds")) {
    const long type = std::stol(b.at(1));
    EXPECT_LE(type, bond_max + 1) << "bond " << b[0];
    bond_max = std::max(bond_max, type);
  }
  for (const auto& a : d.sections.at("Angles")) {
    const long type = std::stol(a.at(1)), middle = std::stol(a.at(3));
    EXPECT_LE(type, angle_max + 1) << "angle " << a[0];
    EXPECT_GE(middle, last_middle) << "angle " << a[0] << ": angles come by their middle atom";
    angle_max = std::max(angle_max, type);
    last_middle = middle;
  }

  // The script: class2 angles with their angle and bond-angle terms off,
  // per-atom masses, bond and angle energy as elastic_energy.
  const std::string script = read_file(dir / "in.latdem");
  for (const char* line :
       {"atom_style      angle\n", "angle_style     class2 ",
        "fix             latdem_mass all property/atom rmass ghost no\n",
        "read_data       lattice.data fix latdem_mass NULL PerAtomMasses\n", "angle_coeff     * 0.0 0.0 0.0 0.0 ",
        "angle_coeff     * ba 0.0 0.0 0.0 0.0 ", "compute pe_bond all pe bond angle\n"}) {
    EXPECT_NE(script.find(line), std::string::npos) << line;
  }
}

TEST(LammpsExport, SmallKinematicsIsExportedWithANote) {
  TempDir tmp("lammps-small");
  const auto r = run_latdem(
      "export lammps cases/plate-elastic.toml --set lattice.subdivisions=24 '" + (tmp.path() / "x").string() + "'",
      LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("note        springs.kinematics = \"small\""), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(tmp.path() / "x" / "in.latdem"));
}

TEST(LammpsExport, RefusesWhatLammpsCannotReproduce) {
  struct Refusal {
    std::string overrides;
    std::string says;
  };
  const std::vector<Refusal> refusals = {
      {"--set solver=fem", "solver: solver = \"fem\" cannot be exported"},
      {"--set springs.model=normal_shear --set springs.kinematics=small --set material.poisson_ratio=0.25",
       "springs.model: springs.model = \"normal_shear\" cannot be exported"},
      {"--set 'walls[0].uy=free'", "walls[0].uy: wall 'AB' leaves uy free"},
      {"--set 'walls[1].ux={ table = [[0.0, 0.0], [1.0e-3, -1.0e-3]] }'", "walls[1].ux: wall 'CD' moves ux by a table"},
      {"--set time.damping=10.0", "time.damping: time.damping = 10 1/s cannot be exported"},
      {"--set springs.model=central_area", "springs.model: springs.model = \"central_area\" cannot be exported"},
      {"--set fracture.strength=250e6", "a case with fracture cannot be exported"},
  };
  for (const auto& refusal : refusals) {
    TempDir tmp("lammps-refuse");
    const fs::path dir = tmp.path() / "lammps";
    const auto r = run_latdem("export lammps cases/plate-elastic.toml --set lattice.subdivisions=24 " +
                                  refusal.overrides + " '" + dir.string() + "'",
                              LATDEM_SOURCE_DIR);
    EXPECT_EQ(r.exit_status, 2) << refusal.overrides << "\n" << r.output;
    EXPECT_NE(r.output.find("latdem: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(refusal.says), std::string::npos) << refusal.overrides << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir)) << "nothing is written for a refused case";
  }
}

TEST(LammpsExport, RefusesASlitAndExportsAHole) {
  TempDir tmp("lammps-defects");
  const std::string plate = read_file(fs::path(LATDEM_SOURCE_DIR) / "cases/plate-elastic.toml");
  const fs::path slit = tmp.path() / "slit.toml", hole = tmp.path() / "hole.toml";
  std::ofstream(slit) << plate << "\n[[defects]]\nkind = \"slit\"\nfrom = [0.19, 0.05]\nto = [0.21, 0.05]\n";
  std::ofstream(hole) << plate << "\n[[defects]]\nkind = \"hole\"\ncentre = [0.2, 0.05]\nradius = 0.02\n";
  const auto r = run_latdem("export lammps '" + slit.string() + "' --set lattice.subdivisions=24 '" +
                            (tmp.path() / "slit").string() + "'");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("a slit cannot be exported to LAMMPS"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.path() / "slit"));
  // A hole removes particles with their springs: the data file holds what is left.
  const auto h = run_latdem("export lammps '" + hole.string() + "' --set lattice.subdivisions=24 '" +
                            (tmp.path() / "hole").string() + "'");
  ASSERT_EQ(h.exit_status, 0) << h.output;
  const DataFile d = read_data_file(tmp.path() / "hole" / "lattice.data");
  EXPECT_LT(d.counts.at("atoms"), 172);
  EXPECT_LT(d.counts.at("bonds"), 453);
  EXPECT_EQ(static_cast<long>(d.sections.at("Atoms").size()), d.counts.at("atoms"));
  EXPECT_EQ(static_cast<long>(d.sections.at("Bonds").size()), d.counts.at("bonds"));
}

TEST(LammpsExport, RefusesAFolderOfSomeoneElsesFiles) {
  TempDir tmp("lammps-folder");
  std::ofstream(tmp.path() / "notes.txt") << "mine\n";
  const auto r =
      run_latdem("export lammps cases/plate-elastic.toml --set lattice.subdivisions=24 '" + tmp.path().string() + "'",
                 LATDEM_SOURCE_DIR);
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_TRUE(fs::exists(tmp.path() / "notes.txt"));
  EXPECT_FALSE(fs::exists(tmp.path() / "in.latdem"));
  // An earlier export's folder is replaced.
  const fs::path again = tmp.path() / "again";
  for (int k = 0; k < 2; ++k) {
    const auto e =
        run_latdem("export lammps cases/plate-elastic.toml --set lattice.subdivisions=24 '" + again.string() + "'",
                   LATDEM_SOURCE_DIR);
    EXPECT_EQ(e.exit_status, 0) << e.output;
  }
}

TEST(LammpsExport, CommandLineErrorsExitTwo) {
  EXPECT_EQ(run_latdem("export lammps cases/plate-elastic.toml", LATDEM_SOURCE_DIR).exit_status, 2);
  EXPECT_EQ(run_latdem("export gromacs cases/plate-elastic.toml /tmp/x", LATDEM_SOURCE_DIR).exit_status, 2);
  EXPECT_EQ(run_latdem("export lammps missing.toml /tmp/latdem-never-written", LATDEM_SOURCE_DIR).exit_status, 2);
}

TEST(LammpsRun, ReducedPlateMatchesLatdem) {
  if (!fs::exists(kLammps)) GTEST_SKIP() << kLammps << " is not installed (apt-get install lammps)";
  expect_lammps_matches_latdem(std::string("cases/plate-elastic.toml ") + kReducedFinite,
                               {"E_ux", "E_uy", "AB_Rx", "CD_Rx", "kinetic_energy", "elastic_energy"});
}

TEST(LammpsRun, RampEndingBeforeTheLastStepSplitsTheRun) {
  if (!fs::exists(kLammps)) GTEST_SKIP() << kLammps << " is not installed (apt-get install lammps)";
  // CD reaches -2 mm at step 44073 (2e-3 / 4.538e-8 = 44072.3) and is held after it.
  expect_lammps_matches_latdem(std::string("cases/plate-elastic.toml ") + kReducedFinite + " --set time.steps=46000",
                               {"E_ux", "E_uy", "AB_Rx", "CD_Rx"});
}

TEST(LammpsRun, LoadsTablesConsistentBoundaryAndDisplacedWalls) {
  if (!fs::exists(kLammps)) GTEST_SKIP() << kLammps << " is not installed (apt-get install lammps)";
  TempDir tmp("lammps-mix");
  const fs::path file = tmp.path() / "mix.toml";
  std::ofstream(file) << R"(
[plate]
length = 0.4
height = 0.1
thickness = 0.01
[lattice]
subdivisions = 20
boundary = "consistent"
[material]
youngs_modulus = 17.1e9
poisson_ratio = 0.3
density = 2500.0
[springs]
model = "k2"
kinematics = "finite"
[time]
dt = 1e-7
steps = 6000
[node_sets]
mid = { box = { min = [0.15, 0.0], max = [0.25, 0.1] } }
[[walls]]
name = "AB"
nodes = "left"
ux = 1.0e-5
uy = "fixed"
[[walls]]
name = "CD-1"
nodes = "right"
ux = { velocity = -2.0, end_displacement = -5.0e-4 }
uy = { velocity = 0.5, end_displacement = 1.23e-4 }
[[loads]]
name = "P"
nodes = "top"
force = [10.0, -500.0]
factor = [[0.0, 0.0], [1.0e-4, 1.0], [3.0e-4, -0.5]]
[[loads]]
name = "Q"
nodes = "mid"
force = [0.0, 100.0]
[[probes]]
name = "E"
at = [0.2, 0.1]
on = "top"
[[probes]]
name = "F"
at = [0.4, 0.05]
[output]
history_interval = 1.3e-6
)";
  const std::string quoted = std::string("'").append(file.string()).append("'");
  expect_lammps_matches_latdem(quoted, {"E_ux", "E_uy", "F_ux", "F_uy", "AB_Rx", "AB_Ry", "CD-1_Rx", "CD-1_Ry",
                                        "kinetic_energy", "elastic_energy"});
}

TEST(LammpsRun, RandomLatticeTriangleSpringsMatchLatdem) {
  if (!fs::exists(kLammps)) GTEST_SKIP() << kLammps << " is not installed (apt-get install lammps)";
  // Couplings as class2 angles, one mass per particle (fix property/atom rmass).
  expect_lammps_matches_latdem(std::string("cases/plate-elastic-random.toml ") + kRandomReduced,
                               {"E_ux", "E_uy", "AB_Rx", "CD_Rx", "kinetic_energy", "elastic_energy"});
}

TEST(LammpsRun, TurnedHexLatticeTriangleSpringsMatchLatdem) {
  if (!fs::exists(kLammps)) GTEST_SKIP() << kLammps << " is not installed (apt-get install lammps)";
  // The regular lattice turned by 20 degrees and clipped to the plate: few
  // distinct masses (atom types), couplings at nu = 0.2 (class2 angles).
  TempDir tmp("lammps-hex");
  std::string text = read_file(fs::path(LATDEM_SOURCE_DIR) / "cases/plate-elastic-random.toml");
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"kind = \"random\"", "kind = \"hex\"\nangle = 20.0"}, {"seed = 1", ""}}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text = text.substr(0, at) + to + text.substr(at + from.size());
  }
  const fs::path file = tmp.path() / "hex.toml";
  std::ofstream(file) << text;
  const std::string args =
      std::string("'")
          .append(file.string())
          .append("' --set lattice.spacing=0.015 --set material.poisson_ratio=0.2 --set time.end_time=2.0e-4");
  expect_lammps_matches_latdem(args, {"E_ux", "E_uy", "AB_Rx", "CD_Rx", "kinetic_energy", "elastic_energy"});
}
