#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/memory_budget.h>

#include "io/output_file.h"

#include <OpenImageIO/imageio.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstring>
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

bool keeps_uint_channels(const std::string& path) { return lower_extension(path) == ".exr"; }

namespace {

// " (the OS's reason)" for a failure that set errno, else nothing.
std::string os_error_suffix(int err) { return err != 0 ? std::string(" (") + std::strerror(err) + ")" : ""; }

// Writes `image` in the format of `path` (its extension) into the file `tmp`.
void write_to(const Image& image, const std::string& path, const std::filesystem::path& tmp, float exposure) {
  const std::string ext = lower_extension(path);
  const bool is_float = ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff" || ext == ".pfm";

  std::vector<float> interleaved;
  std::vector<uint32_t> native;  // per-channel formats: each pixel's floats' bits, then its unsigned values
  OIIO::ImageSpec spec;
  const size_t pixels = size_t(image.width) * image.height;
  if (is_float) {
    // Linear float, every channel, the metadata as "radiant:<key>" strings.
    // An EXR also keeps the exact unsigned channels (a checkpoint's state)
    // as 32-bit UINT; the other float formats cannot hold them.
    const size_t nf = image.channels.size();
    const size_t nu = keeps_uint_channels(path) ? image.uint_channels.size() : 0;
    const size_t nc = nf + nu;
    spec = OIIO::ImageSpec(image.width, image.height, static_cast<int>(nc), OIIO::TypeDesc::FLOAT);
    spec.channelnames = image.channels;
    spec.alpha_channel = -1;
    if (nu > 0) {
      spec.channelformats.assign(nf, OIIO::TypeDesc::FLOAT);
      spec.channelformats.resize(nc, OIIO::TypeDesc::UINT32);
      spec.channelnames.insert(spec.channelnames.end(), image.uint_channels.begin(), image.uint_channels.end());
      native.resize(pixels * nc);
    }
    interleaved.resize(nu > 0 ? 0 : pixels * nc);
    for (size_t c = 0; c < nf; ++c)
      for (size_t i = 0; i < pixels; ++i) {
        if (nu > 0)
          native[i * nc + c] = std::bit_cast<uint32_t>(image.planes[c][i]);
        else
          interleaved[i * nc + c] = image.planes[c][i];
      }
    for (size_t c = 0; c < nu; ++c)
      for (size_t i = 0; i < pixels; ++i) native[i * nc + nf + c] = image.uint_planes[c][i];
    for (const auto& [k, v] : image.metadata) spec.attribute("radiant:" + k, v);
    spec.attribute("compression", "zip");
  } else {
    // An 8-bit preview: RGB scaled by 2^exposure, sRGB-encoded.
    spec = OIIO::ImageSpec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    const float scale = std::exp2(exposure);
    interleaved.resize(pixels * 3);
    const int ch[3] = {image.channel("R"), image.channel("G"), image.channel("B")};
    for (int c = 0; c < 3; ++c)
      for (size_t i = 0; i < pixels; ++i)
        interleaved[i * 3 + c] = ch[c] >= 0 ? linear_to_srgb(scale * image.planes[ch[c]][i]) : 0.0f;
    spec.attribute("oiio:ColorSpace", "sRGB");
  }

  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw RenderError(path + ": cannot write this format: " + OIIO::geterror());
  // OpenImageIO's messages do not say why the OS refused: errno does.
  errno = 0;
  if (!out->open(tmp.string(), spec))
    throw RenderError(path + ": cannot open for writing: " + out->geterror() + os_error_suffix(errno));
  const bool ok = native.empty() ? out->write_image(OIIO::TypeDesc::FLOAT, interleaved.data())
                                 : out->write_image(OIIO::TypeDesc::UNKNOWN, native.data());
  const int write_errno = errno;
  const bool closed = out->close();
  const int err = write_errno != 0 ? write_errno : errno;
  if (!ok || !closed) throw RenderError(path + ": writing failed: " + out->geterror() + os_error_suffix(err));
}

}  // namespace

void write_images(const Image& image, const std::vector<std::string>& paths, float exposure) {
  std::vector<OutputFile> outputs;
  std::vector<std::filesystem::path> temporaries;
  const auto remove_temporaries = [&temporaries] {
    std::error_code ec;
    for (const auto& t : temporaries) std::filesystem::remove(t, ec);
  };
  try {
    for (const std::string& path : paths) {
      try {
        outputs.push_back(resolve_output(path, "output"));
      } catch (const InputError& e) {
        throw RenderError(e.what());  // it could be written when the render started
      }
      temporaries.push_back(temporary_for(outputs.back()));
      write_to(image, path, temporaries.back(), exposure);
    }
  } catch (...) {
    remove_temporaries();
    throw;
  }
  // Move them into place only once every file is complete: devices and
  // FIFOs first, as those writes are the ones that can still fail.
  for (const bool streams : {true, false}) {
    for (size_t i = 0; i < paths.size(); ++i) {
      if ((outputs[i].kind == OutputKind::Replace) == streams) continue;
      try {
        commit_output(outputs[i], temporaries[i]);
      } catch (...) {
        std::error_code ec;
        for (size_t j = 0; j < i && !streams; ++j)
          if (outputs[j].kind == OutputKind::Replace) std::filesystem::remove(outputs[j].target, ec);
        remove_temporaries();
        throw;
      }
    }
  }
}

