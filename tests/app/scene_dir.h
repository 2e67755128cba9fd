// A scratch scene that reads every kind of file a scene can: s.json, an OBJ
// mesh (tri.obj) with its MTL (tri.mtl), and a 4x2 environment map
// (sky.hdr). For the tests of outputs and resumes, which must see each input.
#pragma once

#include <radiant/image_io.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/binary_runner.h"

namespace radiant::test {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct SceneDir {
  ScratchDir dir;
  std::string scene;
  // `scene_json` names tri.obj and sky.hdr; the map is `sky` everywhere.
  SceneDir(const char* scene_json, float sky) {
    scene = dir.write("s.json", scene_json).string();
    dir.write("tri.obj", "mtllib tri.mtl\nv -1 -1 0\nv 1 -1 0\nv 0 1 0\nusemtl grey\nf 1 2 3\n");
    dir.write("tri.mtl", "newmtl grey\nKd 0.5 0.5 0.5\n");
    Image map(4, 2, {"R", "G", "B"});
    for (auto& plane : map.planes) std::fill(plane.begin(), plane.end(), sky);
    write_image(map, (dir / "sky.hdr").string());
  }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
  // `radiant render s.json --quiet` with `more` after it.
  std::vector<std::string> render(const std::vector<std::string>& more) const {
    std::vector<std::string> args = {"render", scene, "--quiet"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }
};

}  // namespace radiant::test
