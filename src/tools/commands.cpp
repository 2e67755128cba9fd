#include "tools/commands.h"

#include <map>

namespace radiant {

// One file per command under src/tools/.
int run_compare(const std::vector<std::string>& args);
int run_converge(const std::vector<std::string>& args);
int run_lobe(const std::vector<std::string>& args);
int run_merge(const std::vector<std::string>& args);

namespace {
const std::map<std::string, CommandFn>& command_table() {
  static const std::map<std::string, CommandFn> table = {
      {"compare", &run_compare},
      {"converge", &run_converge},
      {"lobe", &run_lobe},
      {"merge", &run_merge},
  };
  return table;
}
}  // namespace

std::vector<std::string> command_names() {
  std::vector<std::string> names = {"render"};
  for (const auto& entry : command_table()) names.push_back(entry.first);
  return names;
}

CommandFn find_command(const std::string& name) {
  const auto& table = command_table();
  const auto it = table.find(name);
  return it == table.end() ? nullptr : it->second;
}

}  // namespace radiant
