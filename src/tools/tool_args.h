// Argument reading shared by the sub-commands in src/tools/: values after
// flags, numbers and comma-separated lists, each failing with InputError
// "COMMAND: FLAG: message" (exit status 2).
#pragma once

#include <radiant/error.h>

#include <string>
#include <vector>

namespace radiant {

class ToolArgs {
 public:
  ToolArgs(std::string command, const std::vector<std::string>& args) : m_command(std::move(command)), m_args(args) {}
  bool done() const { return m_pos >= m_args.size(); }
  std::string next() { return m_args[m_pos++]; }
  std::string value(const std::string& flag) {
    if (done()) fail(flag + ": missing value");
    return next();
  }
  double number(const std::string& flag) { return parse_number(flag, value(flag)); }
  int integer(const std::string& flag, int lo, int hi) { return parse_integer(flag, value(flag), lo, hi); }
  [[noreturn]] void fail(const std::string& message) const { throw InputError(m_command + ": " + message); }

  double parse_number(const std::string& flag, const std::string& v) const;
  int parse_integer(const std::string& flag, const std::string& v, int lo, int hi) const;
  // "a,b,c" -> {"a", "b", "c"} (empty items dropped).
  static std::vector<std::string> split_list(const std::string& list);

 private:
  std::string m_command;
  std::vector<std::string> m_args;
  size_t m_pos = 0;
};

}  // namespace radiant
