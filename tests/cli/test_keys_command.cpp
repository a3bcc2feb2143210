// End to end: `latdem keys [TABLE]` prints the case schema as Markdown
// tables, and refuses a table it does not know with exit status 2.
#include <gtest/gtest.h>

#include <string>

#include "latdem_io/case_schema.hpp"
#include "support/cli.hpp"

using latdem::test::run_latdem;

namespace {

TEST(KeysCommand, PrintsTheMaterialKeys) {
  const auto r = run_latdem("keys material");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.output, latdem::io::keys_markdown("material"));
  EXPECT_NE(r.output.find("| Key | Type | Unit | Required / default | Allowed | Meaning |"), std::string::npos);
  for (const char* key : {"youngs_modulus", "poisson_ratio", "density", "plane"})
    EXPECT_NE(r.output.find(std::string("| `") + key + "` | "), std::string::npos) << key;
  EXPECT_EQ(r.output.find("`dt`"), std::string::npos) << "only the material table";
}

TEST(KeysCommand, AcceptsATableAsACaseFileHeadsIt) {
  const auto r = run_latdem("keys '[[walls]]'");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.output, latdem::io::keys_markdown("walls[]"));
}

TEST(KeysCommand, PrintsEveryTableWithoutAnArgument) {
  const auto r = run_latdem("keys");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  for (const std::string_view table : latdem::io::case_tables())
    EXPECT_NE(r.output.find(latdem::io::keys_markdown(table)), std::string::npos) << table;
}

TEST(KeysCommand, RefusesAnUnknownTable) {
  const auto r = run_latdem("keys nonsense");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("no table 'nonsense'; known: top, plate, domain"), std::string::npos) << r.output;
}

}  // namespace
