#include "io/obj_mesh.h"

#include <radiant/checkpoint.h>
#include <radiant/error.h>

#include "io/file_bytes.h"
#include "io/obj_check.h"

#include <tiny_obj_loader.h>

#include <istream>
#include <map>
#include <streambuf>
#include <string_view>

namespace radiant {

namespace {

// A read-only stream over bytes in memory, for tinyobjloader's istream API.
class MemoryBuffer : public std::streambuf {
 public:
  explicit MemoryBuffer(std::string_view bytes) {
    char* begin = const_cast<char*>(bytes.data());  // never written: no put area
    setg(begin, begin, begin + bytes.size());
  }
};

struct ParsedObj {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
};

// tinyobjloader on the OBJ's bytes, its MTL files found as ObjReader::
// ParseFromFile finds them (beside the OBJ).
ParsedObj parse_obj(std::string_view text, const std::filesystem::path& path, const std::string& where) {
  MemoryBuffer buffer(text);
  std::istream in(&buffer);
  std::string dir = path.parent_path().string();
  if (!dir.empty() && dir.back() != '/') dir += '/';
  tinyobj::MaterialFileReader mtl_reader(dir);
  ParsedObj out;
  std::string warn, err;
  if (!tinyobj::LoadObj(&out.attrib, &out.shapes, &out.materials, &warn, &err, &in, &mtl_reader,
                        /*triangulate=*/true, /*default_vcols_fallback=*/false)) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    for (char& c : err) if (c == '\n') c = ' ';
    throw InputError(where + ": cannot read OBJ " + path.string() + (err.empty() ? "" : ": " + err));
  }
  return out;
}

}  // namespace

