// The case schema (latdem_io/case/case_schema.hpp) is the one description of the
// case file's keys: docs/case-files.md agrees with it, the enum words it
// lists are the loader's, the resolved-case writer writes only its keys, and
// the loader reads every one of them by its entry (a misspelled key is
// refused with the schema's name suggested).
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "latdem/springs/spring_model.hpp"
#include "latdem_io/case/case_names.hpp"
#include "latdem_io/case/case_schema.hpp"
#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/setup/case_setup.hpp"
#include "support/files.hpp"

using namespace latdem;
using namespace latdem::io;

namespace {

const std::filesystem::path kSource = LATDEM_SOURCE_DIR;

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

/// The cells of a Markdown table row, '\|' kept inside a cell.
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t k = 1; k < line.size(); ++k) {
    if (line[k] == '|' && line[k - 1] != '\\') {
      cells.push_back(trim(cell));
      cell.clear();
    } else {
      cell += line[k];
    }
  }
  return cells;
}

/// The key a Key cell names: `dt` -> dt, `[plate]` -> plate, `[[domain.parts]]` -> parts.
std::string key_of(const std::string& cell) {
  std::string k = cell;
  std::erase(k, '`');
  std::erase(k, '[');
  std::erase(k, ']');
  const auto dot = k.rfind('.');
  return dot == std::string::npos ? k : k.substr(dot + 1);
}

/// The schema table a heading names: "Top level" -> "", "[lattice]" ->
/// lattice, "[[walls]]" -> walls[]; nullopt for any other heading.
std::optional<std::string> table_of_heading(const std::string& heading) {
  if (heading == "Top level") return std::string();
  if (heading.starts_with("[[") && heading.ends_with("]]")) return heading.substr(2, heading.size() - 4) + "[]";
  if (heading.starts_with("[") && heading.ends_with("]")) return heading.substr(1, heading.size() - 2);
  return std::nullopt;
}

struct DocsRow {
  std::vector<std::string> cells;  ///< Key, Type, Unit, Required / default, Allowed, Meaning
  int line = 0;
};

/// The key tables of docs/case-files.md by schema table: the rows of every
/// table headed "| Key | ..." under a heading that names a table (a ###
/// heading that names none belongs to the ## one above it).
std::map<std::string, std::vector<DocsRow>> docs_key_tables() {
  std::istringstream in(test::read_file(kSource / "docs/case-files.md"));
  std::map<std::string, std::vector<DocsRow>> tables;
  std::optional<std::string> section, subsection;
  std::string line;
  int number = 0;
  bool in_key_table = false;
  bool in_code = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.starts_with("```")) in_code = !in_code;
    if (in_code) continue;
    if (line.starts_with("## ")) {
      section = table_of_heading(line.substr(3));
      subsection.reset();
    } else if (line.starts_with("### ")) {
      subsection = table_of_heading(line.substr(4));
    }
    const std::optional<std::string> table = subsection ? subsection : section;
    if (!line.starts_with("|")) {
      in_key_table = false;
      continue;
    }
    const auto cells = cells_of(line);
    if (cells.front() == "Key") {
      in_key_table = table.has_value();
      if (in_key_table) {
        EXPECT_EQ(cells, (std::vector<std::string>{"Key", "Type", "Unit", "Required / default", "Allowed", "Meaning"}))
            << "docs/case-files.md:" << number << ": a key table has the schema's columns";
      }
      continue;
    }
    if (!in_key_table || cells.front().starts_with("---")) continue;
    tables[*table].push_back({cells, number});
  }
  return tables;
}

TEST(CaseSchema, KeysAreUniqueWithinTheirTable) {
  std::set<std::pair<std::string_view, std::string_view>> seen;
  for (const CaseKey& k : case_keys()) {
    EXPECT_TRUE(seen.emplace(k.table, k.name).second) << k.table << "." << k.name;
    EXPECT_FALSE(k.name.empty());
    EXPECT_FALSE(k.type.empty()) << k.name;
    EXPECT_FALSE(k.unit.empty()) << k.name;
    EXPECT_FALSE(k.fallback.empty()) << k.name;
    EXPECT_FALSE(k.meaning.empty()) << k.name;
  }
}

