// The files a scene reads besides its JSON (OBJ meshes, the MTL files they
// name, images such as environment maps), for the checks that protect them:
// no output may be one of them (src/io/output_file.h), and a checkpoint
// records their digests so that a resume notices an edit
// (docs/long_renders.md).
#pragma once

#include <radiant/scene.h>
#include <radiant/scene_file.h>

#include <string>
#include <vector>

namespace radiant {

// `read` (optional) is Scene::input_files of the scene built from `desc`:
// what the build already read (an OBJ's MTL list, its digest) is taken from
// there instead of reading the file again; the answers are the same.

// Every "file" a shape or light names, and the MTL files of its OBJ meshes:
// absolute, lexically normal, each once, in the order the scene names them.
// Throws InputError as build_scene() would for a file that does not exist.
std::vector<std::string> scene_input_files(const SceneDescription& desc,
                                           const std::vector<InputFileRecord>* read = nullptr);

// The digest of each of those files' bytes, as the JSON text
// [["/abs/file.obj", "0123456789abcdef"], ...] (header radiant:scene_files).
std::string scene_files_digest(const SceneDescription& desc, const std::vector<InputFileRecord>* read = nullptr);

// Compares `recorded` (scene_files_digest() when the checkpoint was written)
// with the files now. Throws InputError "CHECKPOINT: header
// radiant:scene_files: FILE (read by the scene) has changed since the
// checkpoint was written" (or cannot be read, or is no longer read).
void check_scene_files(const std::string& recorded, const SceneDescription& desc, const std::string& checkpoint,
                       const std::vector<InputFileRecord>* read = nullptr);

}  // namespace radiant
