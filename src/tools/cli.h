// One sub-command's command line, read with CLI11 (render, compare, converge,
// lobe): `--help` lists every flag with its valid values and default, and
// every mistake is an InputError naming the flag (exit status 2, one line;
// docs/command_line.md, docs/bad_input.md).
#pragma once

#include <radiant/error.h>

#include <CLI/CLI.hpp>

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace radiant {

class CommandLine {
 public:
  // `command` names the sub-command in --help; `prefix` starts every error
  // ("compare: ", or "" for render); `usage` is the help's first lines.
  CommandLine(const std::string& command, std::string prefix, const std::string& usage);

  // An integer in [lo, hi].
  CLI::Option* integer(const std::string& names, int& target, int lo, int hi, const std::string& what);
  // A finite number, read in the precision of `Parsed` (float or double);
  // `extra` returns an error message for a value out of range, or "".
  template <typename Parsed, typename T>
  CLI::Option* number(const std::string& names, T& target, const std::string& what,
                      std::function<std::string(double)> extra = {});
  // A value turned into `T` by `parse` (parse_estimator, parse_aov_list,
  // ...), whose InputError is the flag's error.
  template <typename T, typename Parse>
  CLI::Option* parsed(const std::string& names, T& target, Parse parse, const std::string& valid,
                      const std::string& what);
  CLI::Option* text(const std::string& names, std::string& target, const std::string& type, const std::string& what);
  CLI::Option* flag(const std::string& names, bool& target, const std::string& what);
  // Two integers in [lo, hi] ("--resolution W H").
  CLI::Option* integer_pair(const std::string& names, std::optional<std::pair<int, int>>& target, int lo, int hi,
                            const std::string& what);
  // Up to `max` positional arguments, in order.
  void positionals(std::vector<std::string>& target, const std::string& name, int max);
  void footer(const std::string& text) { m_app.footer(text); }

  // Reads `args`; false when --help printed the help (exit status 0).
  // Throws InputError for an unknown flag, a bad or missing value.
  bool parse(const std::vector<std::string>& args);
  // Whether the flag was given.
  bool given(const std::string& name) const { return m_app.count(name) > 0; }
  [[noreturn]] void fail(const std::string& message) const { throw InputError(m_prefix + message); }
  std::string help() const { return m_app.help(); }

  // "abc" is the message; "--flag: abc" loses a leading "--flag: ".
  static std::string without_flag(const std::string& message, const std::string& flag);
  // Parses an integer in [lo, hi] or a finite number: nullopt when `v` is not one.
  static std::optional<int> to_integer(const std::string& v, int lo, int hi);
  template <typename Parsed>
  static std::optional<Parsed> to_number(const std::string& v);

 private:
  std::string error_line(const CLI::ParseError& e) const;

  CLI::App m_app;
  std::string m_command, m_prefix;
  std::vector<std::string>* m_positionals = nullptr;
  size_t m_max_positionals = 0;
};

template <typename Parsed>
std::optional<Parsed> CommandLine::to_number(const std::string& v) {
  try {
    size_t used = 0;
    const Parsed x = sizeof(Parsed) == sizeof(float) ? Parsed(std::stof(v, &used)) : Parsed(std::stod(v, &used));
    if (used == v.size() && std::isfinite(x)) return x;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

template <typename Parsed, typename T>
CLI::Option* CommandLine::number(const std::string& names, T& target, const std::string& what,
                                 std::function<std::string(double)> extra) {
  CLI::Validator check(
      [extra](std::string& v) -> std::string {
        const std::optional<Parsed> x = to_number<Parsed>(v);
        if (!x) return "expected a number, got '" + v + "'";
        return extra ? extra(double(*x)) : std::string();
      },
      "");
  return m_app
      .add_option_function<std::string>(
          names, [&target](const std::string& v) { target = T(*to_number<Parsed>(v)); }, what)
      ->type_name("NUMBER")
      ->check(check);
}

template <typename T, typename Parse>
CLI::Option* CommandLine::parsed(const std::string& names, T& target, Parse parse, const std::string& valid,
                                 const std::string& what) {
  CLI::Option* opt = m_app.add_option_function<std::string>(
      names, [&target, parse](const std::string& v) { target = parse(v); }, what);
  const std::string flag = opt->get_name();
  CLI::Validator check(
      [parse, flag](std::string& v) -> std::string {
        try {
          parse(v);
          return "";
        } catch (const InputError& e) {
          return without_flag(e.what(), flag);
        }
      },
      "");
  return opt->type_name(valid)->check(check);
}

}  // namespace radiant