TEST(CaseSchema, DocsKeyTablesEqualTheSchema) {
  const auto docs = docs_key_tables();
  for (const std::string_view table : case_tables()) {
    const std::string heading = table_heading(table);
    const auto found = docs.find(std::string(table));
    ASSERT_NE(found, docs.end()) << "docs/case-files.md has no key table under '" << heading << "'";
    std::set<std::string> documented;
    for (const DocsRow& row : found->second) {
      ASSERT_EQ(row.cells.size(), 6u) << "docs/case-files.md:" << row.line;
      const std::string name = key_of(row.cells[0]);
      EXPECT_TRUE(documented.insert(name).second) << "docs/case-files.md:" << row.line << ": " << name << " twice";
      const auto keys = table_keys(table);
      const auto entry = std::find_if(keys.begin(), keys.end(), [&](const CaseKey& k) { return k.name == name; });
      if (entry == keys.end()) {
        ADD_FAILURE() << "docs/case-files.md:" << row.line << ": '" << name << "' under " << heading
                      << " is not a schema key";
        continue;
      }
      const std::string where = "docs/case-files.md:" + std::to_string(row.line) + ": " + heading + " " + name;
      EXPECT_EQ(row.cells[0], key_cell(*entry)) << where;
      EXPECT_EQ(row.cells[1], entry->type) << where << ": Type";
      EXPECT_EQ(row.cells[2], entry->unit) << where << ": Unit";
      EXPECT_EQ(row.cells[3], entry->fallback) << where << ": Required / default";
      EXPECT_EQ(row.cells[4], entry->allowed) << where << ": Allowed";
    }
    std::set<std::string> schema;
    for (const CaseKey& k : table_keys(table)) schema.emplace(k.name);
    EXPECT_EQ(documented, schema) << "the keys of " << heading;
  }
  for (const auto& [table, rows] : docs) {
    const auto tables = case_tables();
    EXPECT_NE(std::find(tables.begin(), tables.end(), table), tables.end())
        << "docs/case-files.md:" << rows.front().line << ": a key table of '" << table << "', not a schema table";
  }
}

/// `"a"`, `"b"`: how `allowed` lists a table's words.
template <class Words>
std::string quoted(const Words& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "`\"" : ", `\"") + std::string(w) + "\"`";
  return out;
}

/// The words `allowed` lists before any remark after a ';'.
std::string listed(const CaseKey& key) {
  return std::string(key.allowed.substr(0, key.allowed.find(';')));
}

TEST(CaseSchema, AllowedWordsAreTheLoadersTables) {
  EXPECT_EQ(listed(keys::solver), quoted(case_names(kSolverNames)));
  EXPECT_EQ(listed(keys::lattice_kind), quoted(case_names(kLatticeKindNames)));
  EXPECT_EQ(listed(keys::boundary), quoted(case_names(kBoundaryNames)));
  EXPECT_EQ(listed(keys::plane), quoted(case_names(kPlaneNames)));
  EXPECT_EQ(listed(keys::kinematics), quoted(case_names(kKinematicsNames)));
  EXPECT_EQ(listed(keys::distribution), quoted(case_names(kDistributionNames)));
  std::vector<std::string_view> models;
  for (const auto& m : spring_models()) models.push_back(m.name);
  EXPECT_EQ(listed(keys::model), quoted(models));
}

/// The case files of cases/ (not the study file).
std::vector<std::filesystem::path> case_files() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(kSource / "cases"))
    if (e.path().extension() == ".toml" && !toml::parse_file(e.path().string()).contains("case"))
      files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

/// Every key of `t` (at schema table `table`) is a schema key; the tables
/// the schema describes are walked into.
void expect_schema_keys(const toml::table& t, const std::string& table, const std::string& file) {
  const auto tables = case_tables();
  const auto described = [&](const std::string& path) {
    return std::find(tables.begin(), tables.end(), path) != tables.end();
  };
  const auto keys = table_keys(table);
  for (auto&& [k, v] : t) {
    // NAME stands for any name the user chooses ([node_sets]).
    const bool known = std::any_of(keys.begin(), keys.end(),
                                   [&](const CaseKey& entry) { return entry.name == k.str() || entry.name == "NAME"; });
    EXPECT_TRUE(known) << file << ": the resolved case writes '" << k.str() << "' in table '" << table
                       << "', not a schema key";
    const std::string path = table.empty() ? std::string(k.str()) : table + "." + std::string(k.str());
    if (const auto* sub = v.as_table(); sub && described(path)) expect_schema_keys(*sub, path, file);
    if (const auto* array = v.as_array(); array && described(path + "[]"))
      for (const auto& entry : *array)
        if (const auto* sub = entry.as_table()) expect_schema_keys(*sub, path + "[]", file);
  }
}

