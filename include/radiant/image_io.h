// Reading and writing images: EXR through OpenEXR, every other format
// through OpenImageIO, in a module loaded only when such a file is first
// read or written (docs/image_formats.md).
#pragma once

#include <radiant/film.h>

#include <string>
#include <vector>

namespace radiant {

// Writes `image` to `path`; the extension chooses the format. .exr: every
// channel as 32-bit float with the metadata as string attributes. .png (or
// other 8-bit formats): the RGB channels, scaled by 2^exposure, sRGB-encoded.
// Written to a temporary file first and renamed, so no file is ever left
// half-written. Throws RenderError.
void write_image(const Image& image, const std::string& path, float exposure = 0.0f);

// Writes the same image to several files (the EXR and its PNG preview): all
// of them to temporary files first, then renamed together, so a failure
// leaves none of them behind. Throws RenderError.
void write_images(const Image& image, const std::vector<std::string>& paths, float exposure = 0.0f);

// Whether write_image() keeps an Image's exact unsigned channels (a
// checkpoint's state) in a file at `path`: EXR only.
bool keeps_uint_channels(const std::string& path);

// Checks, before rendering, that `path` can be written: its extension is
// .exr or one OpenImageIO knows (which loads the module), and its directory
// exists. Throws InputError "flag: path: why".
void check_output_path(const std::string& path, const std::string& flag);

// Reads an EXR (by its content) or any image OpenImageIO can read: float
// channels as float, an EXR's unsigned channels exactly, the header's
// "radiant:*" string attributes as metadata. Throws InputError naming the
// file (also when the OpenImageIO module a non-EXR file needs is missing).
Image read_image(const std::string& path);

// Linear to sRGB-encoded value in [0, 1].
float linear_to_srgb(float linear);

}  // namespace radiant
