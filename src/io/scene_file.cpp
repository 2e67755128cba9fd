// JSON -> SceneDescription (radiant/scene_file.h).
#include <radiant/error.h>
#include <radiant/scene_file.h>

#include "io/json_positions.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace radiant {

using nlohmann::json;

// ---------------------------------------------------------------------------

// "line L, column C" of a byte offset, for syntax errors.
static std::string line_column(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

namespace {

// Follows the parser through the document so that a syntax error can name
// the JSON path it occurred in ("lights[0].radius"), not only line:column.
class PathTracker {
 public:
  explicit PathTracker(std::string file) : m_file(std::move(file)) {}
  bool on_event(int depth, json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
      case json::parse_event_t::array_start:
        // Copying a value (entity_list copies each entity) recurses once per
        // level: a document nested some 100000 deep would overflow the stack.
        if (m_stack.size() >= kMaxDepth) {
          std::string where = path();
          if (where.size() > 60) where = where.substr(0, 60) + "...";
          throw InputError(m_file + ": " + (where.empty() ? "" : where + ": ") + "nested deeper than " +
                           std::to_string(kMaxDepth) + " levels");
        }
        m_stack.push_back({event == json::parse_event_t::array_start, 0, ""});
        break;
      case json::parse_event_t::key:
        // Duplicate keys: locate_json_values, which knows where they are.
        if (!m_stack.empty() && parsed.is_string()) m_stack.back().key = parsed.get<std::string>();
        break;
      case json::parse_event_t::value: element_done(); break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!m_stack.empty()) m_stack.pop_back();
        element_done();
        break;
    }
    return true;
  }
  // The path of the value being parsed, "" at the top level.
  std::string path() const {
    std::string out;
    for (const Frame& f : m_stack) {
      if (f.array) {
        out += "[" + std::to_string(f.index) + "]";
      } else if (!f.key.empty()) {
        if (!out.empty()) out += '.';
        out += f.key;
      }
    }
    return out;
  }

 private:
  static constexpr size_t kMaxDepth = 256;
  struct Frame {
    bool array;
    size_t index;
    std::string key;
  };
  void element_done() {
    if (!m_stack.empty() && m_stack.back().array) ++m_stack.back().index;
  }
  std::string m_file;
  std::vector<Frame> m_stack;
};

// nlohmann's explanation without its "[json.exception...] ... column N: " prefix.
std::string parse_error_reason(const std::string& what) {
  std::string reason = what;
  const auto col = reason.find("column ");
  if (col != std::string::npos) {
    const auto colon = reason.find(": ", col);
    if (colon != std::string::npos) reason = reason.substr(colon + 2);
  } else if (const auto bracket = reason.find("] "); bracket != std::string::npos) {
    reason = reason.substr(bracket + 2);
  }
  for (char& c : reason)
    if (c == '\n' || c == '\r') c = ' ';
  return reason;
}

}  // namespace

namespace {

// Checks the sections of a parsed scene and cuts them into ParamSets that
// know where each of their values is.
class SectionReader {
 public:
  SectionReader(const json& root, SceneDescription& desc, std::filesystem::path dir)
      : m_root(root), m_desc(desc), m_dir(std::move(dir)) {}

  void read() {
    static const std::set<std::string> kSections = {"camera",  "materials", "shapes",
                                                    "lights", "render",    "ambient"};
    for (const auto& [key, v] : m_root.items()) {
      if (!kSections.count(key)) fail(key, "unknown field");
    }
    if (!m_root.contains("camera")) fail("camera", "missing required field");
    if (!m_root.at("camera").is_object()) fail("camera", "expected an object");
    m_desc.camera = params(m_root.at("camera"), "camera");
    if (m_root.contains("materials")) materials(m_root.at("materials"));
    m_desc.shapes = entity_list("shapes");
    m_desc.lights = entity_list("lights");
    if (m_root.contains("render")) {
      if (!m_root.at("render").is_object()) fail("render", "expected an object");
      m_desc.render = params(m_root.at("render"), "render");
    } else {
      m_desc.render = params(json::object(), "render");
    }
    if (m_root.contains("ambient")) m_desc.ambient = m_root.at("ambient");
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw InputError(scene_place(m_desc.file, m_desc.positions.get(), path) + ": " + message);
  }
  ParamSet params(json object, const std::string& path) const {
    return ParamSet(std::move(object), m_desc.file, path, m_dir, m_desc.positions);
  }
  // An entity: an object with a string "type" and its other parameters.
  EntityDesc entity(const json& e, const std::string& path, const std::string& name) const {
    if (!e.is_object()) fail(path, "expected an object");
    if (!e.contains("type") || !e.at("type").is_string()) fail(path + ".type", "missing or not a string");
    json rest = e;
    rest.erase("type");
    return {e.at("type").get<std::string>(), name, params(std::move(rest), path)};
  }
  void materials(const json& mats) {
    if (!mats.is_object()) fail("materials", "expected an object of named materials");
    for (const auto& [name, m] : mats.items()) m_desc.materials.push_back(entity(m, "materials." + name, name));
  }
  std::vector<EntityDesc> entity_list(const std::string& section) const {
    std::vector<EntityDesc> out;
    if (!m_root.contains(section)) return out;
    const json& list = m_root.at(section);
    if (!list.is_array()) fail(section, "expected an array");
    for (size_t i = 0; i < list.size(); ++i) {
      out.push_back(entity(list[i], section + "[" + std::to_string(i) + "]", ""));
    }
    return out;
  }

  const json& m_root;
  SceneDescription& m_desc;
  std::filesystem::path m_dir;
};

}  // namespace

SceneDescription parse_scene_text(const std::string& text, const std::string& file,
                                  const std::filesystem::path& dir) {
  // The JSON parser takes a NUL byte for the end of the text (and of a line
  // comment), so it would ignore whatever follows one: a scene is text.
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    throw InputError(file + ": malformed JSON at " + line_column(text, nul) + ": a NUL byte; a scene file is text");
  json root;
  PathTracker tracker(file);
  try {
    root = json::parse(
        text, [&tracker](int depth, json::parse_event_t event, json& parsed) {
          return tracker.on_event(depth, event, parsed);
        },
        /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    const std::string where = tracker.path();
    throw InputError(file + ": " + (where.empty() ? "" : where + ": ") + "malformed JSON at " +
                     line_column(text, e.byte > 0 ? e.byte - 1 : 0) + ": " + parse_error_reason(e.what()));
  } catch (const json::exception& e) {
    // Numbers beyond double range (1e999) are out_of_range errors without a position.
    const std::string where = tracker.path();
    throw InputError(file + ": " + (where.empty() ? "" : where + ": ") + "malformed JSON: " +
                     parse_error_reason(e.what()));
  }
  SceneDescription desc;
  desc.file = file;
  desc.positions = std::make_shared<const PositionMap>(locate_json_values(text, file));
  if (!root.is_object()) throw InputError(scene_place(file, desc.positions.get(), "") + ": the scene must be a JSON object");
  SectionReader(root, desc, dir).read();
  return desc;
}

SceneDescription parse_scene_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": scene file not found");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the scene file: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return parse_scene_text(ss.str(), path, dir);
}

}  // namespace radiant
