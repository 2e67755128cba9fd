// Wavefront OBJ (and its MTL) through tinyobjloader.
#pragma once

#include <radiant/scene.h>

#include <filesystem>
#include <string>
#include <vector>

namespace radiant {

struct ObjMaterial {
  std::string name;
  Rgb kd{0.8f}, ks{0.0f}, ke{0.0f};
  float ns = 1.0f;
};

struct ObjData {
  TriangleMesh mesh;               // finished (padded), world space as in the file
  std::vector<int> face_material;  // per triangle, index into materials or -1
  std::vector<ObjMaterial> materials;
  bool had_normals = false;        // file normals used; else area-weighted
  // What the load read: the digest of the OBJ's bytes (file_digest's) and
  // the MTL files it named (mtl_files_of's answer), so that the resume
  // digest and the list of input files need not read the OBJ again.
  std::string digest;
  std::vector<std::filesystem::path> mtl_files;
};

// Loads and triangulates an OBJ. `where` prefixes error messages
// ("scene.json: shapes[0].file"). Throws InputError for a missing or broken
// file, an empty mesh or non-finite data.
ObjData load_obj(const std::filesystem::path& path, const std::string& where);

// Keeps the triangles `keep` says to keep, dropping unused vertices.
TriangleMesh submesh(const TriangleMesh& mesh, const std::vector<bool>& keep);

}  // namespace radiant
