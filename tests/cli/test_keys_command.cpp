// End to end: `latdem keys [TABLE]` prints the case schema as Markdown
// tables (or, on a terminal or with --plain, as wrapped plain text), and
// refuses a table it does not know with exit status 2, naming the nearest;
// a mistyped command is named with the nearest one.
#include <gtest/gtest.h>

#include <string>

#include "latdem_io/case/case_schema.hpp"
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

TEST(KeysCommand, NodeSetsHaveTheirFormsAsKeys) {
  const auto r = run_latdem("keys node_sets");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_NE(r.output.find("| `NAME` | string or table |"), std::string::npos) << r.output;
  for (const char* form : {"box", "circle", "segment", "arc"}) EXPECT_NE(r.output.find(form), std::string::npos);
}

TEST(KeysCommand, AMistypedTableIsNamedWithTheNearestOne) {
  const auto r = run_latdem("keys fractur");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("no table 'fractur' (did you mean 'fracture'?)"), std::string::npos) << r.output;
  const auto walls = run_latdem("keys wals");
  EXPECT_NE(walls.output.find("(did you mean 'walls'?)"), std::string::npos) << walls.output;
}

TEST(KeysCommand, PlainTextIsWrappedToTheTerminalAndHasNoMarkup) {
  const auto r = run_latdem("keys fracture --plain");
  EXPECT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(r.output, latdem::io::keys_plain("fracture", 80));
  std::size_t lines = 0;
  for (std::size_t at = 0, end; (end = r.output.find('\n', at)) != std::string::npos; at = end + 1, ++lines) {
    const std::string line = r.output.substr(at, end - at);
    // A word longer than the line stands alone on it; the fracture table has none.
    EXPECT_LE(line.size(), 80u) << line;
    EXPECT_EQ(line.find('|'), std::string::npos) << line;
    EXPECT_EQ(line.find('`'), std::string::npos) << line;
  }
  EXPECT_GT(lines, 20u);
  EXPECT_NE(r.output.find("tensile_strength (number, Pa;"), std::string::npos) << r.output;
  EXPECT_EQ(run_latdem("keys fracture --plain --markdown").exit_status, 2);
}

TEST(Commands, AMistypedCommandIsNamedWithTheNearestOne) {
  const auto r = run_latdem("rnu cases/plate-elastic.toml");
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_NE(r.output.find("latdem: error: no command 'rnu' (did you mean 'run'?); the commands: run, check"),
            std::string::npos)
      << r.output;
  const auto keys = run_latdem("kyes");
  EXPECT_NE(keys.output.find("(did you mean 'keys'?)"), std::string::npos) << keys.output;
}

}  // namespace
