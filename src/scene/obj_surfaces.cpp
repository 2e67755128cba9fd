// An OBJ shape's surfaces and emitters (scene/obj_surfaces.h).
#include "scene/obj_surfaces.h"

#include <radiant/scene_builder.h>

#include "io/obj_mesh.h"
#include "lights/mesh.h"

namespace radiant {

void add_obj_surfaces(ObjData obj, std::vector<int> face_bsdf, SceneBuilder& builder) {
  const size_t n = obj.mesh.triangle_count();
  std::vector<bool> emits(n, false), reflects(n, true);
  std::vector<Rgb> radiance;
  for (size_t i = 0; i < n; ++i) {
    const int m = i < obj.face_material.size() ? obj.face_material[i] : -1;
    if (m < 0 || is_black(obj.materials[m].ke)) continue;
    emits[i] = true;
    reflects[i] = false;
    radiance.push_back(obj.materials[m].ke);
  }
  if (radiance.empty()) {
    builder.add_mesh(std::make_unique<TriangleMesh>(std::move(obj.mesh)), std::move(face_bsdf), -1);
    return;
  }
  // The reflecting faces, with their materials.
  if (radiance.size() < n) {
    std::vector<int> kept_bsdf;
    if (face_bsdf.size() == 1) {
      kept_bsdf = face_bsdf;
    } else {
      for (size_t i = 0; i < n; ++i)
        if (reflects[i]) kept_bsdf.push_back(face_bsdf[i]);
    }
    builder.add_mesh(std::make_unique<TriangleMesh>(submesh(obj.mesh, reflects)), std::move(kept_bsdf), -1);
  }
  // The emitting faces: a light of their own.
  const int index = builder.next_light_index();
  const TriangleMesh* mesh = builder.add_mesh(std::make_unique<TriangleMesh>(submesh(obj.mesh, emits)), {}, index);
  builder.add_light(std::make_unique<MeshLight>(mesh, std::move(radiance)));
}

}  // namespace radiant
