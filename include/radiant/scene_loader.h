// Building a scene from its description (radiant/scene_file.h): the factory
// tables of src/scene/ turn every entity into lights, materials and surfaces.
#pragma once

#include <radiant/scene.h>
#include <radiant/scene_file.h>

#include <string>

namespace radiant {

// How strict building is. strict_energy (--strict-energy): a material that
// reflects more than it receives is an InputError; without it, a warning in
// Scene::warnings and the material as written (docs/materials.md).
struct BuildOptions {
  bool strict_energy = false;
};

// Builds every camera, material, shape and light (loading meshes and images)
// and commits the scene. Throws InputError for bad parameters.
Scene build_scene(const SceneDescription& desc, const BuildOptions& options = {});

// Prints the scene's warnings on stderr, one "warning: ..." line each.
void print_warnings(const Scene& scene);

// parse_scene_file + build_scene + print_warnings.
Scene load_scene(const std::string& path);

}  // namespace radiant
