#include "latdem_io/case/case_schema.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>

namespace latdem::io {
namespace {

constexpr std::array kKeys{keys::title,
                           keys::solver,
                           keys::plate,
                           keys::domain,
                           keys::lattice,
                           keys::material,
                           keys::springs,
                           keys::time,
                           keys::fracture,
                           keys::stop,
                           keys::defects,
                           keys::node_sets,
                           keys::walls,
                           keys::loads,
                           keys::initial_velocities,
                           keys::probes,
                           keys::output,
                           keys::length,
                           keys::height,
                           keys::thickness,
                           keys::parts,
                           keys::part_kind,
                           keys::part_cut,
                           keys::part_vertices,
                           keys::part_min,
                           keys::part_max,
                           keys::part_centre,
                           keys::part_radius,
                           keys::part_from,
                           keys::part_to,
                           keys::part_width,
                           keys::subdivisions,
                           keys::spacing,
                           keys::rows,
                           keys::bands,
                           keys::boundary,
                           keys::lattice_kind,
                           keys::angle,
                           keys::origin,
                           keys::file,
                           keys::element_size,
                           keys::lattice_seed,
                           keys::youngs_modulus,
                           keys::poisson_ratio,
                           keys::density,
                           keys::plane,
                           keys::model,
                           keys::kinematics,
                           keys::dt,
                           keys::safety,
                           keys::steps,
                           keys::end_time,
                           keys::damping,
                           keys::strength,
                           keys::fracture_energy,
                           keys::tensile_strength,
                           keys::softening,
                           keys::criterion,
                           keys::compressive_strength,
                           keys::friction_angle,
                           keys::softening_length,
                           keys::teeth,
                           keys::distribution,
                           keys::alpha,
                           keys::standard_deviation,
                           keys::weibull_modulus,
                           keys::fracture_seed,
                           keys::stop_load_fraction,
                           keys::stop_wall,
                           keys::stop_breaks,
                           keys::stop_crack_spans,
                           keys::defect_kind,
                           keys::defect_centre,
                           keys::defect_radius,
                           keys::defect_from,
                           keys::defect_to,
                           keys::defect_box,
                           keys::defect_circle,
                           keys::defect_factor,
                           keys::node_set_entry,
                           keys::wall_name,
                           keys::wall_nodes,
                           keys::ux,
                           keys::uy,
                           keys::load_name,
                           keys::load_nodes,
                           keys::force,
                           keys::traction,
                           keys::load_factor,
                           keys::velocity_nodes,
                           keys::velocity,
                           keys::probe_name,
                           keys::at,
                           keys::on,
                           keys::dir,
                           keys::history_interval,
                           keys::snapshot_interval,
                           keys::vtu};

/// A Markdown table cell: a '|' inside it is escaped.
std::string cell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

bool is_array_of_tables(std::string_view table) {
  return table.ends_with("[]");
}

}  // namespace

std::string dotted_name(const CaseKey& key) {
  return key.table.empty() ? std::string(key.name) : fmt::format("{}.{}", key.table, key.name);
}

std::span<const CaseKey> case_keys() {
  return kKeys;
}

std::vector<std::string_view> case_tables() {
  std::vector<std::string_view> tables;
  for (const CaseKey& k : kKeys)
    if (std::find(tables.begin(), tables.end(), k.table) == tables.end()) tables.push_back(k.table);
  return tables;
}

std::vector<CaseKey> table_keys(std::string_view table) {
  std::vector<CaseKey> out;
  for (const CaseKey& k : kKeys)
    if (k.table == table) out.push_back(k);
  return out;
}

std::string table_heading(std::string_view table) {
  if (table.empty()) return "Top level";
  if (is_array_of_tables(table)) return fmt::format("[[{}]]", table.substr(0, table.size() - 2));
  return fmt::format("[{}]", table);
}

std::string key_cell(const CaseKey& key) {
  const std::string full = key.table.empty() ? std::string(key.name) : fmt::format("{}.{}", key.table, key.name);
  // A table's name, as its header in a case file would be (the top level's
  // own tables without the prefix).
  const std::string_view shown = key.table.empty() ? key.name : std::string_view(full);
  if (key.type == "table") return fmt::format("`[{}]`", shown);
  if (key.type == "array of tables") return fmt::format("`[[{}]]`", shown);
  return fmt::format("`{}`", key.name);
}

std::string keys_markdown(std::string_view table) {
  std::string out = fmt::format("## {}\n\n", table_heading(table));
  out += "| Key | Type | Unit | Required / default | Allowed | Meaning |\n";
  out += "|---|---|---|---|---|---|\n";
  for (const CaseKey& k : kKeys) {
    if (k.table != table) continue;
    out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", key_cell(k), cell(k.type), cell(k.unit), cell(k.fallback),
                       cell(k.allowed), cell(k.meaning));
  }
  return out;
}

namespace {

/// `text` without Markdown's backquotes and escapes.
std::string plain(std::string_view text) {
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    if (text[k] == '`') continue;
    if (text[k] == '\\' && k + 1 < text.size()) ++k;
    out += text[k];
  }
  return out;
}

/// `text` in lines of at most `width` columns (a longer word alone on its
/// line), each starting with `indent`.
std::string wrapped(const std::string& text, std::size_t width, const std::string& indent) {
  std::string out, line;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find(' ', at);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(at, end - at);
    at = end + 1;
    if (word.empty()) continue;
    if (!line.empty() && indent.size() + line.size() + 1 + word.size() > width) {
      out += indent + line + "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) out += indent + line + "\n";
  return out;
}

}  // namespace

std::string keys_plain(std::string_view table, std::size_t width) {
  std::string out = table_heading(table) + "\n";
  for (const CaseKey& k : kKeys) {
    if (k.table != table) continue;
    std::string facts = plain(k.type);
    if (k.unit != "-") facts += ", " + plain(k.unit);
    facts += "; " + plain(k.fallback);
    if (!k.allowed.empty()) facts += "; " + plain(k.allowed);
    out += wrapped(plain(key_cell(k)) + "  (" + facts + ")", width, "  ");
    out += wrapped(plain(k.meaning), width, "      ");
  }
  return out;
}

std::optional<std::string_view> find_case_table(std::string_view argument) {
  if (argument == "top" || argument.empty()) return std::string_view();
  std::string name(argument);
  // [[walls]] and [material] as a case file heads them; walls for walls[].
  while (name.starts_with('[') && name.ends_with(']') && name.size() >= 2) name = name.substr(1, name.size() - 2);
  for (const std::string_view table : case_tables()) {
    if (table.empty()) continue;
    if (table == name || (is_array_of_tables(table) && table.substr(0, table.size() - 2) == name)) return table;
  }
  return std::nullopt;
}

}  // namespace latdem::io