void write_image(const Image& image, const std::string& path, float exposure) {
  write_images(image, {path}, exposure);
}

void check_output_path(const std::string& path, const std::string& flag) {
  const std::string where = flag + ": " + path + ": ";
  if (path.empty()) throw InputError(flag + ": empty file name");
  const std::filesystem::path p(path);
  if (lower_extension(path).empty()) throw InputError(where + "no extension to choose the format by (.exr, .png)");
  resolve_output(path, flag);
  if (!OIIO::ImageOutput::create(path)) {
    OIIO::geterror();  // clear the message OIIO keeps
    throw InputError(where + "unknown image format " + lower_extension(path));
  }
}

Image read_image(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not an image");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": file not found");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read the image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    throw InputError(path + ": empty image (" + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", " +
                     std::to_string(spec.nchannels) + " channels)");
  }
  if (spec.depth > 1) throw InputError(path + ": a volume image (depth " + std::to_string(spec.depth) + "), not a 2D one");
  // A header may claim more pixels than the file holds or the machine can
  // keep: the floats read here, and again the planes of the Image.
  // Each factor is below 2^31, so the product of the first two fits; the
  // rest saturates.
  uint64_t bytes = uint64_t(spec.width) * uint64_t(spec.height);
  for (const uint64_t factor : {uint64_t(spec.nchannels), uint64_t(2 * sizeof(float))}) {
    if (__builtin_mul_overflow(bytes, factor, &bytes)) bytes = ~uint64_t(0);
  }
  check_allocation(bytes,
                   std::to_string(spec.width) + "x" + std::to_string(spec.height) + " pixels of " +
                       std::to_string(spec.nchannels) + " channels",
                   path);
  const size_t nc = spec.nchannels;
  std::vector<float> pixels(size_t(spec.width) * spec.height * nc);
  // A checkpoint's channels are all 32-bit (float and exact unsigned): one
  // read of the native data serves both, where a read per unsigned channel
  // would decompress the whole file again for each (a 1080p shard: 20 times).
  bool native = spec.channelformats.size() == nc;
  for (size_t c = 0; native && c < nc; ++c)
    native = spec.channelformats[c] == OIIO::TypeDesc::FLOAT || spec.channelformats[c] == OIIO::TypeDesc::UINT32;
  // The unsigned channels' bits sit in `pixels` until they are moved out below.
  if (native) {
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UNKNOWN, pixels.data()))
      throw InputError(path + ": cannot read the image: " + in->geterror());
  } else if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw InputError(path + ": cannot read the image: " + in->geterror());
  }
  std::vector<std::string> names;
  for (size_t c = 0; c < nc; ++c) names.push_back(c < spec.channelnames.size() ? spec.channelnames[c] : "C" + std::to_string(c));
  // Single-channel and grey images read as grey RGB.
  if (nc == 1 || (nc == 2 && names[1] == "A")) names[0] = "Y";
  Image image(spec.width, spec.height, names);
  for (size_t c = 0; c < nc; ++c)
    for (size_t i = 0; i < size_t(spec.width) * spec.height; ++i) image.planes[c][i] = pixels[i * nc + c];
  // Exact unsigned channels (a checkpoint's state) are read as they are and
  // kept apart from the float planes.
  for (size_t c = nc; c-- > 0;) {
    if (c >= spec.channelformats.size() || spec.channelformats[c].basetype != OIIO::TypeDesc::UINT32) continue;
    std::vector<uint32_t> exact(size_t(spec.width) * spec.height);
    if (native)
      for (size_t i = 0; i < exact.size(); ++i) exact[i] = std::bit_cast<uint32_t>(pixels[i * nc + c]);
    else if (!in->read_image(0, 0, int(c), int(c) + 1, OIIO::TypeDesc::UINT32, exact.data()))
      throw InputError(path + ": cannot read channel " + names[c] + ": " + in->geterror());
    image.uint_channels.insert(image.uint_channels.begin(), names[c]);
    image.uint_planes.insert(image.uint_planes.begin(), std::move(exact));
    image.channels.erase(image.channels.begin() + long(c));
    image.planes.erase(image.planes.begin() + long(c));
  }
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
