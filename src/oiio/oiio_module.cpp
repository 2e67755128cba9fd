// radiant_oiio: every image format but EXR, through OpenImageIO, behind the
// plain table of oiio_module.h. Built as a MODULE library and loaded by
// src/io/oiio_loader.cpp only when a non-EXR file is read or written; the
// radiant executable itself does not link OpenImageIO.
#include "oiio/oiio_module.h"

#include <OpenImageIO/imageio.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

void set_error(char* error, size_t size, const std::string& message) {
  if (size > 0) std::snprintf(error, size, "%s", message.c_str());
}

// " (the OS's reason)" for a failure that set errno, else nothing:
// OpenImageIO's messages do not say why the OS refused.
std::string os_error_suffix(int err) { return err != 0 ? std::string(" (") + std::strerror(err) + ")" : ""; }

int can_write(const char* path) {
  if (OIIO::ImageOutput::create(path)) return 1;
  OIIO::geterror();  // clear the message OpenImageIO keeps
  return 0;
}

int write_file(const char* format_path, const char* file, int width, int height, int nchannels, const char* const* names,
          const float* pixels, int srgb_uint8, const char* const* keys, const char* const* values, int nmeta,
          char* error, size_t error_size) {
  OIIO::ImageSpec spec(width, height, nchannels, srgb_uint8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  spec.channelnames.assign(names, names + nchannels);
  spec.alpha_channel = -1;
  for (int i = 0; i < nmeta; ++i) spec.attribute(keys[i], values[i]);
  if (srgb_uint8) spec.attribute("oiio:ColorSpace", "sRGB");
  auto out = OIIO::ImageOutput::create(format_path);
  if (!out) {
    set_error(error, error_size, std::string("cannot write this format: ") + OIIO::geterror());
    return 0;
  }
  errno = 0;
  if (!out->open(file, spec)) {
    set_error(error, error_size, "cannot open for writing: " + out->geterror() + os_error_suffix(errno));
    return 0;
  }
  const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, pixels);
  const int write_errno = errno;
  const bool closed = out->close();
  const int err = write_errno != 0 ? write_errno : errno;
  if (!ok || !closed) {
    set_error(error, error_size, "writing failed: " + out->geterror() + os_error_suffix(err));
    return 0;
  }
  return 1;
}

// An open input and the strings handed out about it.
struct Reader {
  std::unique_ptr<OIIO::ImageInput> in;
  std::vector<std::string> keys, values;
};

void* open_file(const char* path, RadiantOiioInfo* info, char* error, size_t error_size) {
  auto reader = std::make_unique<Reader>();
  reader->in = OIIO::ImageInput::open(path);
  if (!reader->in) {
    set_error(error, error_size, "cannot read the image: " + OIIO::geterror());
    return nullptr;
  }
  const OIIO::ImageSpec& spec = reader->in->spec();
  *info = {spec.width, spec.height, spec.depth, spec.nchannels};
  for (const auto& attr : spec.extra_attribs) {
    if (attr.type() != OIIO::TypeDesc::STRING) continue;
    reader->keys.push_back(attr.name().string());
    reader->values.push_back(attr.get_string());
  }
  return reader.release();
}

const char* channel_name(void* handle, int c) {
  const OIIO::ImageSpec& spec = static_cast<Reader*>(handle)->in->spec();
  return c < int(spec.channelnames.size()) ? spec.channelnames[c].c_str() : "";
}

int string_attribute_count(void* handle) { return int(static_cast<Reader*>(handle)->keys.size()); }

void string_attribute(void* handle, int i, const char** key, const char** value) {
  const Reader& r = *static_cast<Reader*>(handle);
  *key = r.keys[i].c_str();
  *value = r.values[i].c_str();
}

int read_pixels(void* handle, float* pixels, char* error, size_t error_size) {
  OIIO::ImageInput& in = *static_cast<Reader*>(handle)->in;
  if (in.read_image(0, 0, 0, in.spec().nchannels, OIIO::TypeDesc::FLOAT, pixels)) return 1;
  set_error(error, error_size, "cannot read the image: " + in.geterror());
  return 0;
}

void close_file(void* handle) {
  auto* reader = static_cast<Reader*>(handle);
  reader->in->close();
  delete reader;
}

constexpr RadiantOiioApi kApi = {kRadiantOiioAbiVersion, can_write,   write_file,
                                 open_file,              channel_name, string_attribute_count,
                                 string_attribute,       read_pixels,  close_file};

}  // namespace

extern "C" __attribute__((visibility("default"))) const RadiantOiioApi* radiant_oiio_api() { return &kApi; }
