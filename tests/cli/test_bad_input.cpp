// End to end: the real latdem binary refuses malformed case files and command
// lines with exit status 2, names the offending key (and file:line when the
// error is in the file), and writes no result folder.
//
// Every case starts from cases/plate-elastic.toml with a tiny lattice
// (subdivisions = 8, steps = 20), so the same text without the defect runs in
// milliseconds (see the control test at the end). An edit that breaks a line
// appends the marker "# <- HERE" to it; the test then expects the error to
// cite "case.toml:<that line>:".
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <ostream>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "support/cli.hpp"
#include "support/files.hpp"

using latdem::test::read_file;

namespace {

namespace fs = std::filesystem;
using latdem::test::run_latdem;
using latdem::test::TempDir;

constexpr std::string_view kMarker = "# <- HERE";
constexpr std::string_view kUserNotes = "my notes: do not delete\n";

void write_text(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

/// Whether `line` sets `key` ("key = ...") or, for a key written as a table
/// header ("[lattice]", "[[walls]]"), is that header.
bool line_has_key(const std::string& line, std::string_view key) {
  const auto first = line.find_first_not_of(" \t");
  if (first == std::string::npos) return false;
  const std::string_view rest = std::string_view(line).substr(first);
  if (rest.substr(0, key.size()) != key) return false;
  if (key.front() == '[') return true;
  const auto after = rest.substr(key.size());
  const auto eq = after.find_first_not_of(" \t");
  return eq != std::string_view::npos && after[eq] == '=';
}

/// Index of the occurrence-th (1-based) line that sets `key`; a test failure if there is none.
std::optional<std::size_t> find_key_line(const std::vector<std::string>& lines, std::string_view key, int occurrence) {
  int seen = 0;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (line_has_key(lines[k], key) && ++seen == occurrence) return k;
  }
  ADD_FAILURE() << "the base case has no line number " << occurrence << " setting '" << key << "'";
  return std::nullopt;
}

/// An edit of the case text.
using Edit = std::function<std::string(const std::string&)>;

/// Replaces the occurrence-th line that sets `key` by `line`.
Edit set(std::string key, std::string line, int occurrence = 1) {
  return [=](const std::string& text) {
    auto lines = split_lines(text);
    if (auto k = find_key_line(lines, key, occurrence)) lines[*k] = line;
    return join_lines(lines);
  };
}

/// Inserts `line` after the occurrence-th line that sets `key`.
Edit insert_after(std::string key, std::string line, int occurrence = 1) {
  return [=](const std::string& text) {
    auto lines = split_lines(text);
    if (auto k = find_key_line(lines, key, occurrence))
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(*k + 1), line);
    return join_lines(lines);
  };
}

/// Deletes the first line that sets `key`.
Edit remove(std::string key) {
  return [=](const std::string& text) {
    auto lines = split_lines(text);
    if (auto k = find_key_line(lines, key, 1)) lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(*k));
    return join_lines(lines);
  };
}

/// Adds text at the end of the file.
Edit append(std::string more) {
  return [=](const std::string& text) { return text + "\n" + more; };
}

/// `line` followed by the marker the test looks for.
std::string marked(const std::string& line) {
  return line + "  " + std::string(kMarker);
}

/// cases/plate-elastic.toml with subdivisions = 8 and steps = 20.
std::string small_base_case() {
  std::string text = read_file(fs::path(LATDEM_SOURCE_DIR) / "cases" / "plate-elastic.toml");
  EXPECT_FALSE(text.empty()) << "cannot read cases/plate-elastic.toml";
  text = set("subdivisions", "subdivisions = 8")(text);
  text = set("steps", "steps = 20")(text);
  return text;
}

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

/// The text with 1-based line numbers, for failure messages.
std::string numbered(const std::string& text) {
  std::string out;
  const auto lines = split_lines(text);
  for (std::size_t k = 0; k < lines.size(); ++k) out += std::to_string(k + 1) + ": " + lines[k] + "\n";
  return out;
}

/// 1-based number of the line holding the marker, if any.
std::optional<std::size_t> marked_line(const std::string& text) {
  const auto lines = split_lines(text);
  for (std::size_t k = 0; k < lines.size(); ++k)
    if (lines[k].find(kMarker) != std::string::npos) return k + 1;
  return std::nullopt;
}

