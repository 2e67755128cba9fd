// A scene entity's parameters: one JSON object with its place in the file.
// Every plugin (light, BSDF, shape) reads its parameters through it; it sits
// in the lowest floor so that plugins need nothing of the scene file reader.
#pragma once

#include <radiant/math.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace radiant {

// Where a value starts in the scene file: 1-based line and column (columns
// count bytes). For an object member it is where the member's key starts.
struct FileLoc {
  int line = 0;
  int column = 0;
};
// Every value of a scene file by its JSON path ("lights[2].radius"; "" is
// the document itself).
using PositionMap = std::map<std::string, FileLoc>;

// "file:LINE:COLUMN: path" for the value at `path` or, when the file has no
// such value (a missing key), for its nearest enclosing one; "file: path"
// without positions. An empty path gives "file:LINE:COLUMN" (or "file").
std::string scene_place(const std::string& file, const PositionMap* positions, const std::string& path);

// One JSON object of parameters with its place in the file. Every getter
// marks its key as used; check_unused() reports any key nobody asked for, so
// a typo is an error rather than a silent default.
class ParamSet {
 public:
  ParamSet() = default;
  ParamSet(nlohmann::json object, std::string file, std::string path, std::filesystem::path dir,
           std::shared_ptr<const PositionMap> positions = nullptr);

  bool has(const std::string& key) const;
  // Getters throw InputError naming file and JSON path when the value has the
  // wrong type, is not finite or is out of range.
  float get_float(const std::string& key) const;
  float get_float(const std::string& key, float fallback) const;
  float get_positive(const std::string& key, float fallback) const;      // > 0
  float get_non_negative(const std::string& key, float fallback) const;  // >= 0
  int get_int(const std::string& key, int fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;
  std::string get_string(const std::string& key) const;
  Vec3 get_vec3(const std::string& key) const;
  Vec3 get_vec3(const std::string& key, Vec3 fallback) const;
  Vec3 get_direction(const std::string& key) const;  // non-zero, normalised
  // A colour: a number (grey) or [r, g, b], each component >= 0.
  Rgb get_rgb(const std::string& key, Rgb fallback) const;
  Rgb get_rgb(const std::string& key) const;
  // A reflectance: a colour with every component in [0, 1].
  Rgb get_albedo(const std::string& key, Rgb fallback) const;
  // A path relative to the scene file, which must exist.
  std::filesystem::path get_file(const std::string& key) const;
  // A list of integers ("tessellation": [n_theta, n_phi]).
  std::vector<int> get_int_list(const std::string& key) const;

  // Throws InputError for the first key that no getter read.
  void check_unused() const;
  // Throws InputError "file:LINE:COLUMN: path.key: message" (where(key)).
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  // "file:LINE:COLUMN: path.key", the place of a key of this object (of the
  // object itself for an empty or absent key), for messages about it.
  std::string where(const std::string& key) const;
  // "path.key", the JSON path of a key of this object.
  std::string path_of(const std::string& key) const;
  const std::string& file() const { return m_file; }
  const std::string& path() const { return m_path; }
  const std::filesystem::path& dir() const { return m_dir; }

 private:
  const nlohmann::json& value(const std::string& key) const;
  float number(const std::string& key, const nlohmann::json& v) const;

  nlohmann::json m_object = nlohmann::json::object();
  std::string m_file, m_path;
  std::filesystem::path m_dir;
  std::shared_ptr<const PositionMap> m_positions;
  mutable std::set<std::string> m_used;
};

}  // namespace radiant
