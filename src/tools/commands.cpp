#include "tools/commands.h"

#include <map>

namespace radiant {

// One file per command under src/tools/.
int run_compare(const std::vector<std::string>& args);
int run_converge(const std::vector<std::string>& args);
int run_lobe(const std::vector<std::string>& args);

CommandFn find_command(const std::string& name) {
  static const std::map<std::string, CommandFn> table = {
      {"compare", &run_compare},
      {"converge", &run_converge},
      {"lobe", &run_lobe},
  };
  const auto it = table.find(name);
  return it == table.end() ? nullptr : it->second;
}

}  // namespace radiant
