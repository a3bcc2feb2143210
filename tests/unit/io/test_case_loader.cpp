// Case files: what a good file gives, what --set changes, and that errors
// point at the file, line and key. (The CLI-level table of bad inputs is in
// tests/cli/test_bad_input.cpp.)
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "latdem_io/case/resolved_case.hpp"
#include "latdem_io/case/toml_reader.hpp"
#include "latdem_io/setup/case_setup.hpp"

using namespace latdem;
using namespace latdem::io;

namespace {

std::string plate_text() {
  std::ifstream in(std::string(LATDEM_SOURCE_DIR) + "/cases/plate-elastic.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CaseError error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    const CaseSpec spec = parse_case(text, "case.toml", overrides);
    build_case(spec);
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "no error";
  return CaseError("", "", "");
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST(CaseLoader, ReadsTheSectionFourPlateInSIUnits) {
  const CaseSpec c = parse_case(plate_text(), "plate-elastic.toml");
  EXPECT_DOUBLE_EQ(c.length, 0.4);
  EXPECT_DOUBLE_EQ(c.height, 0.1);
  EXPECT_DOUBLE_EQ(c.thickness, 0.01);
  EXPECT_EQ(c.subdivisions, 126);
  EXPECT_DOUBLE_EQ(c.material.youngs_modulus, 17.1e9);
  EXPECT_DOUBLE_EQ(c.material.poisson_ratio, 0.33);
  EXPECT_EQ(c.spring_model, SpringModel::k1);
  EXPECT_EQ(c.kinematics, Kinematics::small);
  EXPECT_DOUBLE_EQ(*c.dt, 4.538e-8);
  EXPECT_EQ(*c.steps, 44069);
  ASSERT_EQ(c.walls.size(), 2u);
  EXPECT_EQ(c.walls[1].ux->kind, TimeFunction::Kind::ramp);
  EXPECT_DOUBLE_EQ(c.walls[1].ux->value(1e-3), -1e-3);
  EXPECT_DOUBLE_EQ(c.walls[1].ux->value(3e-3), -2e-3);  // held after 2 mm
  EXPECT_FALSE(c.walls[0].ux->rate_at(1e-3) != 0.0);
}

TEST(CaseLoader, SetOverridesNumbersBareStringsAndArrayElements) {
  const CaseSpec c = parse_case(plate_text(), "plate.toml",
                                {"material.poisson_ratio=0.25", "springs.model=k2", "walls[1].ux=fixed",
                                 "probes[0].at=[0.1, 0.05]", "output.dir=results/x", "time.dt=auto"});
  EXPECT_DOUBLE_EQ(c.material.poisson_ratio, 0.25);
  EXPECT_EQ(c.spring_model, SpringModel::k2);
  EXPECT_EQ(c.walls[1].ux->kind, TimeFunction::Kind::constant);
  EXPECT_DOUBLE_EQ(c.probes[0].at.x, 0.1);
  EXPECT_EQ(c.output_dir, "results/x");
  EXPECT_FALSE(c.dt.has_value());
}

TEST(CaseLoader, AutoTimeStepIsTheSafetyFactorTimesTheBound) {
  const CaseSpec c = parse_case(plate_text(), "plate.toml", {"time.dt=auto", "time.safety=0.25"});
  const BuiltCase b = build_case(c);
  EXPECT_DOUBLE_EQ(b.setup.dt, 0.25 * b.dt_bound);
}

TEST(CaseLoader, EndTimeGivesTheStepsThatReachIt) {
  const CaseSpec c = parse_case(replace(plate_text(), "steps = 44069", "end_time = 2.0e-3"), "plate.toml");
  EXPECT_EQ(build_case(c).steps, 44073);  // ceil(2e-3 / 4.538e-8 = 44072.28)
}

TEST(CaseLoader, ErrorsNameTheFileLineAndKey) {
  const CaseError e = error_of(replace(plate_text(), "poisson_ratio = 0.33", "poisson_ratio = 0.7"));
  EXPECT_EQ(e.key(), "material.poisson_ratio");
  EXPECT_EQ(e.where(), "case.toml:17");  // the line of poisson_ratio in cases/plate-elastic.toml
  EXPECT_NE(std::string(e.what()).find("(-1, 0.5)"), std::string::npos) << e.what();
}

TEST(CaseLoader, UnknownKeysAreRefusedWithTheNearestValidName) {
  // A typo of a required key is reported as the typo, not as a missing key.
  const CaseError e = error_of(replace(plate_text(), "density = 2500.0", "densty = 2500.0"));
  EXPECT_EQ(e.key(), "material.densty");
  EXPECT_NE(std::string(e.what()).find("did you mean 'density'"), std::string::npos) << e.what();
  const CaseError table = error_of(replace(plate_text(), "[material]", "[materal]"));
  EXPECT_EQ(table.key(), "materal");
  EXPECT_NE(std::string(table.what()).find("did you mean 'material'"), std::string::npos) << table.what();
  const CaseError title = error_of(replace(plate_text(), "title =", "titel ="));
  EXPECT_NE(std::string(title.what()).find("did you mean 'title'"), std::string::npos) << title.what();
  const CaseError typo = error_of(replace(plate_text(), "plane = \"stress\"", "plane = \"stress\"\ndensty = 1.0"));
  EXPECT_EQ(typo.key(), "material.densty");
  EXPECT_NE(std::string(typo.what()).find("did you mean 'density'"), std::string::npos) << typo.what();
}

TEST(CaseLoader, AShortenedKeyIsOfferedTheKeyItBegins) {
  // 'youngs' is eight edits from 'youngs_modulus', too many for a typo, but
  // it is how the key starts: the user meant it.
  const CaseError e = error_of(replace(plate_text(), "youngs_modulus =", "youngs ="));
  EXPECT_EQ(e.key(), "material.youngs");
  EXPECT_NE(std::string(e.what()).find("did you mean 'youngs_modulus'"), std::string::npos) << e.what();
  EXPECT_EQ(nearest_name("poisson", {"density", "poisson_ratio", "youngs_modulus"}), "poisson_ratio");
  // Two letters say nothing: no guess.
  EXPECT_EQ(nearest_name("po", {"density", "poisson_ratio_long_name"}), std::nullopt);
}

TEST(CaseLoader, OverrideErrorsPointAtTheCommandLine) {
  const CaseError e = error_of(plate_text(), {"springs.modle=k2"});
  EXPECT_EQ(e.where(), "--set springs.modle=k2");
  EXPECT_NE(std::string(e.what()).find("did you mean 'model'"), std::string::npos) << e.what();
  const CaseError range = error_of(plate_text(), {"material.youngs_modulus=-1"});
  EXPECT_EQ(range.where(), "--set material.youngs_modulus=-1");
  EXPECT_EQ(range.key(), "material.youngs_modulus");
  // A key set twice is in force as the last assignment set it: that one is named.
  const CaseError twice = error_of(plate_text(), {"material.youngs_modulus=1e9", "material.youngs_modulus=-2"});
  EXPECT_EQ(twice.where(), "--set material.youngs_modulus=-2");
}

TEST(CaseLoader, AMissingKeyBesideAnAllowedOneIsReportedAsMissing) {
  // 'nodes' is near 'name' but is a key of [[loads]]: the name is missing, not misspelt.
  const CaseError e = error_of(plate_text() + "\n[[loads]]\nnodes = \"top\"\nforce = [0.0, 1.0]\n");
  EXPECT_NE(std::string(e.what()).find("missing key 'loads[0].name'"), std::string::npos) << e.what();
}

TEST(CaseLoader, SafetyFactorWithAGivenDtIsAContradiction) {
  const CaseError e = error_of(plate_text(), {"time.safety=0.5"});
  EXPECT_EQ(e.key(), "time.safety");
}

TEST(CaseLoader, AnOverrideThatCreatesATableIsReportedAsTheOverride) {
  const CaseError e = error_of(plate_text(), {"newtable.x=3"});
  EXPECT_EQ(e.where(), "--set newtable.x=3");
}

TEST(CaseLoader, DtAboveTheStabilityBoundIsRefusedNamingBoth) {
  const CaseError e = error_of(plate_text(), {"time.dt=2e-6"});
  EXPECT_EQ(e.key(), "time.dt");
  const std::string what = e.what();
  EXPECT_NE(what.find("2e-06 s"), std::string::npos) << what;
  EXPECT_NE(what.find("stability bound 9.92328e-07 s"), std::string::npos) << what;
}

TEST(CaseLoader, ResolvedCaseReadsBackToTheSameRun) {
  const CaseSpec first = parse_case(plate_text(), "plate.toml", {"time.dt=auto", "springs.kinematics=finite"});
  const BuiltCase built = build_case(first);
  const CaseSpec again = parse_case(resolved_case_toml(first, built), "resolved-case.toml");
  const BuiltCase rebuilt = build_case(again);
  EXPECT_EQ(rebuilt.setup.dt, built.setup.dt);
  EXPECT_EQ(rebuilt.steps, built.steps);
  EXPECT_EQ(again.kinematics, Kinematics::finite);
  EXPECT_EQ(again.walls.size(), first.walls.size());
  EXPECT_DOUBLE_EQ(again.walls[1].ux->end, -2e-3);
  EXPECT_EQ(rebuilt.probes[0].node, built.probes[0].node);
  EXPECT_EQ(rebuilt.history_every, built.history_every);
}

TEST(CaseLoader, ResolvedCaseWritesEachNumberInItsShortestExactForm) {
  // 0.33 is not a binary fraction: written with 17 digits it reads
  // 0.33000000000000002. The shortest form that reads back to the same
  // double is what the user wrote, and loses no bit.
  const CaseSpec first = parse_case(plate_text(), "plate.toml", {"time.dt=auto", "material.youngs_modulus=1.71e10"});
  const BuiltCase built = build_case(first);
  const std::string text = resolved_case_toml(first, built);
  EXPECT_NE(text.find("poisson_ratio = 0.33\n"), std::string::npos) << text;
  EXPECT_NE(text.find("youngs_modulus = 1.71e+10\n"), std::string::npos) << text;
  EXPECT_NE(text.find("density = 2500.0\n"), std::string::npos) << text;  // still a float to TOML
  EXPECT_EQ(text.find("0000000"), std::string::npos) << text;
  const CaseSpec again = parse_case(text, "resolved-case.toml");
  const BuiltCase rebuilt = build_case(again);
  EXPECT_EQ(again.material.poisson_ratio, first.material.poisson_ratio);
  EXPECT_EQ(again.material.youngs_modulus, first.material.youngs_modulus);
  EXPECT_EQ(rebuilt.setup.dt, built.setup.dt);  // an automatic dt (not a short decimal) keeps its bits too
  const std::string text_again = resolved_case_toml(again, rebuilt);  // after its header of comments
  EXPECT_EQ(text_again.substr(text_again.find("\n\n")), text.substr(text.find("\n\n")));
}

TEST(CaseLoader, DefaultOutputFolderIsNamedAfterTheCase) {
  const CaseSpec c = parse_case(replace(plate_text(), "dir = \"results/plate-elastic\"", ""), "cases/my-plate.toml");
  EXPECT_EQ(c.output_dir, "results/my-plate");
}
