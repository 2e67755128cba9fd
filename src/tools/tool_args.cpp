#include "tools/tool_args.h"

#include <cmath>
#include <sstream>

namespace radiant {

double ToolArgs::parse_number(const std::string& flag, const std::string& v) const {
  try {
    size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  fail(flag + ": expected a number, got '" + v + "'");
}

int ToolArgs::parse_integer(const std::string& flag, const std::string& v, int lo, int hi) const {
  try {
    size_t used = 0;
    const long long n = std::stoll(v, &used);
    if (used == v.size() && n >= lo && n <= hi) return static_cast<int>(n);
  } catch (const std::exception&) {
  }
  fail(flag + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got '" + v + "'");
}

std::vector<std::string> ToolArgs::split_list(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace radiant
