// Building scenes from JSON text in tests, and 1x1-pixel renders whose mean
// and standard error feed the t-test.
#pragma once

#include <radiant/render.h>
#include <radiant/scene.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include "support/stats.h"

#include <string>

namespace radiant::test {

// Parses and builds a scene from JSON text (relative files resolve against
// the source tree's scenes/ folder).
Scene scene_from_json(const std::string& json, const BuildOptions& options = {});

// Renders the scene (whatever its resolution) and returns pixel (x, y)'s
// luminance-free channel `channel` (0 = R) as an Estimate from the per-pixel
// mean and standard error.
Estimate render_pixel(const Scene& scene, const RenderOptions& options, int x = 0, int y = 0, int channel = 0);

}  // namespace radiant::test
