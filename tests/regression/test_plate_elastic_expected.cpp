// The Section 4 plate, run in full through the real command, against the
// results it ships with (cases/plate-elastic.expected.json; regenerate with
// tools/regenerate_expected.py after a change meant to alter them). Numbers
// are compared relative to the largest value beside them, so a reaction
// component that is zero up to round-off is not held to 1e-6 of itself.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli.hpp"

using nlohmann::json;

namespace {

double largest_number(const json& object) {
  double m = 0.0;
  for (const auto& [k, v] : object.items())
    if (v.is_number()) m = std::max(m, std::abs(v.get<double>()));
  return m;
}

void expect_matches(const json& expected, const json& actual, double tolerance, const std::string& path) {
  ASSERT_FALSE(actual.is_null()) << path << " missing";
  if (expected.is_object()) {
    const double scale = largest_number(expected);
    for (const auto& [key, value] : expected.items()) {
      ASSERT_TRUE(actual.contains(key)) << path << "." << key << " missing";
      if (value.is_number_float()) {
        EXPECT_NEAR(actual[key].get<double>(), value.get<double>(), tolerance * std::max(scale, 1e-300))
            << path << "." << key;
      } else {
        expect_matches(value, actual[key], tolerance, path + "." + key);
      }
    }
  } else if (expected.is_array()) {
    ASSERT_EQ(expected.size(), actual.size()) << path;
    for (std::size_t k = 0; k < expected.size(); ++k) {
      if (expected[k].is_number_float()) {
        EXPECT_NEAR(actual[k].get<double>(), expected[k].get<double>(), tolerance * std::abs(expected[k].get<double>()))
            << path << "[" << k << "]";
      } else {
        expect_matches(expected[k], actual[k], tolerance, path + "[" + std::to_string(k) + "]");
      }
    }
  } else {
    EXPECT_EQ(expected, actual) << path;
  }
}

}  // namespace

TEST(PlateElasticExpected, BothKinematicsReproduceTheShippedResults) {
  const std::string root = LATDEM_SOURCE_DIR;
  std::ifstream in(root + "/cases/plate-elastic.expected.json");
  ASSERT_TRUE(in) << "cases/plate-elastic.expected.json missing";
  const json reference = json::parse(in);
  const double tolerance = reference["tolerance_relative"].get<double>();
  for (const auto& [name, variant] : reference["variants"].items()) {
    latdem::test::TempDir tmp("plate-" + name);
    std::string args = "run cases/plate-elastic.toml -q --out '" + (tmp.path() / "out").string() + "'";
    for (const auto& o : variant["set"]) args += " --set " + o.get<std::string>();
    const auto result = latdem::test::run_latdem(args, root);
    ASSERT_EQ(result.exit_status, 0) << result.output;
    std::ifstream summary_file(tmp.path() / "out" / "summary.json");
    const json summary = json::parse(summary_file);
    expect_matches(variant["expected"], summary, tolerance, name);
  }
}
