// The names of the AOVs a Film can hold (radiant/film.h).
#include <radiant/error.h>
#include <radiant/film.h>

#include <algorithm>
#include <sstream>

namespace radiant {

std::vector<std::string> parse_aov_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item != "albedo" && item != "normal" && item != "depth" && item != "stderr") {
      throw InputError("--aov: unknown AOV '" + item + "' (expected albedo, normal, depth, stderr)");
    }
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
  }
  return out;
}

}  // namespace radiant
