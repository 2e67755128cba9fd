#include <radiant/film.h>

namespace radiant {

Image::Image(int w, int h, std::vector<std::string> names) : width(w), height(h), channels(std::move(names)) {
  planes.assign(channels.size(), std::vector<float>(size_t(w) * h, 0.0f));
}

int Image::channel(const std::string& name) const {
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  return -1;
}

Rgb Image::rgb(int x, int y) const {
  const int r = channel("R"), g = channel("G"), b = channel("B");
  return {r >= 0 ? at(r, x, y) : 0.0f, g >= 0 ? at(g, x, y) : 0.0f, b >= 0 ? at(b, x, y) : 0.0f};
}

}  // namespace radiant
