// JSON -> SceneDescription (radiant/scene_file.h).
#include <radiant/error.h>
#include <radiant/scene_file.h>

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
        m_stack.push_back({event == json::parse_event_t::array_start, 0, "", {}});
        break;
      case json::parse_event_t::key:
        if (!m_stack.empty() && parsed.is_string()) {
          Frame& f = m_stack.back();
          f.key = parsed.get<std::string>();
          // nlohmann keeps the last of two equal keys; the first would be
          // silently lost.
          if (!f.keys.insert(f.key).second) throw InputError(m_file + ": " + path() + ": duplicate key");
        }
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
        out += (out.empty() ? "" : ".") + f.key;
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
    std::set<std::string> keys;  // of an object, so far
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

static std::vector<EntityDesc> entity_list(const json& root, const std::string& section, const std::string& file,
                                           const std::filesystem::path& dir) {
  std::vector<EntityDesc> out;
  if (!root.contains(section)) return out;
  const json& list = root.at(section);
  if (!list.is_array()) throw InputError(file + ": " + section + ": expected an array");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string path = section + "[" + std::to_string(i) + "]";
    const json& e = list[i];
    if (!e.is_object()) throw InputError(file + ": " + path + ": expected an object");
    if (!e.contains("type") || !e.at("type").is_string()) {
      throw InputError(file + ": " + path + ".type: missing or not a string");
    }
    json params = e;
    params.erase("type");
    out.push_back({e.at("type").get<std::string>(), "", ParamSet(params, file, path, dir)});
  }
  return out;
}

SceneDescription parse_scene_text(const std::string& text, const std::string& file,
                                  const std::filesystem::path& dir) {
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
  if (!root.is_object()) throw InputError(file + ": the scene must be a JSON object");

  static const std::set<std::string> kSections = {"camera", "materials", "shapes", "lights", "render", "ambient"};
  for (const auto& [key, v] : root.items()) {
    if (!kSections.count(key)) throw InputError(file + ": " + key + ": unknown field");
  }

  SceneDescription desc;
  desc.file = file;
  if (!root.contains("camera")) throw InputError(file + ": camera: missing required field");
  if (!root.at("camera").is_object()) throw InputError(file + ": camera: expected an object");
  desc.camera = ParamSet(root.at("camera"), file, "camera", dir);

  if (root.contains("materials")) {
    const json& mats = root.at("materials");
    if (!mats.is_object()) throw InputError(file + ": materials: expected an object of named materials");
    for (const auto& [name, m] : mats.items()) {
      const std::string path = "materials." + name;
      if (!m.is_object()) throw InputError(file + ": " + path + ": expected an object");
      if (!m.contains("type") || !m.at("type").is_string()) {
        throw InputError(file + ": " + path + ".type: missing or not a string");
      }
      json params = m;
      params.erase("type");
      desc.materials.push_back({m.at("type").get<std::string>(), name, ParamSet(params, file, path, dir)});
    }
  }
  desc.shapes = entity_list(root, "shapes", file, dir);
  desc.lights = entity_list(root, "lights", file, dir);
  if (root.contains("render")) {
    if (!root.at("render").is_object()) throw InputError(file + ": render: expected an object");
    desc.render = ParamSet(root.at("render"), file, "render", dir);
  } else {
    desc.render = ParamSet(json::object(), file, "render", dir);
  }
  if (root.contains("ambient")) desc.ambient = root.at("ambient");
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
