// The table of functions of radiant_oiio, the module that reads and writes
// every image format but EXR through OpenImageIO (docs/image_formats.md).
// radiant loads it with dlopen() on the first non-EXR file, so a run that
// only touches EXR never loads OpenImageIO and its ~250 shared libraries.
// Plain C types only: the module and radiant agree on this header and
// nothing else.
#pragma once

#include <cstddef>

extern "C" {

// Bumped whenever the table below changes; radiant refuses another version.
constexpr int kRadiantOiioAbiVersion = 1;

// What the module reports about an image it opened for reading.
struct RadiantOiioInfo {
  int width, height, depth, nchannels;
};

// Every function that can fail returns 0 on failure and writes a message
// of at most `error_size` bytes (NUL-terminated) into `error`.
struct RadiantOiioApi {
  int abi_version;  // kRadiantOiioAbiVersion
  // 1 when OpenImageIO can write a file named `path` (its extension).
  int (*can_write)(const char* path);
  // Writes `width` x `height` pixels of `nchannels` interleaved floats,
  // top row first, in the format of `format_path` into the file `file`
  // (a temporary next to it). `srgb_uint8`: stored as 8 bits and tagged sRGB
  // (the values are already encoded); else stored as float. `names`: the
  // channels'. `keys`/`values`: `nmeta` string attributes for the header.
  int (*write)(const char* format_path, const char* file, int width, int height, int nchannels,
               const char* const* names, const float* pixels, int srgb_uint8, const char* const* keys,
               const char* const* values, int nmeta, char* error, size_t error_size);
  // Opens `path` for reading: an opaque handle, or null with `error` set.
  void* (*open)(const char* path, RadiantOiioInfo* info, char* error, size_t error_size);
  // The name of channel `c` (empty when the file names none).
  const char* (*channel_name)(void* handle, int c);
  // The number of string attributes in the header, and the i-th one.
  int (*string_attribute_count)(void* handle);
  void (*string_attribute)(void* handle, int i, const char** key, const char** value);
  // Reads every channel as float, interleaved, into `pixels`
  // (width * height * nchannels floats).
  int (*read)(void* handle, float* pixels, char* error, size_t error_size);
  // Closes the file and frees the handle.
  void (*close)(void* handle);
};

// The one symbol the module exports.
const RadiantOiioApi* radiant_oiio_api();
}
