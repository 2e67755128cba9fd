#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/memory_budget.h>

#include "io/exr_io.h"
#include "io/oiio_loader.h"
#include "io/output_file.h"

#include <cmath>
#include <filesystem>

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

// Writes `image` in the format of `path` (its extension) into the file `tmp`:
// EXR through OpenEXR, every other format through the OpenImageIO module.
void write_to(const Image& image, const std::string& path, const std::filesystem::path& tmp, float exposure) {
  const std::string ext = lower_extension(path);
  if (ext == ".exr") return write_exr(image, tmp.string(), path);
  const bool is_float = ext == ".hdr" || ext == ".tif" || ext == ".tiff" || ext == ".pfm";
  const RadiantOiioApi& oiio = oiio_module_for_output(path);

  const size_t pixels = size_t(image.width) * image.height;
  std::vector<std::string> names, keys, values;
  std::vector<float> interleaved;
  if (is_float) {
    // Linear float, every float channel (these formats cannot hold the
    // unsigned ones), the metadata as "radiant:<key>" strings.
    names = image.channels;
    const size_t nc = names.size();
    interleaved.resize(pixels * nc);
    for (size_t c = 0; c < nc; ++c)
      for (size_t i = 0; i < pixels; ++i) interleaved[i * nc + c] = image.planes[c][i];
    for (const auto& [k, v] : image.metadata) {
      keys.push_back("radiant:" + k);
      values.push_back(v);
    }
    keys.push_back("compression");
    values.push_back("zip");
  } else {
    // An 8-bit preview: RGB scaled by 2^exposure, sRGB-encoded.
    names = {"R", "G", "B"};
    const float scale = std::exp2(exposure);
    interleaved.resize(pixels * 3);
    const int ch[3] = {image.channel("R"), image.channel("G"), image.channel("B")};
    for (int c = 0; c < 3; ++c)
      for (size_t i = 0; i < pixels; ++i)
        interleaved[i * 3 + c] = ch[c] >= 0 ? linear_to_srgb(scale * image.planes[ch[c]][i]) : 0.0f;
  }
  std::vector<const char*> name_ptrs, key_ptrs, value_ptrs;
  for (const std::string& n : names) name_ptrs.push_back(n.c_str());
  for (size_t i = 0; i < keys.size(); ++i) {
    key_ptrs.push_back(keys[i].c_str());
    value_ptrs.push_back(values[i].c_str());
  }
  char error[1024] = "";
  if (!oiio.write(path.c_str(), tmp.c_str(), image.width, image.height, int(names.size()), name_ptrs.data(),
                  interleaved.data(), is_float ? 0 : 1, key_ptrs.data(), value_ptrs.data(), int(keys.size()), error,
                  sizeof error))
    throw RenderError(path + ": " + error);
}

// Reads a non-EXR image through the OpenImageIO module: every channel as
// float, the header's "radiant:*" strings as metadata.
Image read_with_module(const std::string& path) {
  const RadiantOiioApi& oiio = oiio_module_for_input(path);
  char error[1024] = "";
  RadiantOiioInfo spec{};
  void* in = oiio.open(path.c_str(), &spec, error, sizeof error);
  if (!in) throw InputError(path + ": " + error);
  struct Closer {
    const RadiantOiioApi& oiio;
    void* in;
    ~Closer() { oiio.close(in); }
  } closer{oiio, in};
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
    throw InputError(path + ": empty image (" + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", " +
                     std::to_string(spec.nchannels) + " channels)");
  }
  if (spec.depth > 1) throw InputError(path + ": a volume image (depth " + std::to_string(spec.depth) + "), not a 2D one");
  // A header may claim more pixels than the file holds or the machine can keep.
  check_image_allocation(uint64_t(spec.width), uint64_t(spec.height), uint64_t(spec.nchannels), path);
  const size_t nc = spec.nchannels, count = size_t(spec.width) * spec.height;
  std::vector<float> pixels(count * nc);
  if (!oiio.read(in, pixels.data(), error, sizeof error)) throw InputError(path + ": " + error);
  std::vector<std::string> names;
  for (size_t c = 0; c < nc; ++c) {
    std::string name = oiio.channel_name(in, int(c));
    if (name.empty()) name = std::string("C").append(std::to_string(c));
    names.push_back(std::move(name));
  }
  // Single-channel and grey images read as grey.
  if (nc == 1 || (nc == 2 && names[1] == "A")) names[0] = "Y";
  Image image(spec.width, spec.height, names);
  for (size_t c = 0; c < nc; ++c)
    for (size_t i = 0; i < count; ++i) image.planes[c][i] = pixels[i * nc + c];
  for (int i = 0; i < oiio.string_attribute_count(in); ++i) {
    const char* key = nullptr;
    const char* value = nullptr;
    oiio.string_attribute(in, i, &key, &value);
    const std::string name = key;
    if (name.rfind("radiant:", 0) == 0) image.metadata[name.substr(8)] = value;
  }
  return image;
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
  if (lower_extension(path) == ".exr") return;
  if (!oiio_module_for_input(flag + ": " + path).can_write(path.c_str()))
    throw InputError(where + "unknown image format " + lower_extension(path));
}

Image read_image(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not an image");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": file not found");
  // The file's content chooses the reader, as OpenImageIO chose its plugin.
  Image image = is_exr_file(path) ? read_exr(path) : read_with_module(path);
  if (image.channel("R") < 0 && image.channel("Y") >= 0) {
    const int y = image.channel("Y");
    for (const char* n : {"R", "G", "B"}) {
      image.channels.push_back(n);
      image.planes.push_back(image.planes[y]);
    }
  }
  return image;
}

}  // namespace radiant
