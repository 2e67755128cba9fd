// The docs' claims that a program can check (issue 16): every flag that
// docs/command_line.md names is one the code knows and the other way round,
// every output format it lists is accepted, every `radiant: error:` example
// on a corpus scene is what radiant prints, and the fixed words of every
// scene error the docs quote are words the code writes.
#include "app/binary_runner.h"

#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/memory_budget.h>
#include <radiant/render.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace radiant::test {
namespace {

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The text of every file under src/ with one of the extensions, with the
// escapes of string literals (\") undone.
std::string sources(const std::string& folder, const std::set<std::string>& extensions) {
  std::string all;
  for (const auto& e : std::filesystem::recursive_directory_iterator(source_path(folder))) {
    if (extensions.count(e.path().extension().string())) all += read_text(e.path()) + "\n";
  }
  std::string out;
  for (size_t i = 0; i < all.size(); ++i) {
    if (all[i] == '\\' && i + 1 < all.size() && all[i + 1] == '"') continue;
    out += all[i];
  }
  return out;
}

std::set<std::string> matches(const std::string& text, const std::regex& re, int group = 1) {
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    out.insert((*it)[group].str());
  }
  return out;
}

std::vector<std::filesystem::path> docs() {
  std::vector<std::filesystem::path> out = {source_path("README.md")};
  for (const auto& e : std::filesystem::directory_iterator(source_path("docs"))) {
    if (e.path().extension() == ".md") out.push_back(e.path());
  }
  return out;
}

// Flags: CommandLineDoc (command_line_doc_test.cpp) checks every table of
// command_line.md against the --help of its sub-command, both ways.

TEST(DocClaims, EveryOutputFormatCommandLineMdListsIsAccepted) {
  const std::string doc = read_text(source_path("docs/command_line.md"));
  std::smatch row;
  ASSERT_TRUE(std::regex_search(doc, row, std::regex(R"(\| `-o OUT`[^\n]*)")));
  const std::string text = row[0];
  const std::set<std::string> listed = matches(text, std::regex(R"(`(\.[a-z]+)`)"));
  ASSERT_GE(listed.size(), 4u) << text;
  ScratchDir dir;
  for (const std::string& ext : listed) {
    EXPECT_NO_THROW(check_output_path((dir / ("out" + ext)).string(), "-o")) << ext;
  }
  // The check can fail: a format the binary has no writer for.
  EXPECT_THROW(check_output_path((dir / "out.xyz").string(), "-o"), InputError);
}

// What `radiant render SCENE` reports for a bad scene, through the library.
std::string library_error(const std::string& scene) {
  try {
    SceneDescription desc = parse_scene_file(scene);
    RenderOptions options;
    apply_render_block(desc.render, options);
    const Scene built = build_scene(desc);
    check_render_memory(built.camera.width(), built.camera.height(), 0, desc.camera.where("resolution"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(DocClaims, EveryErrorExampleOnACorpusSceneIsWhatRadiantPrints) {
  const std::regex example(R"((?:^|\n)radiant: error: (scenes/errors/[a-z0-9_]+\.json)([^\n]*))");
  size_t checked = 0;
  for (const auto& doc : docs()) {
    const std::string text = read_text(doc);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), example); it != std::sregex_iterator(); ++it) {
      const std::string scene = source_path((*it)[1].str()).string();
      EXPECT_EQ(library_error(scene), scene + (*it)[2].str()) << doc.filename();
      ++checked;
    }
  }
  EXPECT_GE(checked, 2u);
}

TEST(DocClaims, TheFixedWordsOfEveryQuotedSceneErrorAreInTheCode) {
  // `scene.json:12:5: lights[0].radius: must be positive, got -0.5` or
  // `lights[0].radius: ...`: each part after the path, up to its first
  // number, quote, bracket or file name, must be text the code writes.
  const std::regex quoted(R"(`(?:scene\.json(?::\d+:\d+)?: )?[a-z_]+(?:\[\d+\]|\.[a-z_]+)*: ([^`]+)`)");
  const std::string code = sources("src", {".cpp", ".h"});
  size_t checked = 0;
  for (const auto& doc : docs()) {
    const std::string text = read_text(doc);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), quoted); it != std::sregex_iterator(); ++it) {
      if ((*it)[0].str().rfind("`where: ", 0) == 0) continue;  // a template with placeholders (W, X)
      std::string rest = (*it)[1].str();
      rest = std::regex_replace(rest, std::regex(R"(\s+)"), " ");
      std::istringstream parts(std::regex_replace(rest, std::regex(": "), "\n"));
      for (std::string part; std::getline(parts, part);) {
        std::string fixed = part.substr(0, part.find_first_of("'\"0123456789([/.<"));
        while (!fixed.empty() && fixed.back() == ' ') fixed.pop_back();
        if (fixed.find(' ') == std::string::npos) continue;  // a single word: a key, a keyword
        EXPECT_NE(code.find(fixed), std::string::npos) << doc.filename() << ": \"" << fixed << "\" in " << (*it)[0];
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2u);
}

}  // namespace
}  // namespace radiant::test
