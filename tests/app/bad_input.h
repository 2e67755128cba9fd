// The bad-input contract (SPEC.md "Exit status", docs/bad_input.md), checked
// through the real binary and through the library calls `radiant render`
// makes before rendering. Shared by scene_errors_test.cpp (scene JSON and
// flags) and bad_input_test.cpp (OBJ/MTL and image files).
#pragma once

#include "app/binary_runner.h"

#include <string>
#include <vector>

namespace radiant::test {

// Runs `radiant args...` with -o, --preview and --stats-json pointing into a
// fresh directory (unless add_output is false) and checks the contract:
// exit status 2, exactly one line on stderr starting "radiant: error: " and
// holding every string of `must_name` (after check_place, for a scene given
// by its path as the second argument), nothing on stdout, and no file at all
// (no output, preview, stats file or temporary) in that directory.
void expect_bad_input(std::vector<std::string> args, const std::vector<std::string>& must_name,
                      bool add_output = true);

// What `radiant render SCENE` does before rendering, through the library:
// parse_scene_file, apply_render_block, build_scene, then the memory check
// of the camera's resolution. Checks that it throws InputError whose message
// starts with "<scene>:LINE:COLUMN: " (check_place), holds every string of
// `must_name` and is one line.
void expect_library_rejects(const std::string& scene, const std::vector<std::string>& must_name);

// A scene error's place, "scene:LINE:COLUMN: path: ...": checks that the
// scene file holds, at LINE:COLUMN, the entity `path` names (the key of a
// member, the first character of an array element; for a missing field the
// enclosing entity) and returns the message without ":LINE:COLUMN". A
// message about the scene that has no place fails, unless it is a JSON
// syntax error, which says "at line L, column C" itself.
std::string check_place(const std::string& message, const std::string& scene);

// A scene around one shape or light (JSON text of the entity) that is fine
// otherwise, written into `dir` as `name`; returns its path.
std::string write_scene_with(const ScratchDir& dir, const std::string& name, const std::string& shape,
                             const std::string& light);

}  // namespace radiant::test
