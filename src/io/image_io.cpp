#include <radiant/error.h>
#include <radiant/image_io.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <unistd.h>

namespace radiant {

float linear_to_srgb(float x) {
  if (!(x > 0.0f)) return 0.0f;
  if (x >= 1.0f) return 1.0f;
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

static std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void write_image(const Image& image, const std::string& path, float exposure) {
  const std::string ext = lower_extension(path);
  const bool is_float = ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff" || ext == ".pfm";
  // Same directory, so the rename cannot cross file systems.
  const std::filesystem::path final_path(path);
  const std::filesystem::path tmp =
      final_path.parent_path() / (".radiant-" + std::to_string(::getpid()) + "-" + final_path.filename().string());

  std::vector<float> interleaved;
  OIIO::ImageSpec spec;
  if (is_float) {
    spec = OIIO::ImageSpec(image.width, image.height, static_cast<int>(image.channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channels;
    spec.alpha_channel = -1;
    const size_t nc = image.channels.size();
    interleaved.resize(size_t(image.width) * image.height * nc);
    for (size_t c = 0; c < nc; ++c)
      for (size_t i = 0; i < size_t(image.width) * image.height; ++i) interleaved[i * nc + c] = image.planes[c][i];
    for (const auto& [k, v] : image.metadata) spec.attribute("radiant:" + k, v);
    spec.attribute("compression", "zip");
  } else {
    spec = OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
    const float scale = std::exp2(exposure);
    interleaved.resize(size_t(image.width) * image.height * 3);
    const int ch[3] = {image.channel("R"), image.channel("G"), image.channel("B")};
    for (int c = 0; c < 3; ++c)
      for (size_t i = 0; i < size_t(image.width) * image.height; ++i)
        interleaved[i * 3 + c] = ch[c] >= 0 ? linear_to_srgb(scale * image.planes[ch[c]][i]) : 0.0f;
    spec.format = OIIO::TypeDesc::UINT8;
    spec.attribute("oiio:ColorSpace", "sRGB");
  }

  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw RenderError(path + ": cannot write this format: " + OIIO::geterror());
  if (!out->open(tmp.string(), spec)) throw RenderError(path + ": cannot open for writing: " + out->geterror());
  const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, interleaved.data());
  const bool closed = out->close();
  if (!ok || !closed) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw RenderError(path + ": writing failed: " + out->geterror());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, final_path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw RenderError(path + ": cannot move the finished file into place: " + ec.message());
  }
}

Image read_image(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": file not found");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw InputError(path + ": empty image");
  const size_t nc = spec.nchannels;
  std::vector<float> pixels(size_t(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw InputError(path + ": cannot read the image: " + in->geterror());
  }
  std::vector<std::string> names;
  for (size_t c = 0; c < nc; ++c) names.push_back(c < spec.channelnames.size() ? spec.channelnames[c] : "C" + std::to_string(c));
  // Single-channel and grey images read as grey RGB.
  if (nc == 1 || (nc == 2 && names[1] == "A")) names[0] = "Y";
  Image image(spec.width, spec.height, names);
  for (size_t c = 0; c < nc; ++c)
    for (size_t i = 0; i < size_t(spec.width) * spec.height; ++i) image.planes[c][i] = pixels[i * nc + c];
  if (image.channel("R") < 0 && image.channel("Y") >= 0) {
    const int y = image.channel("Y");
    for (const char* n : {"R", "G", "B"}) {
      image.channels.push_back(n);
      image.planes.push_back(image.planes[y]);
    }
  }
  for (const auto& attr : spec.extra_attribs) {
    const std::string name = attr.name().string();
    if (name.rfind("radiant:", 0) == 0 && attr.type() == OIIO::TypeDesc::STRING) {
      image.metadata[name.substr(8)] = attr.get_string();
    }
  }
  in->close();
  return image;
}

}  // namespace radiant
