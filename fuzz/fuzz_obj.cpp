// libFuzzer harness for OBJ/MTL loading (load_obj, src/io/obj_mesh.h).
//
// The input is an OBJ file, optionally followed by a line "#--mtl--" and an
// MTL file. They are written as mesh.obj and mesh.mtl into the process's
// scratch directory (so "mtllib mesh.mtl" finds the second part) and loaded.
// InputError is the expected answer to bad input; a crash, a sanitizer
// report, a leak or any other exception is a finding.
#include "fuzz_support.h"

#include "io/obj_mesh.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace radiant;
  if (size > fuzz::kMaxInputBytes) return -1;  // not added to the corpus
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kMarker = "#--mtl--";
  std::string_view obj = input, mtl;
  // The marker counts at the start of the input or of a line.
  size_t at = input.rfind(kMarker, 0) == 0 ? 0 : input.find("\n" + std::string(kMarker));
  if (at != std::string_view::npos) {
    const size_t begin = at == 0 ? 0 : at + 1;
    obj = input.substr(0, begin);
    size_t mtl_begin = begin + kMarker.size();
    if (mtl_begin < input.size() && input[mtl_begin] == '\n') ++mtl_begin;
    mtl = input.substr(mtl_begin);
  }
  const auto& dir = fuzz::scratch_dir();
  fuzz::write_file(dir / "mesh.obj", obj);
  fuzz::write_file(dir / "mesh.mtl", mtl);
  fuzz::expect_input_errors_only([&] {
    const ObjData data = load_obj(dir / "mesh.obj", "fuzz");
    // The loader's promise to its callers: a finished mesh whose indices
    // all name a vertex, one material slot per triangle.
    const TriangleMesh& m = data.mesh;
    if (data.face_material.size() != m.triangle_count()) std::abort();
    for (size_t i = 0; i < 3 * m.triangle_count(); ++i) {
      if (m.indices[i] >= m.vertex_count()) std::abort();
    }
    for (int id : data.face_material) {
      if (id < -1 || id >= static_cast<int>(data.materials.size())) std::abort();
    }
  });
  return 0;
}
