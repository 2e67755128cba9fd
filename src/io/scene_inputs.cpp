#include "io/scene_inputs.h"

#include <radiant/checkpoint.h>
#include <radiant/error.h>

#include "io/obj_check.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace radiant {

std::vector<std::string> scene_input_files(const SceneDescription& desc) {
  std::vector<std::string> files;
  const auto add = [&files](const std::filesystem::path& p) {
    const std::string name = std::filesystem::absolute(p).lexically_normal().string();
    if (std::find(files.begin(), files.end(), name) == files.end()) files.push_back(name);
  };
  for (const auto* group : {&desc.shapes, &desc.lights}) {
    for (const EntityDesc& e : *group) {
      if (!e.params.has("file")) continue;
      const std::filesystem::path file = e.params.get_file("file");
      add(file);
      // Meshes are OBJ files, which may name MTL files.
      if (e.type == "mesh")
        for (const auto& mtl : mtl_files_of(file)) add(mtl);
    }
  }
  return files;
}

std::string scene_files_digest(const SceneDescription& desc) {
  nlohmann::json list = nlohmann::json::array();
  for (const std::string& file : scene_input_files(desc)) list.push_back({file, file_digest(file)});
  return list.dump();
}

void check_scene_files(const std::string& recorded, const SceneDescription& desc, const std::string& checkpoint) {
  const std::string where = checkpoint + ": header radiant:scene_files: ";
  nlohmann::json list;
  try {
    list = nlohmann::json::parse(recorded);
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + "not a list of files and digests");
  }
  if (!list.is_array()) throw InputError(where + "not a list of files and digests");
  const std::vector<std::string> now = scene_input_files(desc);
  for (const auto& entry : list) {
    if (!entry.is_array() || entry.size() != 2 || !entry[0].is_string() || !entry[1].is_string())
      throw InputError(where + "not a list of files and digests");
    const std::string file = entry[0].get<std::string>();
    if (std::find(now.begin(), now.end(), file) == now.end())
      throw InputError(where + file + " is no longer read by the scene");
    std::string digest;
    try {
      digest = file_digest(file);
    } catch (const InputError&) {
      throw InputError(where + file + " (read by the scene) cannot be read");
    }
    if (digest != entry[1].get<std::string>())
      throw InputError(where + file + " (read by the scene) has changed since the checkpoint was written");
  }
  if (now.size() != list.size()) throw InputError(where + "the scene now reads other files than when it was written");
}

}  // namespace radiant
