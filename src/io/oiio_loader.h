// The OpenImageIO module (src/oiio/, docs/image_formats.md), loaded with
// dlopen() on the first use of a format other than EXR.
#pragma once

#include "oiio/oiio_module.h"

#include <string>

namespace radiant {

// The module's table, loaded once per process; the first call decides.
// Searched, in order: $RADIANT_OIIO_MODULE (when set, the only place
// tried), radiant_oiio.so next to the running executable, then the path
// the build put it at. When it cannot be loaded, throws
// "<file>: <why>": an InputError for a file read (bad input: exit status 2)
// or checked before rendering, a RenderError for one being written.
const RadiantOiioApi& oiio_module_for_input(const std::string& file);
const RadiantOiioApi& oiio_module_for_output(const std::string& file);

}  // namespace radiant
