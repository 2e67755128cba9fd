// The two kinds of failure radiant reports. main() turns InputError into exit
// status 2 and RenderError into exit status 1, each as one line on stderr.
#pragma once

#include <stdexcept>
#include <string>

namespace radiant {

// Bad input: a scene, mesh or image that cannot be used, or a bad flag. The
// message names the file and the field ("scene.json: lights[2].radius: ...").
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure while rendering or writing output.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace radiant
