#include "latdem_io/run/study.hpp"

#include <fmt/format.h>
#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "latdem_io/case/toml_reader.hpp"
#include "latdem_io/run/run_case.hpp"
#include "latdem_io/setup/case_setup.hpp"

namespace latdem::io {
namespace {

namespace fs = std::filesystem;

std::string run_name(const std::string& model, double nu) {
  return fmt::format("{}-nu{:.2f}", model, nu);
}

struct Quantity {
  std::string column;  ///< CSV column
  std::string title;   ///< Markdown heading
  double scale;        ///< to the unit shown in Markdown
  std::string unit;
};

std::optional<double> value_of(const StudyRun& run, const StudySpec& study, std::size_t quantity) {
  if (run.refused || run.summary.is_null()) return std::nullopt;
  const auto& probe = run.summary["probes"][study.probe];
  const auto& wall = run.summary["walls"][study.wall];
  switch (quantity) {
    case 0:
      return probe["time_average"]["ux"].get<double>();
    case 1:
      return probe["time_average"]["uy"].get<double>();
    case 2:
      return wall["final_reaction"]["Rx"].get<double>();
    case 3:
      return wall["time_average_reaction"]["Rx"].get<double>();
    default:
      return std::nullopt;
  }
}

const StudyRun* find_run(const std::vector<StudyRun>& runs, const std::string& model, double nu) {
  for (const auto& r : runs)
    if (r.model == model && r.poisson_ratio == nu) return &r;
  return nullptr;
}

void write_tables(const StudySpec& study, const std::vector<StudyRun>& runs) {
  const std::vector<Quantity> quantities = {
      {"uE_average", fmt::format("Time average of u_{} (longitudinal displacement)", study.probe), 1e3, "mm"},
      {"qE_average", fmt::format("Time average of q_{} (transversal displacement)", study.probe), 1e3, "mm"},
      {"R_end", fmt::format("Reaction on {} at the end of the run", study.wall), 1e-3, "kN"},
      {"R_average", fmt::format("Time average of the reaction on {}", study.wall), 1e-3, "kN"},
  };
  const bool has_fem = std::find(study.models.begin(), study.models.end(), "fem") != study.models.end();

  std::ofstream csv(study.output_dir / "table.csv");
  csv << "poisson_ratio,model";
  for (const auto& q : quantities) csv << "," << q.column << (has_fem ? "," + q.column + "_relative_to_fem" : "");
  csv << ",wall_time_s,note\n";
  for (double nu : study.poisson_ratios) {
    const StudyRun* fem = has_fem ? find_run(runs, "fem", nu) : nullptr;
    for (const auto& model : study.models) {
      const StudyRun* run = find_run(runs, model, nu);
      csv << fmt::format("{:.2f},{}", nu, model);
      for (std::size_t k = 0; k < quantities.size(); ++k) {
        const auto v = value_of(*run, study, k);
        const auto ref = fem ? value_of(*fem, study, k) : std::nullopt;
        csv << "," << (v ? fmt::format("{:.10g}", *v) : "");
        if (has_fem) csv << "," << (v && ref ? fmt::format("{:.6g}", (*v - *ref) / std::abs(*ref)) : "");
      }
      csv << "," << (run->refused ? "" : fmt::format("{:.3f}", run->summary["wall_time_s"].get<double>()));
      csv << "," << (run->refused ? "\"" + *run->refused + "\"" : "") << "\n";
    }
  }

  std::ofstream md(study.output_dir / "table.md");
  md << fmt::format("# Study of {}\n\nEach cell: value", study.base_case.filename().string())
     << (has_fem ? ", and in brackets its difference from FEM at the same Poisson's ratio" : "") << ".\n";
  for (std::size_t k = 0; k < quantities.size(); ++k) {
    md << fmt::format("\n## {} ({})\n\n| ν |", quantities[k].title, quantities[k].unit);
    for (const auto& m : study.models) md << " " << m << " |";
    md << "\n|---|";
    for (std::size_t m = 0; m < study.models.size(); ++m) md << "---|";
    md << "\n";
    for (double nu : study.poisson_ratios) {
      const StudyRun* fem = has_fem ? find_run(runs, "fem", nu) : nullptr;
      md << fmt::format("| {:.2f} |", nu);
      for (const auto& model : study.models) {
        const auto v = value_of(*find_run(runs, model, nu), study, k);
        const auto ref = fem ? value_of(*fem, study, k) : std::nullopt;
        if (!v) {
          md << " — |";
        } else if (ref && model != "fem") {
          md << fmt::format(" {:.5g} ({:+.2f} %) |", *v * quantities[k].scale, 100.0 * (*v - *ref) / std::abs(*ref));
        } else {
          md << fmt::format(" {:.5g} |", *v * quantities[k].scale);
        }
      }
      md << "\n";
    }
  }
  std::vector<std::string> refusals;
  for (const auto& r : runs)
    if (r.refused) refusals.push_back(fmt::format("- {} at ν = {:.2f}: {}", r.model, r.poisson_ratio, *r.refused));
  if (!refusals.empty())
    md << "\nNot run (the model refuses the material):\n\n" << fmt::format("{}\n", fmt::join(refusals, "\n"));
}

}  // namespace

StudySpec load_study(const fs::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CaseError(file.string(), "", "cannot open the study file");
  std::stringstream text;
  text << in.rdbuf();
  toml::table root;
  try {
    root = toml::parse(text.str(), file.string());
  } catch (const toml::parse_error& e) {
    throw CaseError(fmt::format("{}:{}:{}", file.string(), e.source().begin.line, e.source().begin.column), "",
                    fmt::format("TOML syntax error: {}", e.description()));
  }
  SourceNames sources(file.string());
  TableReader r(root, "", sources);
  StudySpec s;
  s.source = file;
  s.base_case = file.parent_path() / r.string("case");
  const auto numbers = [&](std::string_view key) {
    std::vector<double> out;
    const toml::array* a = r.optional_array(key);
    if (a == nullptr || a->empty()) r.fail(key, "expected a non-empty array of numbers");
    for (const auto& v : *a) {
      const auto x = as_number(v);
      if (!x || !std::isfinite(*x)) r.fail(key, "expected an array of finite numbers");
      out.push_back(*x);
    }
    return out;
  };
  const auto strings = [&](std::string_view key, bool required) {
    std::vector<std::string> out;
    const toml::array* a = r.optional_array(key);
    if (a == nullptr) {
      if (required) r.fail("", fmt::format("missing key '{}' (an array of strings)", key));
      return out;
    }
    for (const auto& v : *a) {
      if (!v.is_string()) r.fail(key, "expected an array of strings");
      out.push_back(v.as_string()->get());
    }
    return out;
  };
  s.poisson_ratios = numbers("poisson_ratios");
  for (double nu : s.poisson_ratios)
    if (!(nu > -1.0 && nu < 0.5)) r.fail("poisson_ratios", fmt::format("{} is outside (-1, 0.5)", nu));
  s.models = strings("models", true);
  std::vector<std::string> known;
  for (const auto& m : spring_models()) known.emplace_back(m.name);
  known.emplace_back("fem");
  for (const auto& m : s.models) {
    if (std::find(known.begin(), known.end(), m) == known.end())
      r.fail("models", fmt::format("'{}' is not one of: {}{}", m, fmt::join(known, ", "), suggestion(m, known)));
  }
  s.overrides = strings("set", false);
  s.overrides.insert(s.overrides.end(), overrides.begin(), overrides.end());
  s.probe = r.optional_string("probe").value_or("E");
  s.wall = r.optional_string("wall").value_or("AB");
  // [output] dir, as in a case file: one spelling for both kinds of file.
  if (r.has("output_dir"))
    r.fail("output_dir", "the study's folder is written [output] dir = \"...\", as in a case file");
  const toml::table empty;
  const toml::table* output = r.optional_table("output");
  TableReader output_reader(output ? *output : empty, "output", sources);
  s.output_dir = output_reader.optional_string("dir").value_or("results/" + file.stem().string());
  if (s.output_dir.empty()) output_reader.fail("dir", "must not be empty");
  output_reader.finish();
  r.finish();

  // Every run must load: check the base case with the study's overrides now,
  // so a typo stops the study before anything runs.
  const CaseSpec base = load_case(s.base_case, s.overrides);
  const auto has = [](const auto& list, const std::string& name) {
    return std::any_of(list.begin(), list.end(), [&](const auto& x) { return x.name == name; });
  };
  if (!has(base.probes, s.probe)) r.fail("probe", fmt::format("the base case has no probe named '{}'", s.probe));
  if (!has(base.walls, s.wall)) r.fail("wall", fmt::format("the base case has no wall named '{}'", s.wall));
  return s;
}

const std::vector<std::string>& study_output_names() {
  static const std::vector<std::string> names = {"study.toml", "runs", "runs.json", "table.csv", "table.md", "figures"};
  return names;
}

namespace {

/// The --set lines of one pair: the study's, then its nu and model.
std::vector<std::string> run_overrides(const StudySpec& study, const StudyRun& run) {
  std::vector<std::string> overrides = study.overrides;
  overrides.push_back(fmt::format("material.poisson_ratio={}", run.poisson_ratio));
  overrides.push_back(run.model == "fem" ? "solver=fem" : "springs.model=" + run.model);
  overrides.push_back("output.vtu=false");
  return overrides;
}

}  // namespace

std::vector<StudyRun> plan_study(const StudySpec& study) {
  std::vector<StudyRun> plan;
  for (double nu : study.poisson_ratios) {
    for (const auto& model : study.models) {
      StudyRun run{nu, model, study.output_dir / "runs" / run_name(model, nu), std::nullopt, std::nullopt, {}};
      try {
        const CaseSpec spec = load_case(study.base_case, run_overrides(study, run));
        if (uses_lattice_springs(spec.solver)) run.notice = spring_model_notice(spec.spring_model, spec.material);
      } catch (const CaseError& e) {
        if (e.key() != "springs.model") throw;
        run.refused = e.message();
      }
      plan.push_back(std::move(run));
    }
  }
  return plan;
}

std::string study_plan_text(const StudySpec& study, const std::vector<StudyRun>& plan, unsigned threads) {
  const auto refused = std::count_if(plan.begin(), plan.end(), [](const StudyRun& r) { return r.refused.has_value(); });
  std::string out = fmt::format(
      "study       {}: base case {}, {} Poisson's ratios x {} models = {} pairs: {} to run, {} refused; {} at a time\n",
      study.source.string(), study.base_case.string(), study.poisson_ratios.size(), study.models.size(), plan.size(),
      static_cast<std::ptrdiff_t>(plan.size()) - refused, refused, threads);
  for (const auto& r : plan)
    if (r.refused) out += fmt::format("refused     {} at nu = {:.2f}: {}\n", r.model, r.poisson_ratio, *r.refused);
  // One line per model whose lattice does not have the material's nu.
  for (const auto& model : study.models) {
    std::vector<std::string> ratios;
    for (const auto& r : plan)
      if (r.model == model && r.notice) ratios.push_back(fmt::format("{:.2f}", r.poisson_ratio));
    if (ratios.empty()) continue;
    out += fmt::format(
        "notice      {} at nu = {}: a single-spring lattice has nu = 1/3 whatever the material; these runs' transverse "
        "displacements (q_{}) show the lattice, not the material (central_area honours nu)\n",
        model, fmt::join(ratios, ", "), study.probe);
  }
  return out;
}

std::vector<StudyRun> run_study(const StudySpec& study, std::vector<StudyRun> plan, unsigned threads) {
  prepare_output_dir(study.output_dir, "study.toml", study_output_names());
  fs::copy_file(study.source, study.output_dir / "study.toml", fs::copy_options::overwrite_existing);
  std::vector<StudyRun> runs = std::move(plan);

  // Each run is independent: a shared counter hands them out.
  std::atomic<std::size_t> next{0};
  std::mutex print;
  std::exception_ptr failure;
  const auto worker = [&] {
    for (std::size_t k = next++; k < runs.size(); k = next++) {
      StudyRun& run = runs[k];
      if (run.refused) continue;
      try {
        CaseSpec spec = load_case(study.base_case, run_overrides(study, run));
        spec.output_dir = run.dir;
        BuiltCase built = build_case(spec);
        prepare_output_dir(run.dir);
        run.summary = run_case(spec, std::move(built));
        std::lock_guard lock(print);
        fmt::print("  {:<22} {:8.2f} s\n", run_name(run.model, run.poisson_ratio),
                   run.summary["wall_time_s"].get<double>());
        std::fflush(stdout);
      } catch (...) {
        std::lock_guard lock(print);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < std::max(1u, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  write_tables(study, runs);
  nlohmann::json index = nlohmann::json::array();
  for (const auto& r : runs) {
    index.push_back({{"poisson_ratio", r.poisson_ratio},
                     {"model", r.model},
                     {"dir", fs::relative(r.dir, study.output_dir).string()},
                     {"refused", r.refused ? nlohmann::json(*r.refused) : nlohmann::json(nullptr)}});
  }
  std::ofstream(study.output_dir / "runs.json") << index.dump(2) << "\n";
  return runs;
}

}  // namespace latdem::io
