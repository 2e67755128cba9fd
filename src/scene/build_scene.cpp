// SceneDescription -> Scene: the explicit name -> factory tables for
// materials, shapes and lights.
#include <radiant/error.h>
#include <radiant/scene_builder.h>
#include <radiant/scene_loader.h>

#include "bsdfs/ashikhmin_shirley.h"
#include "bsdfs/blinn_phong.h"
#include "bsdfs/energy.h"
#include "bsdfs/ggx.h"
#include "bsdfs/lambert.h"
#include "bsdfs/phong.h"
#include "io/obj_mesh.h"
#include "lights/directional.h"
#include "lights/environment.h"
#include "lights/mesh.h"
#include "lights/point.h"
#include "lights/quad.h"
#include "lights/sphere.h"
#include "lights/spot.h"
#include "scene/obj_surfaces.h"

#include <functional>
#include <limits>
#include <sstream>
#include <iostream>
#include <map>

namespace radiant {

namespace {

// Material factories get the builder for the energy rule (strict or a warning).
using BsdfFactory = std::function<std::unique_ptr<Bsdf>(const ParamSet&, SceneBuilder&)>;
using LightFactory = std::function<std::unique_ptr<Light>(const ParamSet&, SceneBuilder&)>;

const std::map<std::string, BsdfFactory>& bsdf_factories() {
  static const std::map<std::string, BsdfFactory> table = {
      {"ashikhmin_shirley", [](const ParamSet& p, SceneBuilder&) { return AshikhminShirley::create(p); }},
      {"blinn_phong", &BlinnPhong::create},
      {"ggx", [](const ParamSet& p, SceneBuilder&) { return Ggx::create(p); }},
      {"lambert", [](const ParamSet& p, SceneBuilder&) { return Lambert::create(p); }},
      {"phong", &Phong::create},
  };
  return table;
}

const std::map<std::string, LightFactory>& light_factories() {
  static const std::map<std::string, LightFactory> table = {
      {"point", [](const ParamSet& p, SceneBuilder&) { return PointLight::create(p); }},
      {"spot", [](const ParamSet& p, SceneBuilder&) { return SpotLight::create(p); }},
      {"directional", [](const ParamSet& p, SceneBuilder&) { return DirectionalLight::create(p); }},
      {"sphere", &SphereLight::create},
      {"quad", &QuadLight::create},
      {"mesh", &MeshLight::create},
      {"environment", EnvironmentLight::create},
  };
  return table;
}

template <typename Table>
std::string known_names(const Table& table) {
  std::string out;
  for (const auto& [name, f] : table) out += (out.empty() ? "" : ", ") + name;
  return out;
}

CameraDesc build_camera(const ParamSet& p) {
  CameraDesc c;
  const std::string type = p.get_string("type", "perspective");
  if (type == "perspective") {
    c.projection = Projection::Perspective;
  } else if (type == "orthographic") {
    c.projection = Projection::Orthographic;
  } else {
    p.fail("type", "unknown camera type \"" + type + "\" (expected perspective or orthographic)");
  }
  c.position = p.get_vec3("position", Vec3(0, 0, 1));
  c.look_at = p.get_vec3("look_at", Vec3(0, 0, 0));
  c.up = p.get_vec3("up", Vec3(0, 1, 0));
  const float view_distance = glm::length(c.look_at - c.position);
  if (!(view_distance > 0.0f)) p.fail("look_at", "must differ from position");
  if (!std::isfinite(view_distance)) p.fail("look_at", "too far from position to take a direction");
  if (!(glm::length(Vec3d(c.up)) >= 1e-12)) p.fail("up", "direction has zero length");
  const Vec3 fwd = glm::normalize(c.look_at - c.position);
  if (!(glm::length(glm::cross(fwd, c.up)) > 1e-6f)) p.fail("up", "must not be parallel to the view direction");
  if (c.projection == Projection::Perspective) {
    if (p.has("height")) p.fail("height", "only applies to an orthographic camera (use fov_y)");
    c.fov_y_degrees = p.get_positive("fov_y", 40.0f);
    if (!(c.fov_y_degrees < 180.0f)) p.fail("fov_y", "must be below 180 degrees");
  } else {
    if (p.has("fov_y")) p.fail("fov_y", "only applies to a perspective camera (use height)");
    c.height = p.get_positive("height", 2.0f);
  }
  if (p.has("resolution")) {
    const std::vector<int> r = p.get_int_list("resolution");
    if (r.size() != 2) p.fail("resolution", "expected [width, height]");
    if (r[0] <= 0 || r[1] <= 0 || r[0] > 32768 || r[1] > 32768) {
      p.fail("resolution", "width and height must lie in [1, 32768]");
    }
    c.width_px = r[0];
    c.height_px = r[1];
  }
  p.check_unused();
  return c;
}

// A UV sphere of n_theta rings and n_phi segments with exact radial vertex
// normals, for comparing the classic shading models on a tessellation.
std::unique_ptr<TriangleMesh> tessellate_sphere(Vec3 center, float radius, int n_theta, int n_phi) {
  auto m = std::make_unique<TriangleMesh>();
  for (int i = 0; i <= n_theta; ++i) {
    const float theta = kPi * float(i) / float(n_theta);
    for (int j = 0; j <= n_phi; ++j) {
      const float phi = kTwoPi * float(j) / float(n_phi);
      const Vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      m->positions.push_back(center + radius * n);
      m->normals.push_back(n);
      m->uvs.emplace_back(float(j) / float(n_phi), float(i) / float(n_theta));
    }
  }
  const auto at = [n_phi](int i, int j) { return static_cast<uint32_t>(i * (n_phi + 1) + j); };
  for (int i = 0; i < n_theta; ++i) {
    for (int j = 0; j < n_phi; ++j) {
      // Counter-clockwise seen from outside; skip the degenerate pole halves.
      if (i != 0) m->indices.insert(m->indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
      if (i != n_theta - 1) m->indices.insert(m->indices.end(), {at(i, j + 1), at(i + 1, j), at(i + 1, j + 1)});
    }
  }
  m->finish();
  return m;
}

int material_index(const ParamSet& p, const std::map<std::string, int>& names) {
  const std::string name = p.get_string("material");
  const auto it = names.find(name);
  if (it == names.end()) p.fail("material", "unknown material \"" + name + "\"");
  return it->second;
}

// The radiant material an OBJ/MTL material maps to: Lambert from Kd, plus a
// normalized Phong lobe when Ks is non-zero.
std::unique_ptr<Bsdf> bsdf_from_mtl(const ObjMaterial& m, const std::string& where, SceneBuilder& builder);

void build_shape(const EntityDesc& e, Scene& scene, SceneBuilder& builder, std::map<std::string, int>& names) {
  const ParamSet& p = e.params;
  // Optional world direction for anisotropic materials (docs/materials.md).
  const Vec3 tangent = p.has("tangent") ? p.get_direction("tangent") : Vec3(0.0f);
  if (e.type == "sphere") {
    const Vec3 center = p.get_vec3("center");
    const float radius = p.get_positive("radius", 1.0f);
    const int bsdf = material_index(p, names);
    if (p.has("tessellation")) {
      const std::vector<int> t = p.get_int_list("tessellation");
      if (t.size() != 2 || t[0] < 2 || t[1] < 3 || t[0] > 4096 || t[1] > 4096) {
        p.fail("tessellation", "expected [n_theta >= 2, n_phi >= 3]");
      }
      builder.add_mesh(tessellate_sphere(center, radius, t[0], t[1]), {bsdf}, -1, tangent);
    } else {
      builder.add_sphere(center, radius, bsdf, -1);
      scene.surfaces.back().tangent = tangent;
    }
  } else if (e.type == "quad") {
    const Vec3 corner = p.get_vec3("corner");
    const Vec3 eu = p.get_vec3("edge_u"), ev = p.get_vec3("edge_v");
    SceneBuilder::check_quad_edges(p, eu, ev);
    const int bsdf = material_index(p, names);
    builder.add_mesh(SceneBuilder::quad_mesh(corner, eu, ev), {bsdf}, -1, p.has("tangent") ? tangent : glm::normalize(eu));
  } else if (e.type == "mesh") {
    const auto path = p.get_file("file");
    ObjData obj = load_obj(path, p.where("file"));
    builder.record_input(path, std::move(obj.digest), obj.mtl_files);
    std::vector<int> face_bsdf;
    if (p.has("material")) {
      face_bsdf = {material_index(p, names)};
    } else {
      // The OBJ's own materials; faces without one get a default grey.
      std::vector<int> mtl_to_bsdf(obj.materials.size());
      for (size_t i = 0; i < obj.materials.size(); ++i) {
        const std::string key = path.string() + "#" + obj.materials[i].name;
        auto it = names.find(key);
        if (it == names.end()) {
          scene.bsdfs.push_back(bsdf_from_mtl(obj.materials[i], p.where("file"), builder));
          scene.bsdf_names.push_back(obj.materials[i].name);
          it = names.emplace(key, static_cast<int>(scene.bsdfs.size() - 1)).first;
        }
        mtl_to_bsdf[i] = it->second;
      }
      int fallback = -1;
      for (int m : obj.face_material) {
        if (m >= 0) continue;
        if (fallback < 0) {
          scene.bsdfs.push_back(std::make_unique<Lambert>(Rgb(0.8f)));
          scene.bsdf_names.push_back("obj-default");
          fallback = static_cast<int>(scene.bsdfs.size() - 1);
        }
      }
      for (int m : obj.face_material) face_bsdf.push_back(m >= 0 ? mtl_to_bsdf[m] : fallback);
    }
    // Faces whose MTL material has a non-zero Ke become a mesh light, which
    // needs some area to emit from.
    double emitting_area = 0.0;
    std::string emitter;
    for (size_t i = 0; i < obj.mesh.triangle_count(); ++i) {
      const int m = i < obj.face_material.size() ? obj.face_material[i] : -1;
      if (m < 0 || is_black(obj.materials[m].ke)) continue;
      if (emitter.empty()) emitter = obj.materials[m].name;
      emitting_area += obj.mesh.area(i);
    }
    if (!emitter.empty() && !(emitting_area > 0.0)) {
      p.fail("file", path.string() + ": the faces with an emitting material (Ke, \"" + emitter + "\") have no area");
    }
    const size_t first_surface = scene.surfaces.size();
    add_obj_surfaces(std::move(obj), std::move(face_bsdf), builder);
    for (size_t i = first_surface; i < scene.surfaces.size(); ++i) scene.surfaces[i].tangent = tangent;
  } else {
    p.fail("", "unknown shape type \"" + e.type + "\" (expected mesh, sphere or quad)");
  }
  p.check_unused();
}

Ambient build_ambient(const SceneDescription& desc) {
  Ambient a;
  if (!desc.ambient) return a;
  const nlohmann::json& v = *desc.ambient;
  if (v.is_string()) {
    if (v.get<std::string>() != "auto") {
      throw InputError(scene_place(desc.file, desc.positions.get(), "ambient") + ": expected a colour or \"auto\"");
    }
    a.mode = AmbientMode::Auto;
    return a;
  }
  const ParamSet p(nlohmann::json{{"ambient", v}}, desc.file, "", {}, desc.positions);
  a.mode = AmbientMode::Constant;
  a.value = p.get_rgb("ambient");
  return a;
}

std::unique_ptr<Bsdf> bsdf_from_mtl(const ObjMaterial& m, const std::string& where, SceneBuilder& builder) {
  const Rgb kd = glm::clamp(m.kd, Rgb(0.0f), Rgb(1.0f));
  Rgb ks = glm::clamp(m.ks, Rgb(0.0f), Rgb(1.0f));
  if (is_black(ks)) return std::make_unique<Lambert>(kd);
  // Normalized Phong; an MTL that reflects more than it receives has its Ks
  // scaled down with a warning (docs/materials.md).
  const float ns = std::isfinite(m.ns) ? std::max(m.ns, 0.0f) : 1.0f;
  std::string message;
  if (clamp_energy(kd, ks, Phong::max_lobe_albedo(ns, PhongVariant::Normalized), message)) {
    builder.warn(where + ": material \"" + m.name + "\": " + message);
  }
  return std::make_unique<Phong>(kd, ks, ns, PhongVariant::Normalized);
}

}  // namespace

Scene build_scene(const SceneDescription& desc, const BuildOptions& options) {
  Scene scene;
  scene.source = desc.file;
  scene.camera = Camera(build_camera(desc.camera));
  SceneBuilder builder(scene, options.strict_energy);

  // Materials, by name.
  std::map<std::string, int> names;
  for (const EntityDesc& m : desc.materials) {
    const auto it = bsdf_factories().find(m.type);
    if (it == bsdf_factories().end()) {
      m.params.fail("", "unknown material type \"" + m.type + "\" (expected " + known_names(bsdf_factories()) + ")");
    }
    scene.bsdfs.push_back(it->second(m.params, builder));
    scene.bsdf_names.push_back(m.name);
    names[m.name] = static_cast<int>(scene.bsdfs.size() - 1);
    m.params.check_unused();
  }

  for (const EntityDesc& s : desc.shapes) build_shape(s, scene, builder, names);

  for (const EntityDesc& l : desc.lights) {
    const auto it = light_factories().find(l.type);
    if (it == light_factories().end()) {
      l.params.fail("", "unknown light type \"" + l.type + "\" (expected " + known_names(light_factories()) + ")");
    }
    auto light = it->second(l.params, builder);
    l.params.check_unused();
    scene.lights.push_back(std::move(light));
  }

  scene.ambient = build_ambient(desc);
  scene.commit();
  return scene;
}

void print_warnings(const Scene& scene) {
  for (const std::string& w : scene.warnings) std::cerr << "warning: " << w << "\n";
}

Scene load_scene(const std::string& path) {
  Scene scene = build_scene(parse_scene_file(path));
  print_warnings(scene);
  return scene;
}

}  // namespace radiant
