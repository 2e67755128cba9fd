// Where every value of a JSON text starts, for scene errors that an editor
// can jump to ("scene.json:12:5: materials.red.kd: ...").
#pragma once

#include <radiant/scene_file.h>

#include <string>

namespace radiant {

// Walks a text that nlohmann-json has already parsed (so it is valid JSON,
// with // and /* */ comments) and records the position of every value under
// its JSON path, of a member at its key. Throws InputError
// "file:LINE:COLUMN: path: duplicate key" for the second of two equal keys
// of one object, which the parser would silently keep instead of the first.
PositionMap locate_json_values(const std::string& text, const std::string& file);

}  // namespace radiant