TEST(CaseSchema, ResolvedCaseWritesOnlySchemaKeys) {
  const auto files = case_files();
  ASSERT_GE(files.size(), 8u);
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    const CaseSpec spec = load_case(file);
    const std::string text = resolved_case_toml(spec, build_case(spec));
    expect_schema_keys(toml::parse(text), "", file.filename().string());
  }
}

// ---- every key is read by its schema name -------------------------------------

/// Cases that between them give every schema key: each parses as it is.
const std::string kPlateCase = R"(
title = "every key of a plate case"
solver = "dem"
[plate]
length = 0.4
height = 0.1
thickness = 0.01
[lattice]
kind = "hex"
subdivisions = 20
rows = 5
bands = 2
boundary = "paper"
[material]
youngs_modulus = 1e10
poisson_ratio = 0.25
density = 2500.0
plane = "stress"
[springs]
model = "k2"
kinematics = "small"
[time]
dt = "auto"
safety = 0.5
steps = 10
damping = 0.0
[fracture]
strength = 1e6
distribution = "gaussian"
alpha = 0.2
standard_deviation = 1e5
seed = 3
[stop]
load_fraction = 0.05
wall = "AB"
breaks = 100
crack_spans = true
[[defects]]
kind = "hole"
centre = [0.2, 0.05]
radius = 0.01
[[defects]]
kind = "slit"
from = [0.1, 0.02]
to = [0.1, 0.06]
[[defects]]
kind = "weak_zone"
box = { min = [0.3, 0.0], max = [0.35, 0.1] }
factor = 0.5
[[defects]]
kind = "weak_zone"
circle = { centre = [0.05, 0.05], radius = 0.01 }
factor = 0.5
[node_sets]
middle = { box = { min = [0.15, 0.0], max = [0.25, 0.1] } }
[[walls]]
name = "AB"
nodes = "left"
ux = "fixed"
uy = "free"
[[loads]]
name = "F"
nodes = "top"
force = [0.0, -1.0]
factor = [[0.0, 0.0], [1.0, 1.0]]
[[loads]]
name = "T"
nodes = "right"
traction = [1.0, 0.0]
[[initial_velocities]]
nodes = "middle"
velocity = [0.0, 1.0]
[[probes]]
name = "E"
at = [0.2, 0.1]
on = "top"
[output]
dir = "results/every-key"
history_interval = 1e-6
snapshot_interval = 0.0
vtu = false
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

const std::string kDomainCase = R"(
[domain]
[[domain.parts]]
kind = "rectangle"
min = [0.0, 0.0]
max = [0.4, 0.1]
[[domain.parts]]
kind = "disc"
centre = [0.1, 0.05]
radius = 0.01
cut = true
[[domain.parts]]
kind = "polygon"
vertices = [[0.2, 0.03], [0.22, 0.03], [0.21, 0.05]]
cut = true
[[domain.parts]]
kind = "notch"
from = [0.3, -0.001]
to = [0.3, 0.03]
width = 0.004
cut = true
[plate]
thickness = 0.01
[lattice]
kind = "hex"
spacing = 0.01
angle = 10.0
origin = [0.0, 0.0]
[material]
youngs_modulus = 1e10
poisson_ratio = 0.25
density = 2500.0
[springs]
model = "triangle_springs"
[time]
dt = 1e-7
end_time = 1e-5
)";

struct BaseCase {
  std::string name;
  std::string text;  ///< the case, or empty to read `file`
  std::filesystem::path file;
};

