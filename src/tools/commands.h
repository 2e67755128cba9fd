// Sub-commands beyond `render` (compare, converge, lobe, merge), each in its own
// file under src/tools/, looked up by name. The HTML report is not one: it
// is bench/charts/report.py.
#pragma once

#include <string>
#include <vector>

namespace radiant {

// Runs a sub-command with the arguments after its name; returns the exit
// status. Throws InputError for bad usage.
using CommandFn = int (*)(const std::vector<std::string>& args);

// The sub-command called `name`, or nullptr.
CommandFn find_command(const std::string& name);
// Every sub-command's name, `render` included (for the docs' check).
std::vector<std::string> command_names();

}  // namespace radiant