struct BadInput {
  std::string name{};                   ///< test name: letters, digits, '_'
  std::vector<Edit> edits{};            ///< applied in order to the small base case
  std::vector<std::string> expected{};  ///< substrings the output must contain
  std::string extra_args{};             ///< appended to `run CASE --out OUT -q`
  std::string out{};                    ///< --out folder; empty: <tempdir>/out
  std::string case_arg = "case.toml";
  bool user_file_in_out = false;  ///< out exists beforehand and holds notes.txt
  bool latdem_error_line = true;  ///< the message is latdem's "latdem: error: ..." (not CLI11's)
  double max_seconds = 0.0;       ///< > 0: the refusal must come this fast
};

void PrintTo(const BadInput& c, std::ostream* os) {
  *os << c.name;
}

std::vector<BadInput> bad_inputs() {
  std::vector<BadInput> v;
  const auto add = [&](BadInput c) { v.push_back(std::move(c)); };

  // ---- TOML itself --------------------------------------------------------------
  add({.name = "toml_syntax_error",
       .edits = {set("density", marked("density = = 2500.0"))},
       .expected = {"TOML syntax error"}});
  add({.name = "duplicate_key",
       .edits = {insert_after("density", marked("density = 2400.0"))},
       .expected = {"density", "TOML syntax error"}});

  // ---- unknown keys -------------------------------------------------------------
  add({.name = "unknown_top_level_key",
       .edits = {set("title", marked("titl = \"Section 4\""))},
       .expected = {"titl", "unknown key", "did you mean 'title'"}});
  // The typo replaces the real key: the user must hear about the typo, not only
  // that poisson_ratio is missing.
  add({.name = "unknown_key_in_material",
       .edits = {set("poisson_ratio", marked("poisson_ration = 0.33"))},
       .expected = {"material.poisson_ration", "did you mean 'poisson_ratio'"}});
  add({.name = "shortened_key_in_material",
       .edits = {set("youngs_modulus", marked("youngs = 17.1e9"))},
       .expected = {"material.youngs", "unknown key", "did you mean 'youngs_modulus'"}});
  add({.name = "unknown_key_in_material_beside_the_right_one",
       .edits = {insert_after("poisson_ratio", marked("poisson_ration = 0.25"))},
       .expected = {"material.poisson_ration", "did you mean 'poisson_ratio'"}});

  // ---- wrong types and non-finite numbers -------------------------------------
  add({.name = "string_for_youngs_modulus",
       .edits = {set("youngs_modulus", marked("youngs_modulus = \"17.1e9\""))},
       .expected = {"material.youngs_modulus", "expected a number"}});
  add({.name = "integer_array_for_thickness",
       .edits = {set("thickness", marked("thickness = [1, 2]"))},
       .expected = {"plate.thickness", "expected a number"}});
  add({.name = "nan_youngs_modulus",
       .edits = {set("youngs_modulus", marked("youngs_modulus = nan"))},
       .expected = {"material.youngs_modulus", "finite"}});
  add({.name = "inf_density",
       .edits = {set("density", marked("density = inf"))},
       .expected = {"material.density", "finite"}});

  // ---- material -----------------------------------------------------------------
  add({.name = "youngs_modulus_zero",
       .edits = {set("youngs_modulus", marked("youngs_modulus = 0.0"))},
       .expected = {"material.youngs_modulus", "> 0"}});
  add({.name = "youngs_modulus_negative",
       .edits = {set("youngs_modulus", marked("youngs_modulus = -17.1e9"))},
       .expected = {"material.youngs_modulus", "> 0"}});
  add({.name = "poisson_ratio_one_half",
       .edits = {set("poisson_ratio", marked("poisson_ratio = 0.5"))},
       .expected = {"material.poisson_ratio", "(-1, 0.5)"}});
  add({.name = "poisson_ratio_minus_one",
       .edits = {set("poisson_ratio", marked("poisson_ratio = -1.0"))},
       .expected = {"material.poisson_ratio", "(-1, 0.5)"}});
  add({.name = "poisson_ratio_0_7",
       .edits = {set("poisson_ratio", marked("poisson_ratio = 0.7"))},
       .expected = {"material.poisson_ratio", "(-1, 0.5)"}});
  add({.name = "normal_shear_with_poisson_ratio_0_4",
       .edits = {set("poisson_ratio", "poisson_ratio = 0.4"), set("model", marked("model = \"normal_shear\""))},
       .expected = {"springs.model", "normal_shear", "1/3", "material.poisson_ratio"}});
  add({.name = "normal_shear_plane_strain_poisson_ratio_0_3",
       .edits = {set("poisson_ratio", "poisson_ratio = 0.3"), set("plane", "plane = \"strain\""),
                 set("model", marked("model = \"normal_shear\""))},
       .expected = {"springs.model", "plane strain", "1/4"}});
  add({.name = "k2_with_poisson_ratio_zero",
       .edits = {set("poisson_ratio", "poisson_ratio = 0.0"), set("model", marked("model = \"k2\""))},
       .expected = {"springs.model", "k2", "poisson_ratio > 0"}});
  add({.name = "density_zero",
       .edits = {set("density", marked("density = 0.0"))},
       .expected = {"material.density", "> 0"}});
  add({.name = "density_negative",
       .edits = {set("density", marked("density = -2500.0"))},
       .expected = {"material.density", "> 0"}});
  add({.name = "thickness_zero",
       .edits = {set("thickness", marked("thickness = 0.0"))},
       .expected = {"plate.thickness", "> 0"}});

  // ---- lattice ------------------------------------------------------------------
  add({.name = "subdivisions_one",
       .edits = {set("subdivisions", marked("subdivisions = 1"))},
       .expected = {"lattice.subdivisions", "[2, 1e8]"}});
  add({.name = "subdivisions_and_spacing",
       .edits = {insert_after("subdivisions", marked("spacing = 0.05"))},
       .expected = {"lattice.spacing", "not both"}});
  add({.name = "neither_subdivisions_nor_spacing",
       .edits = {remove("subdivisions"), set("[lattice]", marked("[lattice]"))},
       .expected = {"lattice.subdivisions", "lattice.spacing", "missing key"}});
  add({.name = "lattice_too_large_for_memory",
       .edits = {set("subdivisions", marked("subdivisions = 100000000"))},
       .expected = {"lattice.subdivisions", "GiB"},
       .max_seconds = 10.0});

  // ---- time -------------------------------------------------------------------------
  add({.name = "dt_zero", .edits = {set("dt", marked("dt = 0.0"))}, .expected = {"time.dt", "> 0"}});
  add({.name = "dt_negative", .edits = {set("dt", marked("dt = -4.538e-8"))}, .expected = {"time.dt", "> 0"}});
  add({.name = "dt_above_stability_bound",
       .edits = {set("dt", marked("dt = 1e-3"))},
       .expected = {"time.dt", "dt = 0.001 s", "stability bound"}});
  add({.name = "dt_string",
       .edits = {set("dt", marked("dt = \"fast\""))},
       .expected = {"time.dt", "\"fast\"", "\"auto\""}});
  add({.name = "steps_and_end_time",
       .edits = {insert_after("steps", marked("end_time = 1.0e-6"))},
       .expected = {"time.end_time", "time.steps", "not both"}});
  add({.name = "steps_zero", .edits = {set("steps", marked("steps = 0"))}, .expected = {"time.steps", "[1, 1e12]"}});
  // ---- solver = "static" ---------------------------------------------------------
  const auto statics = set("title", "solver = \"static\"");
  add({.name = "static_finite_kinematics",
       .edits = {statics, set("kinematics", marked("kinematics = \"finite\""))},
       .expected = {"springs.kinematics", "solver = \"static\"", "small-kinematics"}});
  add({.name = "static_damping",
       .edits = {statics, insert_after("steps", marked("damping = 100.0"))},
       .expected = {"time.damping", "solver = \"static\"", "no velocities"}});
  add({.name = "static_initial_velocity",
       .edits = {statics, append("[[initial_velocities]]\n" + marked("nodes = \"all\"") + "\nvelocity = [1.0, 0.0]")},
       .expected = {"initial_velocities", "at rest"}});
  add({.name = "static_rotation_free",
       // A pin at (0, 0) and a roller at (0.4, 0) that holds ux alone: the rotation about the pin is free.
       .edits = {statics, set("name", marked("name = \"AB\""), 1), set("nodes", "nodes = \"pin\"", 1),
                 set("nodes", "nodes = \"pin2\"", 2), set("uy", "uy = \"free\"", 2),
                 append("[node_sets]\npin = { circle = { centre = [0.0, 0.0], radius = 1e-4 } }\n"
                        "pin2 = { circle = { centre = [0.4, 0.0], radius = 1e-4 } }")},
       .expected = {"walls", "rotation or a mechanism free"}});
  add({.name = "static_fracture_without_stop",
       .edits = {statics, append("[fracture]\nstrength = 1.0e8")},
       .expected = {"stop", "sequentially linear analysis", "stop.breaks"}});
  add({.name = "static_softening",
       .edits = {statics, append("[fracture]\nstrength = 1.0e8\nsoftening = \"linear\"\nsoftening_length = 1.0e-5\n"
                                 "[stop]\nbreaks = 10")},
       .expected = {"fracture.softening", "Rots"}});
  add({.name = "static_fracture_dead_load",
       .edits = {statics, append("[fracture]\nstrength = 1.0e8\n[stop]\nbreaks = 10\n[[loads]]\n" +
                                 marked("name = \"P\"") + "\nnodes = \"left\"\nforce = [1.0, 0.0]")},
       .expected = {"loads[0].factor", "must start at 0", "not at 1"}});
  add({.name = "static_teeth_out_of_range",
       .edits = {statics, append("[fracture]\nstrength = 1.0e8\n" + marked("teeth = 1") + "\n[stop]\nbreaks = 10")},
       .expected = {"fracture.teeth", "[2, 1000]", "got 1"}});
  add({.name = "teeth_without_a_saw_tooth",
       .edits = {append("[fracture]\nstrength = 1.0e8\n" + marked("teeth = 20"))},
       .expected = {"fracture.teeth", "solver = \"static\"", "triangle_springs"}});
  add({.name = "damping_negative",
       .edits = {insert_after("steps", marked("damping = -1.0"))},
       .expected = {"time.damping", ">= 0"}});

  // ---- walls and probes ---------------------------------------------------------
  add({.name = "wall_on_empty_node_set",
       .edits = {append("[node_sets]\nempty = { box = { min = [1.0, 1.0], max = [1.1, 1.1] } }\n"),
                 set("nodes", marked("nodes = \"empty\""))},
       .expected = {"walls[0].nodes", "'empty'", "holds no lattice node"}});
  add({.name = "wall_on_undefined_node_set",
       .edits = {set("nodes", marked("nodes = \"lefft\""))},
       .expected = {"walls[0].nodes", "'lefft'", "did you mean 'left'"}});
  add({.name = "wall_with_both_components_free",
       .edits = {set("ux", "ux = \"free\""), set("uy", "uy = \"free\""), set("[[walls]]", marked("[[walls]]"))},
       .expected = {"walls[0]", "both are free"}});
  add({.name = "probe_outside_plate",
       .edits = {set("at", marked("at = [0.5, 0.05]"))},
       .expected = {"probes[0].at", "outside the specimen"}});
  add({.name = "two_walls_prescribe_same_component",
       .edits = {append("[[walls]]\nname = \"AB2\"\n" + marked("nodes = \"left\"") + "\nux = \"fixed\"\n")},
       .expected = {"walls[2].nodes", "'AB'", "'AB2'", "both prescribe ux"}});
  add({.name = "ramp_with_zero_velocity",
       .edits = {set("ux", marked("ux = { velocity = 0.0, end_displacement = -2.0e-3 }"), 2)},
       .expected = {"walls[1].ux.velocity", "must not be 0"}});
  add({.name = "ramp_end_displacement_with_wrong_sign",
       .edits = {set("ux", marked("ux = { velocity = -1.0, end_displacement = 2.0e-3 }"), 2)},
       .expected = {"walls[1].ux.end_displacement", "sign of velocity"}});

  // ---- springs ------------------------------------------------------------------
  add({.name = "unknown_spring_model",
       .edits = {set("model", marked("model = \"k3\""))},
       .expected = {"springs.model", "'k3'", "k1, k2, normal_shear"}});
  add({.name = "unknown_kinematics",
       .edits = {set("kinematics", marked("kinematics = \"large\""))},
       .expected = {"springs.kinematics", "'large'", "small, finite"}});
  add({.name = "finite_kinematics_with_normal_shear",
       .edits = {set("model", "model = \"normal_shear\""), set("kinematics", marked("kinematics = \"finite\""))},
       .expected = {"springs.kinematics", "normal_shear"}});

  // ---- output folder --------------------------------------------------------------
  add({.name = "unwritable_output_folder", .expected = {"output.dir"}, .out = "/proc/latdem-x"});
  add({.name = "output_folder_with_user_file",
       .expected = {"output.dir", "no latdem run wrote"},
       .user_file_in_out = true});

  // ---- command line -------------------------------------------------------------
  add({.name = "set_unknown_key",
       .expected = {"--set material.poisson_ration=0.2", "material.poisson_ration", "did you mean 'poisson_ratio'"},
       .extra_args = "--set material.poisson_ration=0.2"});
  add({.name = "set_without_equals",
       .expected = {"--set material.poisson_ratio", "key=value"},
       .extra_args = "--set material.poisson_ratio"});
  add({.name = "set_index_out_of_range",
       .expected = {"--set walls[5].ux=fixed", "walls[5]", "no element [5]"},
       .extra_args = "--set 'walls[5].ux=fixed'"});
  add({.name = "unknown_option",
       .expected = {"--frobnicate"},
       .extra_args = "--frobnicate",
       .latdem_error_line = false});
  add({.name = "missing_case_file", .expected = {"missing.toml", "cannot open"}, .case_arg = "missing.toml"});
  return v;
}

