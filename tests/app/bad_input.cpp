#include "app/bad_input.h"

#include <radiant/error.h>
#include <radiant/memory_budget.h>
#include <radiant/render.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace radiant::test {
namespace {

std::vector<std::string> file_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// "lights[2].radius" -> {"lights", "[2]", "radius"}.
std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : path) {
    if (c == '.' || c == '[') {
      if (!cur.empty()) out.push_back(cur);
      cur = c == '[' ? "[" : "";
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// Whether the text at (line, column) of the file is what `component` names:
// "[i]" an array element (a value right after '[' or ','), a key its quoted
// name, "" the document (its '{').
bool names_component(const std::vector<std::string>& lines, size_t line, size_t column, const std::string& component) {
  const std::string& text = lines[line - 1];
  const std::string rest = text.substr(column - 1);
  if (component.empty()) return !rest.empty() && std::string("{[\"-0123456789tfn").find(rest[0]) != std::string::npos;
  if (component[0] != '[') return rest.rfind("\"" + component + "\"", 0) == 0;
  if (rest.empty() || std::string("{[\"-0123456789tfn").find(rest[0]) == std::string::npos) return false;
  // Back over blanks (on this and earlier lines) to the '[' or ','.
  for (size_t l = line, c = column - 1;;) {
    while (c > 0 && (lines[l - 1][c - 1] == ' ' || lines[l - 1][c - 1] == '\t' || lines[l - 1][c - 1] == '\r')) --c;
    if (c > 0) return lines[l - 1][c - 1] == '[' || lines[l - 1][c - 1] == ',';
    if (--l == 0) return false;
    c = lines[l - 1].size();
  }
}

}  // namespace

std::string check_place(const std::string& message, const std::string& scene) {
  SCOPED_TRACE(message);
  if (message.rfind(scene + ":", 0) != 0) return message;
  static const std::regex kPlace(R"(^:(\d+):(\d+): ([^:]*))");
  std::smatch m;
  const std::string after = message.substr(scene.size());
  if (!std::regex_search(after, m, kPlace)) {
    // The file itself (missing, unreadable) has no place in it.
    bool placeless = false;
    for (const char* s : {"malformed JSON", "nested deeper than", "scene file not found", "cannot open the scene file",
                          "is a directory, not a scene file"}) {
      placeless = placeless || message.find(s) != std::string::npos;
    }
    EXPECT_TRUE(placeless) << "a scene error without LINE:COLUMN";
    return message;
  }
  const size_t line = std::stoul(m[1]), column = std::stoul(m[2]);
  const std::vector<std::string> lines = file_lines(scene);
  EXPECT_GE(line, 1u);
  EXPECT_LE(line, lines.size());
  if (line < 1 || line > lines.size() || column < 1 || column > lines[line - 1].size()) {
    ADD_FAILURE() << "no such place in " << scene;
    return message;
  }
  // The entity itself; for a field that is absent, one that encloses it.
  // A message about the whole document has no path ("s.json:1:1: the scene must be ...").
  std::vector<std::string> parts = m[3].str().find(' ') == std::string::npos ? components(m[3]) : std::vector<std::string>{};
  const bool absent = message.find("missing") != std::string::npos;
  bool found = names_component(lines, line, column, parts.empty() ? "" : parts.back());
  while (!found && absent && !parts.empty()) {
    parts.pop_back();
    found = names_component(lines, line, column, parts.empty() ? "" : parts.back());
  }
  EXPECT_TRUE(found) << "line " << line << ", column " << column << " is not " << m[3] << ": "
                     << lines[line - 1].substr(column - 1);
  return scene + message.substr(scene.size() + m[0].length() - m[3].length() - 2);
}

void expect_bad_input(std::vector<std::string> args, const std::vector<std::string>& must_name, bool add_output) {
  ScratchDir dir;
  if (add_output) {
    args.insert(args.end(), {"-o", (dir / "out.exr").string(), "--preview", (dir / "out.png").string(),
                             "--stats-json", (dir / "stats.json").string()});
  }
  const RunResult r = run_radiant(args);
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  SCOPED_TRACE("radiant " + joined);
  EXPECT_EQ(r.status, 2) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_EQ(lines[0].rfind("radiant: error: ", 0), 0u) << lines[0];
  const std::string prefix = "radiant: error: ";
  const std::string line = args.size() > 1 && lines[0].rfind(prefix, 0) == 0
                               ? prefix + check_place(lines[0].substr(prefix.size()), args[1])
                               : lines[0];
  for (const std::string& s : must_name) EXPECT_NE(line.find(s), std::string::npos) << line << "\nlacks: " << s;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // Neither the outputs nor a temporary file.
  EXPECT_TRUE(dir.entries().empty()) << dir.entries().front();
}

void expect_library_rejects(const std::string& scene, const std::vector<std::string>& must_name) {
  SCOPED_TRACE(scene);
  try {
    SceneDescription desc = parse_scene_file(scene);
    RenderOptions options;
    apply_render_block(desc.render, options);
    const Scene built = build_scene(desc);
    check_render_memory(built.camera.width(), built.camera.height(), 0, desc.camera.where("resolution"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = check_place(e.what(), scene);
    EXPECT_EQ(what.rfind(scene + ": ", 0), 0u) << what;
    for (const std::string& s : must_name) EXPECT_NE(what.find(s), std::string::npos) << what << "\nlacks: " << s;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

std::string write_scene_with(const ScratchDir& dir, const std::string& name, const std::string& shape,
                             const std::string& light) {
  const std::string text = R"({
  "camera": {"position": [0, 1, 3], "look_at": [0, 1, 0], "resolution": [8, 8]},
  "materials": {"white": {"type": "lambert", "albedo": 0.8}},
  "shapes": [)" + shape + R"(],
  "lights": [)" + light + R"(],
  "render": {"spp": 2}
})";
  return dir.write(name, text).string();
}

}  // namespace radiant::test
