// JSON -> SceneDescription, and the ParamSet getters every factory uses.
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

std::string scene_place(const std::string& file, const PositionMap* positions, const std::string& path) {
  if (positions) {
    // The value itself or, for a key that is absent, the nearest enclosing
    // value ("camera.position" -> "camera" -> the document).
    for (std::string p = path;;) {
      if (const auto it = positions->find(p); it != positions->end()) {
        return file + ":" + std::to_string(it->second.line) + ":" + std::to_string(it->second.column) +
               (path.empty() ? "" : ": " + path);
      }
      if (p.empty()) break;
      const auto cut = p.find_last_of(".[");
      p = cut == std::string::npos ? "" : p.substr(0, cut);
    }
  }
  return path.empty() ? file : file + ": " + path;
}

ParamSet::ParamSet(json object, std::string file, std::string path, std::filesystem::path dir,
                   std::shared_ptr<const PositionMap> positions)
    : m_object(std::move(object)),
      m_file(std::move(file)),
      m_path(std::move(path)),
      m_dir(std::move(dir)),
      m_positions(std::move(positions)) {}

std::string ParamSet::path_of(const std::string& key) const { return m_path.empty() ? key : m_path + "." + key; }

std::string ParamSet::where(const std::string& key) const {
  return scene_place(m_file, m_positions.get(), key.empty() ? m_path : path_of(key));
}

void ParamSet::fail(const std::string& key, const std::string& message) const {
  throw InputError(where(key) + ": " + message);
}

bool ParamSet::has(const std::string& key) const { return m_object.contains(key); }

const json& ParamSet::value(const std::string& key) const {
  const auto it = m_object.find(key);
  if (it == m_object.end()) fail(key, "missing required field");
  m_used.insert(key);
  return *it;
}

static const char* type_name(const json& v) { return v.type_name(); }

// A number as a user would write it (0.5, not 0.500000).
static std::string shortest(float v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

float ParamSet::number(const std::string& key, const json& v) const {
  if (!v.is_number()) fail(key, std::string("expected a number, got ") + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, "number is not finite");
  // Beyond float range (1e39) the value would become infinity.
  if (std::abs(d) > 3.0e38) fail(key, "number " + v.dump() + " is out of range (at most 3e38)");
  return static_cast<float>(d);
}

float ParamSet::get_float(const std::string& key) const { return number(key, value(key)); }
float ParamSet::get_float(const std::string& key, float fallback) const {
  return has(key) ? get_float(key) : fallback;
}
float ParamSet::get_positive(const std::string& key, float fallback) const {
  const float v = get_float(key, fallback);
  if (!(v > 0.0f)) fail(key, "must be positive, got " + shortest(v));
  return v;
}
float ParamSet::get_non_negative(const std::string& key, float fallback) const {
  const float v = get_float(key, fallback);
  if (!(v >= 0.0f)) fail(key, "must not be negative, got " + shortest(v));
  return v;
}

int ParamSet::get_int(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  const json& v = value(key);
  if (!v.is_number_integer()) fail(key, std::string("expected an integer, got ") + type_name(v));
  const auto i = v.get<int64_t>();
  if (v.is_number_unsigned() ? v.get<uint64_t>() > 2147483647u : (i < -2147483647 || i > 2147483647)) {
    fail(key, "integer out of range");
  }
  return static_cast<int>(i);
}

bool ParamSet::get_bool(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const json& v = value(key);
  if (!v.is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(v));
  return v.get<bool>();
}

std::string ParamSet::get_string(const std::string& key) const {
  const json& v = value(key);
  if (!v.is_string()) fail(key, std::string("expected a string, got ") + type_name(v));
  return v.get<std::string>();
}
std::string ParamSet::get_string(const std::string& key, const std::string& fallback) const {
  return has(key) ? get_string(key) : fallback;
}

Vec3 ParamSet::get_vec3(const std::string& key) const {
  const json& v = value(key);
  if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers");
  return {number(key, v[0]), number(key, v[1]), number(key, v[2])};
}
Vec3 ParamSet::get_vec3(const std::string& key, Vec3 fallback) const {
  return has(key) ? get_vec3(key) : fallback;
}

Vec3 ParamSet::get_direction(const std::string& key) const {
  const Vec3 d = get_vec3(key);
  if (d == Vec3(0.0f)) fail(key, "direction has zero length");
  // Normalised in double, so that [1e30, 0, 0] works. A direction shorter
  // than 1e-12 is refused: its float squared length is 0 or denormal
  // ([1e-30, 0, 0]), so float arithmetic on it gives 0 or NaN.
  const Vec3d dd(d);
  const double len = glm::length(dd);
  if (!(len >= 1e-12)) {
    fail(key, "direction is too short to normalise (length " + shortest(float(len)) + ")");
  }
  return Vec3(dd / len);
}

Rgb ParamSet::get_rgb(const std::string& key) const {
  const json& v = value(key);
  Rgb c;
  if (v.is_number()) {
    c = Rgb(number(key, v));
  } else if (v.is_array() && v.size() == 3) {
    c = {number(key, v[0]), number(key, v[1]), number(key, v[2])};
  } else {
    fail(key, "expected a number or an array [r, g, b]");
  }
  if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f) fail(key, "colour components must not be negative");
  return c;
}
Rgb ParamSet::get_rgb(const std::string& key, Rgb fallback) const { return has(key) ? get_rgb(key) : fallback; }

Rgb ParamSet::get_albedo(const std::string& key, Rgb fallback) const {
  const Rgb c = get_rgb(key, fallback);
  if (c.x > 1.0f || c.y > 1.0f || c.z > 1.0f) fail(key, "reflectance components must lie in [0, 1]");
  return c;
}

std::filesystem::path ParamSet::get_file(const std::string& key) const {
  const std::string name = get_string(key);
  if (name.empty()) fail(key, "empty file name");
  std::filesystem::path p(name);
  if (p.is_relative()) p = m_dir / p;
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) fail(key, p.string() + " is a directory, not a file");
  if (!std::filesystem::is_regular_file(p, ec)) fail(key, "file not found: " + p.string());
  return p;
}

std::vector<int> ParamSet::get_int_list(const std::string& key) const {
  const json& v = value(key);
  if (!v.is_array()) fail(key, "expected an array of integers");
  std::vector<int> out;
  for (const json& e : v) {
    if (!e.is_number_integer()) fail(key, "expected an array of integers");
    const auto i = e.get<int64_t>();
    if (e.is_number_unsigned() ? e.get<uint64_t>() > 2147483647u : (i < -2147483647 || i > 2147483647)) {
      fail(key, "integer out of range");
    }
    out.push_back(static_cast<int>(i));
  }
  return out;
}

void ParamSet::check_unused() const {
  for (const auto& [key, v] : m_object.items()) {
    if (!m_used.count(key)) fail(key, "unknown field");
  }
}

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
