// The README's promise (issue 2): it starts with exactly two commands, the
// first installs, builds and renders, the second runs the test suite, and
// .ci/run runs that second command. Others edit the README; this keeps the
// opening intact.
#include "app/binary_runner.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace radiant::test {
namespace {

std::string read_text(const std::string& relative) {
  std::ifstream in(source_path(relative));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The command of each line of the README's opening code block, comments cut.
std::vector<std::string> opening_commands() {
  std::istringstream in(read_text("README.md"));
  std::string line;
  std::getline(in, line);
  if (line.rfind("```", 0) != 0) return {};
  std::vector<std::string> commands;
  while (std::getline(in, line) && line.rfind("```", 0) != 0) {
    std::string cmd = line.substr(0, line.find('#'));
    while (!cmd.empty() && cmd.back() == ' ') cmd.pop_back();
    if (!cmd.empty()) commands.push_back(cmd);
  }
  return commands;
}

TEST(Readme, StartsWithExactlyTwoCommands) {
  const std::vector<std::string> commands = opening_commands();
  ASSERT_EQ(commands.size(), 2u) << "README.md must open with a code block of two commands";
  EXPECT_EQ(commands[0], "tools/setup.sh");
  EXPECT_EQ(commands[1], "tools/test.sh");
}

TEST(Readme, CiRunsTheSecondCommandAndTheScriptsAreExecutable) {
  const std::vector<std::string> commands = opening_commands();
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_NE(read_text(".ci/run").find("exec " + commands[1]), std::string::npos);
  for (const char* script : {".ci/run", "tools/setup.sh", "tools/test.sh"}) {
    struct stat st {};
    ASSERT_EQ(::stat(source_path(script).c_str(), &st), 0) << script;
    EXPECT_TRUE(st.st_mode & S_IXUSR) << script << " is not executable";
  }
  // The test command leaves out the slow label, and the README names it.
  EXPECT_NE(read_text("tools/test.sh").find("--label-exclude slow"), std::string::npos);
  EXPECT_NE(read_text("README.md").find("-L slow"), std::string::npos);
}

// The words of the bash array `name=( ... )` in `script` ("" if there is none).
std::string bash_array(const std::string& script, const std::string& name) {
  const std::string open = "\n" + name + "=(";
  const size_t begin = script.find(open);
  if (begin == std::string::npos) return "";
  const size_t end = script.find("\n)", begin);
  return script.substr(begin + open.size(), end == std::string::npos ? std::string::npos : end - begin - open.size()) +
         "\n";
}

bool has_word(const std::string& words, const std::string& word) {
  return words.find(" " + word + " ") != std::string::npos || words.find(" " + word + "\n") != std::string::npos;
}

TEST(Readme, SetupInstallsEveryDependency) {
  const std::string setup = read_text("tools/setup.sh");
  const std::string first = bash_array(setup, "packages");
  for (const char* package :
       {"build-essential", "cmake", "pkg-config", "libembree-dev", "libopenimageio-dev", "openimageio-tools",
        "libopenexr-dev", "libimath-dev", "libglm-dev", "libtinyobjloader-dev", "libtbb-dev", "nlohmann-json3-dev",
        "libgtest-dev", "libbenchmark-dev", "python3-matplotlib", "python3-numpy"}) {
    EXPECT_TRUE(has_word(first, package)) << package;
  }
  // What only the tests use is left out of the first command and installed
  // by the second (tools/test.sh passes --test-deps).
  const std::string for_tests = bash_array(setup, "test_packages");
  for (const char* package : {"chromium", "blender-data"}) {
    EXPECT_TRUE(has_word(for_tests, package)) << package;
    EXPECT_FALSE(has_word(first, package)) << package << " is installed by the first command";
  }
  EXPECT_NE(read_text("tools/test.sh").find("tools/setup.sh\" --deps-only --test-deps"), std::string::npos);
  EXPECT_NE(setup.find("dpkg-query"), std::string::npos);
  EXPECT_NE(setup.find("DEBIAN_FRONTEND=noninteractive"), std::string::npos);
  EXPECT_NE(setup.find("scenes/default.json"), std::string::npos);
}

}  // namespace
}  // namespace radiant::test
