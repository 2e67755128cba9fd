#include "support/scene_support.h"

#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

namespace radiant::test {

Scene scene_from_json(const std::string& json, const BuildOptions& options) {
  return build_scene(parse_scene_text(json, "test.json", std::filesystem::path(RADIANT_SOURCE_DIR) / "scenes"),
                     options);
}

Estimate render_pixel(const Scene& scene, const RenderOptions& options, int x, int y, int channel) {
  const Image image = render(scene, options, {"stderr"});
  Estimate e;
  e.n = static_cast<size_t>(options.spp);
  e.mean = image.at(channel, x, y);
  e.stderr_ = image.at(image.channel("stderr.R") + channel, x, y);
  return e;
}

}  // namespace radiant::test
