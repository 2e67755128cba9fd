// Reading scene files (SPEC.md). Two stages: the JSON text becomes a plain
// SceneDescription (types, parameters and where they came from), then
// build_scene() (radiant/scene_loader.h) turns it into objects. The first stage needs no Embree, so
// the parser is testable on its own.
#pragma once

#include <radiant/math.h>
#include <radiant/params.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace radiant {

class Scene;

// A scene entity before it is built: its "type" and the rest of its
// parameters. Materials also carry their name.
struct EntityDesc {
  std::string type;
  std::string name;
  ParamSet params;
};

struct SceneDescription {
  std::string file;
  std::shared_ptr<const PositionMap> positions;  // shared with every ParamSet
  ParamSet camera;
  std::vector<EntityDesc> materials;
  std::vector<EntityDesc> shapes;
  std::vector<EntityDesc> lights;
  ParamSet render;                  // empty object when absent
  std::optional<nlohmann::json> ambient;  // number, [r,g,b] or "auto"
};

// Reads and checks the JSON structure (syntax with line:column, top-level
// keys, the types of the sections) and records where every value is.
// Throws InputError.
SceneDescription parse_scene_file(const std::string& path);
SceneDescription parse_scene_text(const std::string& text, const std::string& file,
                                  const std::filesystem::path& dir);

}  // namespace radiant