ObjData load_obj(const std::filesystem::path& path, const std::string& where) {
  ObjData out;
  ParsedObj parsed;
  {
    // One read of the file for the digest, the checks and the parser.
    const FileBytes bytes(path.string(), where);
    out.digest = bytes_digest(bytes.view());
    // Malformed numbers, bad indices and missing MTL files, with their line
    // (tinyobjloader would read most of them as something else).
    out.mtl_files = check_obj(bytes.view(), path, where);
    parsed = parse_obj(bytes.view(), path, where);
  }
  const auto& attrib = parsed.attrib;
  const auto& shapes = parsed.shapes;
  const auto& mtls = parsed.materials;

  for (const auto& m : mtls) {
    ObjMaterial om;
    om.name = m.name;
    om.kd = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
    om.ks = {m.specular[0], m.specular[1], m.specular[2]};
    om.ke = {m.emission[0], m.emission[1], m.emission[2]};
    om.ns = m.shininess;
    out.materials.push_back(om);
  }

  // One output vertex per distinct (position, normal, texcoord) triple, in
  // the order first seen. Most files give a position one normal and one
  // texcoord, so the first triple of each position sits in a flat table and
  // only the others go through a map.
  constexpr uint32_t kUnseen = ~0u;
  const size_t position_count = attrib.vertices.size() / 3;
  std::vector<uint32_t> first_vertex(position_count, kUnseen);
  std::vector<std::pair<int, int>> first_key(position_count);
  std::map<std::tuple<int, int, int>, uint32_t> other_vertices;
  TriangleMesh& mesh = out.mesh;
  bool all_normals = true;
  size_t corner_count = 0;
  for (const auto& shape : shapes) {
    for (const auto& idx : shape.mesh.indices) all_normals = all_normals && idx.normal_index >= 0;
    corner_count += shape.mesh.indices.size();
  }
  mesh.indices.reserve(corner_count);
  mesh.positions.reserve(position_count + 1);
  if (all_normals) mesh.normals.reserve(position_count);
  mesh.uvs.reserve(position_count);
  for (const auto& shape : shapes) {
    const auto& ids = shape.mesh.indices;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      if (shape.mesh.num_face_vertices[f] != 3) throw InputError(where + ": " + path.string() + ": face is not a triangle");
      for (int k = 0; k < 3; ++k) {
        const tinyobj::index_t& id = ids[3 * f + k];
        if (id.vertex_index < 0 || size_t(3 * id.vertex_index + 2) >= attrib.vertices.size()) {
          throw InputError(where + ": " + path.string() + ": face refers to a missing vertex");
        }
        const int ni = all_normals ? id.normal_index : -1;
        const int ti = id.texcoord_index;
        const uint32_t next = static_cast<uint32_t>(mesh.positions.size());
        uint32_t vertex = next;
        bool inserted = false;
        if (first_vertex[id.vertex_index] == kUnseen) {
          first_vertex[id.vertex_index] = next;
          first_key[id.vertex_index] = {ni, ti};
          inserted = true;
        } else if (first_key[id.vertex_index] == std::make_pair(ni, ti)) {
          vertex = first_vertex[id.vertex_index];
        } else {
          const auto [it, added] = other_vertices.try_emplace(std::make_tuple(id.vertex_index, ni, ti), next);
          vertex = it->second;
          inserted = added;
        }
        if (inserted) {
          const float* v = &attrib.vertices[3 * id.vertex_index];
          mesh.positions.emplace_back(v[0], v[1], v[2]);
          if (!is_finite(mesh.positions.back())) throw InputError(where + ": " + path.string() + ": vertex is not finite");
          if (all_normals) {
            if (size_t(3 * ni + 2) >= attrib.normals.size()) {
              throw InputError(where + ": " + path.string() + ": face refers to a missing normal");
            }
            const float* n = &attrib.normals[3 * ni];
            Vec3 nn(n[0], n[1], n[2]);
            const float len = glm::length(nn);
            mesh.normals.push_back(len > 0.0f && std::isfinite(len) ? nn / len : Vec3(0.0f));
          }
          if (ti >= 0 && size_t(2 * ti + 1) < attrib.texcoords.size()) {
            mesh.uvs.emplace_back(attrib.texcoords[2 * ti], attrib.texcoords[2 * ti + 1]);
          } else {
            mesh.uvs.emplace_back(0.0f, 0.0f);
          }
        }
        mesh.indices.push_back(vertex);
      }
      out.face_material.push_back(shape.mesh.material_ids.empty() ? -1 : shape.mesh.material_ids[f]);
    }
  }
  if (mesh.indices.empty()) throw InputError(where + ": " + path.string() + ": the OBJ has no faces");
  bool any_uv = false;
  for (const Vec2& uv : mesh.uvs) any_uv = any_uv || uv != Vec2(0.0f);
  if (!any_uv) mesh.uvs = {};  // release the storage, not only the size
  mesh.uvs.shrink_to_fit();
  mesh.normals.shrink_to_fit();
  out.had_normals = all_normals && !mesh.normals.empty();
  // Zero-length file normals fall back to the computed ones.
  bool bad_normal = false;
  for (const Vec3& n : mesh.normals) bad_normal = bad_normal || n == Vec3(0.0f);
  mesh.finish();
  if (!out.had_normals || bad_normal) {
    mesh.compute_vertex_normals();
    out.had_normals = false;
  }
  return out;
}

TriangleMesh submesh(const TriangleMesh& mesh, const std::vector<bool>& keep) {
  TriangleMesh out;
  std::vector<int64_t> remap(mesh.vertex_count(), -1);
  for (size_t tri = 0; tri < mesh.triangle_count(); ++tri) {
    if (!keep[tri]) continue;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.indices[3 * tri + k];
      if (remap[v] < 0) {
        remap[v] = static_cast<int64_t>(out.positions.size());
        out.positions.push_back(mesh.positions[v]);
        if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[v]);
        if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[v]);
      }
      out.indices.push_back(static_cast<uint32_t>(remap[v]));
    }
  }
  out.finish();
  return out;
}

}  // namespace radiant
