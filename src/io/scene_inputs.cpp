#include "io/scene_inputs.h"

#include <radiant/checkpoint.h>
#include <radiant/error.h>

#include "io/obj_check.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

namespace radiant {

namespace {

const InputFileRecord* find_read(const std::vector<InputFileRecord>* read, const std::string& path) {
  if (!read) return nullptr;
  for (const InputFileRecord& r : *read)
    if (r.path == path) return &r;
  return nullptr;
}

// The file's digest, from what the build read when it has it.
std::string digest_of(const std::string& file, const std::vector<InputFileRecord>* read) {
  const InputFileRecord* r = find_read(read, file);
  return r ? r->digest : file_digest(file);
}

}  // namespace

std::vector<std::string> scene_input_files(const SceneDescription& desc, const std::vector<InputFileRecord>* read) {
  std::vector<std::string> files;
  const auto normal = [](const std::filesystem::path& p) { return std::filesystem::absolute(p).lexically_normal().string(); };
  const auto add = [&files, &normal](const std::filesystem::path& p) {
    const std::string name = normal(p);
    if (std::find(files.begin(), files.end(), name) == files.end()) files.push_back(name);
  };
  for (const auto* group : {&desc.shapes, &desc.lights}) {
    for (const EntityDesc& e : *group) {
      if (!e.params.has("file")) continue;
      const std::filesystem::path file = e.params.get_file("file");
      add(file);
      if (e.type != "mesh") continue;
      // Meshes are OBJ files, which may name MTL files.
      if (const InputFileRecord* r = find_read(read, normal(file))) {
        for (const std::string& mtl : r->mtl_files) add(mtl);
      } else {
        for (const auto& mtl : mtl_files_of(file)) add(mtl);
      }
    }
  }
  return files;
}

std::string scene_files_digest(const SceneDescription& desc, const std::vector<InputFileRecord>* read) {
  nlohmann::json list = nlohmann::json::array();
  for (const std::string& file : scene_input_files(desc, read)) list.push_back({file, digest_of(file, read)});
  return list.dump();
}

void check_scene_files(const std::string& recorded, const SceneDescription& desc, const std::string& checkpoint,
                       const std::vector<InputFileRecord>* read) {
  const std::string where = checkpoint + ": header radiant:scene_files: ";
  nlohmann::json list;
  try {
    list = nlohmann::json::parse(recorded);
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + "not a list of files and digests");
  }
  if (!list.is_array()) throw InputError(where + "not a list of files and digests");
  const std::vector<std::string> now = scene_input_files(desc, read);
  for (const auto& entry : list) {
    if (!entry.is_array() || entry.size() != 2 || !entry[0].is_string() || !entry[1].is_string())
      throw InputError(where + "not a list of files and digests");
    const std::string file = entry[0].get<std::string>();
    if (std::find(now.begin(), now.end(), file) == now.end())
      throw InputError(where + file + " is no longer read by the scene");
    std::string digest;
    try {
      digest = digest_of(file, read);
    } catch (const InputError&) {
      throw InputError(where + file + " (read by the scene) cannot be read");
    }
    if (digest != entry[1].get<std::string>())
      throw InputError(where + file + " (read by the scene) has changed since the checkpoint was written");
  }
  if (now.size() != list.size()) throw InputError(where + "the scene now reads other files than when it was written");
}

}  // namespace radiant
