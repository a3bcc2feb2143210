#pragma once
// A parameter study: one base case run for every (Poisson's ratio, model)
// pair, DEM spring models and the FEM reference, side by side, with the
// time averages and end values tabulated against FEM (the paper's Figs. 4-7).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace latdem::io {

struct StudySpec {
  std::filesystem::path source;
  std::filesystem::path base_case;  ///< resolved against the study file's folder
  std::vector<double> poisson_ratios;
  std::vector<std::string> models;     ///< spring model names and "fem"
  std::vector<std::string> overrides;  ///< --set lines applied to every run
  std::string probe = "E";
  std::string wall = "AB";
  std::filesystem::path output_dir;
};

/// Reads a study file (TOML); throws CaseError.
StudySpec load_study(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

struct StudyRun {
  double poisson_ratio = 0.0;
  std::string model;
  std::filesystem::path dir;           ///< its result folder
  std::optional<std::string> refused;  ///< why the model cannot take this nu
  std::optional<std::string> notice;   ///< what its results do not show (a lattice nu that is not the material's)
  nlohmann::json summary;              ///< run_case's summary when it ran
};

/// Names a study writes in its folder (replaced by a later study there).
const std::vector<std::string>& study_output_names();

/// Every (nu, model) pair, in table order, each loaded and checked: the ones
/// the model refuses carry why, the others any notice. Throws CaseError for
/// anything but a refusal. Runs nothing.
std::vector<StudyRun> plan_study(const StudySpec& study);

/// What the plan means to the user, before anything runs: how many runs,
/// which are refused and why, which results follow the lattice rather than
/// the material. Lines for the terminal.
std::string study_plan_text(const StudySpec& study, const std::vector<StudyRun>& plan, unsigned threads);

/// Runs the planned pairs on `threads` threads and writes table.csv and
/// table.md in the study's folder, each run's result folder under runs/.
/// Returns the runs, with their summaries.
std::vector<StudyRun> run_study(const StudySpec& study, std::vector<StudyRun> plan, unsigned threads);

}  // namespace latdem::io
