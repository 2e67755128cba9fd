// Line-by-line checks of an OBJ file and of the MTL files it names, made
// before tinyobjloader reads them. tinyobjloader reads "nan" and other
// malformed numbers as 0, a short "v 1 2" with z = 0, "Kd 0.5" as red, lets
// 1e39 become infinity, ignores a missing mtllib, and leaves an out-of-range
// normal or texture-coordinate index for the caller to trip over; none of
// that may reach a render (docs/bad_input.md).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace radiant {

// Throws InputError "<where>: <file>: line <N>: <what is wrong>" for the first
// problem found in `obj` or in an MTL file it names:
// - v / vn / vt: the wrong number of components, or one that is not a
//   finite number within float range;
// - f: fewer than 3 vertices, a malformed or zero index, an index (positive,
//   or negative = relative) outside the vertices, normals or texture
//   coordinates the file defines;
// - mtllib: a file that does not exist; usemtl: a material no loaded MTL
//   defines;
// - in the MTL: Ka / Kd / Ks / Ke / Kt / Tf not 3 finite, non-negative
//   numbers; Ns negative or not finite; Ni / d / Tr not finite.
// Statements radiant does not use (o, g, s, l, p, vp, map_*, ...) are not
// checked. `text` is the bytes of the file `obj` (io/file_bytes.h: read
// once for the checks, the digest and the parser); `where` is the scene's
// "scene.json: shapes[0].file". Returns the MTL files the OBJ reads, each
// once, as mtl_files_of() finds them.
std::vector<std::filesystem::path> check_obj(std::string_view text, const std::filesystem::path& obj,
                                             const std::string& where);

// The MTL files `obj` reads: for each mtllib line, the first of its names
// that exists (as tinyobjloader picks it). An unreadable OBJ names none.
std::vector<std::filesystem::path> mtl_files_of(const std::filesystem::path& obj);

}  // namespace radiant