std::vector<BaseCase> base_cases() {
  const std::string lattice = "kind = \"hex\"\nspacing = 0.01\nangle = 10.0\norigin = [0.0, 0.0]\n";
  return {
      {"plate", kPlateCase, {}},
      {"plate, weibull",
       replaced(kPlateCase, "distribution = \"gaussian\"\nalpha = 0.2\nstandard_deviation = 1e5\n",
                "distribution = \"weibull\"\nweibull_modulus = 6.0\n"),
       {}},
      {"plate, fracture energy",
       replaced(kPlateCase, "strength = 1e6\ndistribution = \"gaussian\"\nalpha = 0.2\nstandard_deviation = 1e5\n",
                "fracture_energy = 40.0\n"),
       {}},
      {"plate, softening to a fracture energy",
       replaced(kPlateCase, "strength = 1e6\n", "strength = 1e6\nsoftening = \"linear\"\nfracture_energy = 40.0\n"),
       {}},
      {"plate, tensile strength", replaced(kPlateCase, "strength = 1e6\n", "tensile_strength = 1e6\n"), {}},
      {"plate, softening over a length",
       replaced(kPlateCase, "strength = 1e6\n", "strength = 1e6\nsoftening = \"linear\"\nsoftening_length = 1e-5\n"),
       {}},
      {"domain, clipped hex", kDomainCase, {}},
      {"domain, random", replaced(kDomainCase, lattice, "kind = \"random\"\nspacing = 0.01\nseed = 4\n"), {}},
      {"domain, meshed", replaced(kDomainCase, lattice, "kind = \"mesh\"\nelement_size = 0.01\n"), {}},
      {"mesh file", {}, kSource / "cases/notched-beam-3pb-mesh.toml"},
      {"softening triangle springs", {}, kSource / "cases/direct-tension-softening.toml"},
      {"softening triangle springs by saw-tooth", R"(solver = "static"
[plate]
length = 0.04
height = 0.08
thickness = 0.01
[lattice]
kind = "random"
spacing = 0.008
seed = 1
[material]
youngs_modulus = 30e9
poisson_ratio = 0.2
density = 2400.0
[springs]
model = "triangle_springs"
[time]
dt = "auto"
end_time = 8e-3
[fracture]
tensile_strength = 3e6
fracture_energy = 100.0
softening = "linear"
teeth = 10
[stop]
load_fraction = 0.3
[[walls]]
name = "bottom"
nodes = "bottom"
ux = "free"
uy = "fixed"
[[walls]]
name = "top"
nodes = "top"
ux = "free"
uy = { velocity = 0.02, end_displacement = 1.0 }
)",
       {}},
  };
}

CaseSpec load(const BaseCase& base, const std::vector<std::string>& overrides = {}) {
  return base.text.empty() ? load_case(base.file, overrides) : parse_case(base.text, base.name, overrides);
}

/// The --set path of the first place in `root` where `key` is given:
/// "material.density", "walls[0].nodes", "domain.parts[2].vertices".
std::optional<std::string> where_given(const toml::table& root, const CaseKey& key) {
  // (table so far, its --set path) pairs, array-of-tables entries spread out.
  std::vector<std::pair<const toml::table*, std::string>> here{{&root, ""}};
  std::string_view rest = key.table;
  while (!rest.empty()) {
    const auto dot = rest.find('.');
    std::string segment(rest.substr(0, dot));
    rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
    const bool array = segment.ends_with("[]");
    if (array) segment.resize(segment.size() - 2);
    std::vector<std::pair<const toml::table*, std::string>> next;
    for (const auto& [t, path] : here) {
      const std::string prefix = path.empty() ? segment : path + "." + segment;
      if (array) {
        if (const auto* a = t->get_as<toml::array>(segment))
          for (std::size_t k = 0; k < a->size(); ++k)
            if (const auto* entry = a->get_as<toml::table>(k))
              next.emplace_back(entry, prefix + "[" + std::to_string(k) + "]");
      } else if (const auto* sub = t->get_as<toml::table>(segment)) {
        next.emplace_back(sub, prefix);
      }
    }
    here = std::move(next);
  }
  for (const auto& [t, path] : here)
    if (t->contains(key.name)) return path.empty() ? std::string(key.name) : path + "." + std::string(key.name);
  return std::nullopt;
}