class BadInputTest : public testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, ExitsWithStatus2NamesTheKeyAndWritesNothing) {
  const BadInput& c = GetParam();
  TempDir dir("bad-input");
  std::string text = small_base_case();
  for (const Edit& edit : c.edits) text = edit(text);
  write_text(dir.path() / "case.toml", text);

  const fs::path out = c.out.empty() ? dir.path() / "out" : fs::path(c.out);
  if (c.user_file_in_out) {
    fs::create_directories(out);
    write_text(out / "notes.txt", kUserNotes);
  }
  const std::string arguments = "run " + c.case_arg + " --out '" + out.string() + "' -q " + c.extra_args;
  const auto start = std::chrono::steady_clock::now();
  const auto result = run_latdem(arguments, dir.path());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  SCOPED_TRACE("latdem " + arguments + "\n--- case.toml ---\n" + numbered(text) + "--- output ---\n" + result.output);

  EXPECT_EQ(result.exit_status, 2);
  if (c.latdem_error_line) EXPECT_TRUE(contains(result.output, "latdem: error: "));
  for (const auto& s : c.expected) EXPECT_TRUE(contains(result.output, s)) << "output lacks: " << s;
  if (const auto line = marked_line(text)) {
    const std::string where = "case.toml:" + std::to_string(*line) + ":";
    EXPECT_TRUE(contains(result.output, where)) << "output lacks the error's place: " << where;
  }
  if (c.max_seconds > 0.0) EXPECT_LT(seconds, c.max_seconds);

