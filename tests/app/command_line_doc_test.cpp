// docs/command_line.md against `radiant COMMAND --help`, per sub-command:
// every flag the help lists is in the doc's table for that command, and
// every flag of the table is in the help, so the two cannot drift.
#include "app/binary_runner.h"
#include "tools/commands.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace radiant::test {
namespace {

// The flags of --help's "Options:" lines ("  -o,--output OUT ...").
std::set<std::string> help_flags(const std::string& help) {
  std::set<std::string> flags;
  std::istringstream in(help);
  std::string line;
  bool options = false;
  while (std::getline(in, line)) {
    if (line == "Options:") options = true;
    if (!options || line.rfind("  -", 0) != 0) continue;
    std::istringstream names(line.substr(2, line.find(' ', 2) - 2));
    std::string name;
    while (std::getline(names, name, ',')) flags.insert(name);
  }
  return flags;
}

// The flags in the first column of the tables under "## `radiant COMMAND`".
std::set<std::string> doc_flags(const std::string& doc, const std::string& command) {
  std::set<std::string> flags;
  std::istringstream in(doc);
  std::string line;
  bool inside = false;
  const std::regex flag("`(--?[a-z][a-z-]*)");
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) inside = line == "## `radiant " + command + "`";
    if (!inside || line.rfind("| `", 0) != 0) continue;
    const std::string cell = line.substr(1, line.find('|', 1) - 1);
    for (std::sregex_iterator it(cell.begin(), cell.end(), flag), end; it != end; ++it) flags.insert((*it)[1]);
  }
  return flags;
}

std::string read_doc() {
  std::ifstream in(source_path("docs/command_line.md"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CommandLineDoc, EveryFlagOfEveryHelpIsDocumentedAndViceVersa) {
  const std::string doc = read_doc();
  ASSERT_FALSE(doc.empty());
  for (const std::string& command : command_names()) {
    const RunResult r = run_radiant({command, "--help"});
    ASSERT_EQ(r.status, 0) << command << ": " << r.err;
    const std::set<std::string> help = help_flags(r.out), documented = doc_flags(doc, command);
    EXPECT_GT(help.size(), 2u) << command << ": no flags read from --help:\n" << r.out;
    for (const std::string& f : help) EXPECT_TRUE(documented.count(f)) << command << " " << f << ": not in the doc";
    for (const std::string& f : documented) EXPECT_TRUE(help.count(f)) << command << " " << f << ": not in --help";
  }
}

TEST(CommandLineDoc, HelpShowsValidValuesAndDefaults) {
  const RunResult r = run_radiant({"render", "--help"});
  ASSERT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--estimator uniform|cosine|bsdf|light|light-area|mis|analytic|cv|auto (default: auto)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("--spp INT in [1, 16777216] (default: 16)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace radiant::test
