// EXR files through OpenEXR itself (no OpenImageIO): radiant's default
// output, its checkpoints and EXR environment maps. The files are the ones
// OpenImageIO wrote before (docs/image_formats.md): scanlines, ZIP
// compression, FLOAT channels then the exact UINT ones, the metadata as
// "radiant:<key>" string attributes and a capDate.
#pragma once

#include <radiant/film.h>

#include <string>

namespace radiant {

// Whether the file at `path` starts with OpenEXR's magic number.
bool is_exr_file(const std::string& path);

// Writes every float channel and every unsigned channel of `image` into the
// file `file`. Throws RenderError naming `name` (the file the user asked for).
void write_exr(const Image& image, const std::string& file, const std::string& name);

// Reads part 0 of the EXR at `path`: the channels in OpenImageIO's order,
// half and float ones as float, unsigned ones exactly (into uint_planes),
// and the "radiant:*" string attributes as metadata. A single-channel image
// (or one plus "A") has its first channel named "Y". Throws InputError.
Image read_exr(const std::string& path);

}  // namespace radiant