  if (c.user_file_in_out) {
    // The user's folder is left as it was: notes.txt alone, unchanged.
    EXPECT_EQ(read_file(out / "notes.txt"), kUserNotes);
    std::vector<std::string> entries;
    for (const auto& e : fs::directory_iterator(out)) entries.push_back(e.path().filename().string());
    EXPECT_EQ(entries, std::vector<std::string>{"notes.txt"});
  } else {
    EXPECT_FALSE(fs::exists(out)) << out << " was created";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInputTest, testing::ValuesIn(bad_inputs()),
                         [](const testing::TestParamInfo<BadInput>& case_info) { return case_info.param.name; });

// Control: the same small base case, unbroken, runs and writes its results, so
// the table above cannot pass by every run failing.
TEST(BadInputControl, SmallBaseCaseRunsAndWritesSummary) {
  TempDir dir("bad-input-control");
  write_text(dir.path() / "case.toml", small_base_case());
  const fs::path out = dir.path() / "out";
  const auto result = run_latdem("run case.toml --out '" + out.string() + "'", dir.path());
  SCOPED_TRACE(result.output);
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "history.csv"));
  EXPECT_TRUE(contains(result.output, "nx = 8")) << "the base case was not made small";
}

// Control for the marker: a marked comment on a valid line changes nothing.
TEST(BadInputControl, MarkerCommentIsHarmless) {
  TempDir dir("bad-input-marker");
  write_text(dir.path() / "case.toml", set("density", marked("density = 2500.0"))(small_base_case()));
  const auto result = run_latdem("check case.toml", dir.path());
  SCOPED_TRACE(result.output);
  EXPECT_EQ(result.exit_status, 0);
}

}  // namespace
