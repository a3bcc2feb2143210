// `cmake --install` puts a latdem that works on its own: the binary, the
// paper's cases, the plotting tools the study calls and the docs, under any
// prefix. The installed binary runs an installed case and plots a study.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

namespace fs = std::filesystem;

TEST(Install, IntoAPrefixGivesABinaryThatRunsTheInstalledCases) {
  latdem::test::TempDir prefix("install");
  const std::string install = std::string("'") + LATDEM_CMAKE_COMMAND + "' --install '" + LATDEM_BUILD_DIR +
                              "' --prefix '" + prefix.path().string() + "' > /dev/null";
  ASSERT_EQ(std::system(install.c_str()), 0) << install;
  const fs::path bin = prefix.path() / "bin" / "latdem";
  const fs::path cases = prefix.path() / "share" / "latdem" / "cases";
  ASSERT_TRUE(fs::exists(bin));
  for (const char* f : {"plate-elastic.toml", "plate-study.toml", "plate-fracture-homogeneous.toml"})
    EXPECT_TRUE(fs::exists(cases / f)) << f;
  EXPECT_TRUE(fs::exists(prefix.path() / "share" / "latdem" / "tools" / "plot_study.py"));
  for (const char* f : {"README.md", "model.md", "case-files.md", "figures/fig7-qE-average.png"})
    EXPECT_TRUE(fs::exists(prefix.path() / "share" / "doc" / "latdem" / f)) << f;

  // The installed binary, from a folder that is neither the source nor the build tree.
  latdem::test::TempDir work("install-run");
  const auto run = [&](const std::string& arguments) {
    const std::string command = "cd '" + work.path().string() + "' && '" + bin.string() + "' " + arguments + " 2>&1";
    latdem::test::CommandResult r;
    FILE* pipe = popen(command.c_str(), "r");
    std::array<char, 4096> buffer{};
    while (pipe != nullptr && std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) r.output += buffer.data();
    const int status = pipe != nullptr ? pclose(pipe) : -1;
    r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
  };
  const auto r = run("run '" + (cases / "plate-elastic.toml").string() + "' --set lattice.subdivisions=24 -q");
  ASSERT_EQ(r.exit_status, 0) << r.output;
  std::ifstream summary(work.path() / "results" / "plate-elastic" / "summary.json");
  ASSERT_TRUE(summary.good());
  EXPECT_EQ(nlohmann::json::parse(summary)["steps"], 44069);

  // A mesh case, whose Gmsh module is installed beside the binary's prefix.
  EXPECT_TRUE(fs::exists(prefix.path() / "lib" / "latdem" / "liblatdem_gmsh.so"));
  EXPECT_TRUE(fs::exists(cases / "meshes" / "notched-beam.geo"));
  const auto mesh = run("check '" + (cases / "notched-beam-3pb-mesh.toml").string() + "'");
  EXPECT_EQ(mesh.exit_status, 0) << mesh.output;
  EXPECT_NE(mesh.output.find("load_point (1)"), std::string::npos) << mesh.output;

  // The installed study plots with the installed tools.
  std::ofstream(work.path() / "study.toml") << "case = '" << (cases / "plate-elastic.toml").string() << "'\n"
                                            << "poisson_ratios = [0.3]\nmodels = ['k1', 'fem']\n"
                                            << "set = ['lattice.subdivisions=12', 'time.steps=2000']\n";
  const auto study = run("study study.toml -j 1");
  ASSERT_EQ(study.exit_status, 0) << study.output;
  EXPECT_TRUE(fs::exists(work.path() / "results" / "study" / "figures" / "fig7-qE-average.png")) << study.output;
}
