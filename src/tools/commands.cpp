#include "tools/commands.h"

#include <map>

namespace radiant {

CommandFn find_command(const std::string& name) {
  static const std::map<std::string, CommandFn> table = {};
  const auto it = table.find(name);
  return it == table.end() ? nullptr : it->second;
}

}  // namespace radiant
