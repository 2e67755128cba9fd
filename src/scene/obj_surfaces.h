// Turning a loaded OBJ/MTL file into the scene's surfaces and mesh lights.
#pragma once

#include <vector>

namespace radiant {

class SceneBuilder;
struct ObjData;

// Adds an OBJ shape's surfaces: faces whose MTL material has a non-zero Ke
// become a MeshLight (added through the builder, radiance Ke per face, no
// BSDF: they only emit); the other faces keep face_bsdf (one entry for all,
// or one per triangle of obj.mesh).
void add_obj_surfaces(ObjData obj, std::vector<int> face_bsdf, SceneBuilder& builder);

}  // namespace radiant
