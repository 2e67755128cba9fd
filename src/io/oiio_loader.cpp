#include "io/oiio_loader.h"

#include <radiant/error.h>

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace radiant {

namespace {

// The outcome of loading the module: its table, or why there is none.
struct LoadedModule {
  const RadiantOiioApi* api = nullptr;
  std::string error;
};

// Where to look for the module, in order.
std::vector<std::string> module_candidates() {
  const char* forced = std::getenv("RADIANT_OIIO_MODULE");
  if (forced && *forced) return {forced};
  std::vector<std::string> paths;
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) paths.push_back((self.parent_path() / "radiant_oiio.so").string());
#ifdef RADIANT_OIIO_MODULE_PATH
  paths.push_back(RADIANT_OIIO_MODULE_PATH);
#endif
  return paths;
}

LoadedModule load_module() {
  LoadedModule loaded;
  const std::vector<std::string> paths = module_candidates();
  for (const std::string& path : paths) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;
    // The handle is never closed: the module stays for the process's life.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* message = dlerror();
      loaded.error = message ? message : path + ": dlopen failed";
      return loaded;
    }
    using Entry = const RadiantOiioApi* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "radiant_oiio_api"));
    const RadiantOiioApi* api = entry ? entry() : nullptr;
    if (!api || api->abi_version != kRadiantOiioAbiVersion) {
      loaded.error = path + " is not radiant_oiio version " + std::to_string(kRadiantOiioAbiVersion);
      return loaded;
    }
    loaded.api = api;
    return loaded;
  }
  loaded.error = "radiant_oiio.so not found (looked for ";
  for (size_t i = 0; i < paths.size(); ++i) loaded.error += (i ? ", " : "") + paths[i];
  loaded.error += "; RADIANT_OIIO_MODULE names it)";
  return loaded;
}

// The one piece of process state image I/O keeps: the module is loaded on
// first use and stays (a function-local static, initialised once, thread-safe).
const LoadedModule& loaded_module() {
  static const LoadedModule loaded = load_module();
  return loaded;
}

std::string why(const std::string& file) {
  return file + ": this format needs OpenImageIO, and its module cannot be loaded: " + loaded_module().error;
}

}  // namespace

const RadiantOiioApi& oiio_module_for_input(const std::string& file) {
  if (!loaded_module().api) throw InputError(why(file));
  return *loaded_module().api;
}

const RadiantOiioApi& oiio_module_for_output(const std::string& file) {
  if (!loaded_module().api) throw RenderError(why(file));
  return *loaded_module().api;
}

}  // namespace radiant
