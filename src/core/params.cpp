// The ParamSet getters every plugin's factory uses (radiant/params.h).
#include <radiant/error.h>
#include <radiant/params.h>

#include <cmath>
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


}  // namespace radiant