TEST(CaseSchema, BaseCasesParse) {
  for (const BaseCase& base : base_cases()) {
    SCOPED_TRACE(base.name);
    EXPECT_NO_THROW(load(base));
  }
}

TEST(CaseSchema, EveryKeyIsReadByItsSchemaName) {
  const auto bases = base_cases();
  std::vector<toml::table> parsed;
  for (const BaseCase& base : bases)
    parsed.push_back(base.text.empty() ? toml::parse_file(base.file.string()) : toml::parse(base.text));
  for (const CaseKey& key : case_keys()) {
    // A key given beside its misspelling: the loader reads the key by its
    // schema name, so the misspelling is unknown, and the name suggested.
    // (A NAME of the user's own has no misspelling: another name is another set.)
    if (key.name == "NAME") continue;
    std::optional<std::string> path;
    std::size_t b = 0;
    for (; b < bases.size() && !path; ++b) path = where_given(parsed[b], key);
    if (!path) {
      ADD_FAILURE() << "no base case gives " << table_heading(key.table) << " " << key.name;
      continue;
    }
    const BaseCase& base = bases[b - 1];
    const std::string typo = std::string(key.name) + "x";
    try {
      load(base, {*path + "x=1"});
      ADD_FAILURE() << base.name << ": --set " << *path << "x=1 was accepted";
    } catch (const CaseError& e) {
      EXPECT_EQ(e.message(), "unknown key '" + typo + "' (did you mean '" + std::string(key.name) + "'?)")
          << base.name << ": --set " << *path << "x=1";
    }
  }
}

TEST(CaseSchema, AllowedWordsAreTheOnesTheLoaderAccepts) {
  // Every key whose `allowed` lists words (also those the loader spells
  // itself, a domain part's and a defect's kind): a word not among them is
  // refused with the loader's own list, which is the schema's.
  const auto bases = base_cases();
  std::vector<toml::table> parsed;
  for (const BaseCase& base : bases)
    parsed.push_back(base.text.empty() ? toml::parse_file(base.file.string()) : toml::parse(base.text));
  int checked = 0;
  for (const CaseKey& key : case_keys()) {
    if (!key.allowed.starts_with("`\"")) continue;
    std::vector<std::string> words;
    const std::string list_text = listed(key);
    for (std::string_view rest = list_text; !rest.empty();) {
      const auto open = rest.find("`\"");
      if (open == std::string_view::npos) break;
      const auto close = rest.find("\"`", open + 2);
      words.emplace_back(rest.substr(open + 2, close - open - 2));
      rest = rest.substr(close + 2);
    }
    std::optional<std::string> path;
    std::size_t b = 0;
    for (; b < bases.size() && !path; ++b) path = where_given(parsed[b], key);
    ASSERT_TRUE(path) << key.name;
    try {
      load(bases[b - 1], {*path + "=nonsense"});
      ADD_FAILURE() << *path << " = \"nonsense\" was accepted";
    } catch (const CaseError& e) {
      std::string list;
      for (const auto& w : words) list += (list.empty() ? "" : ", ") + w;
      EXPECT_TRUE(e.message().starts_with("'nonsense' is not one of: " + list)) << *path << ": " << e.message();
    }
    ++checked;
  }
  EXPECT_EQ(checked, 11);
}

TEST(CaseSchema, KeysMarkdownHasOneRowPerKey) {
  const std::string text = keys_markdown("material");
  EXPECT_TRUE(text.starts_with("## [material]\n\n| Key | Type | Unit | Required / default | Allowed | Meaning |\n"));
  for (const CaseKey& k : table_keys("material"))
    EXPECT_NE(text.find("| `" + std::string(k.name) + "` | "), std::string::npos) << k.name;
  EXPECT_EQ(find_case_table("walls"), std::optional<std::string_view>("walls[]"));
  EXPECT_EQ(find_case_table("[[domain.parts]]"), std::optional<std::string_view>("domain.parts[]"));
  EXPECT_EQ(find_case_table("[lattice]"), std::optional<std::string_view>("lattice"));
  EXPECT_EQ(find_case_table("top"), std::optional<std::string_view>(""));
  EXPECT_FALSE(find_case_table("nonsense"));
}

}  // namespace
