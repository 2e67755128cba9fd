#include "tools/cli.h"

#include <algorithm>
#include <cstdio>
#include <memory>

namespace radiant {

namespace {

// CLI11's help with radiant's usage lines and "TYPE (default: X)" after
// each flag.
class HelpFormatter : public CLI::Formatter {
 public:
  explicit HelpFormatter(std::string usage) : m_usage(std::move(usage)) {}
  std::string make_usage(const CLI::App*, std::string) const override { return m_usage + "\n"; }
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::string out;
    if (opt->get_type_size() != 0 && !opt->get_type_name().empty()) out += " " + opt->get_type_name();
    if (!opt->get_default_str().empty()) out += " (default: " + opt->get_default_str() + ")";
    return out;
  }

 private:
  std::string m_usage;
};

// The name a user reads in the docs: the short one where there is one
// ("-o", not "--output").
std::string shown_name(const CLI::Option& opt) {
  return opt.get_snames().empty() ? opt.get_name() : "-" + opt.get_snames().front();
}

CLI::Validator integer_check(int lo, int hi) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& v) -> std::string {
        return CommandLine::to_integer(v, lo, hi) ? "" : "expected an integer in " + range + ", got '" + v + "'";
      },
      "");
}

}  // namespace

CommandLine::CommandLine(const std::string& command, std::string prefix, const std::string& usage)
    : m_app("", "radiant " + command), m_command(command), m_prefix(std::move(prefix)) {
  m_app.formatter(std::make_shared<HelpFormatter>(usage));
  m_app.get_formatter()->column_width(34);
  m_app.set_help_flag("-h,--help", "Prints this help on stdout and exits with status 0.");
  // As the hand-written parsers did: a repeated flag takes its last value.
  m_app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  // Unknown flags and extra arguments get radiant's message (parse()).
  m_app.allow_extras();
}

std::optional<int> CommandLine::to_integer(const std::string& v, int lo, int hi) {
  try {
    size_t used = 0;
    const long long n = std::stoll(v, &used);
    if (used == v.size() && n >= lo && n <= hi) return int(n);
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::string CommandLine::without_flag(const std::string& message, const std::string& flag) {
  const std::string head = flag + ": ";
  return message.rfind(head, 0) == 0 ? message.substr(head.size()) : message;
}

CLI::Option* CommandLine::integer(const std::string& names, int& target, int lo, int hi, const std::string& what) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const CLI::Validator check = integer_check(lo, hi);
  return m_app
      .add_option_function<std::string>(
          names, [&target, lo, hi](const std::string& v) { target = *to_integer(v, lo, hi); }, what)
      ->type_name("INT in " + range)
      ->check(check);
}

CLI::Option* CommandLine::integer_pair(const std::string& names, std::optional<std::pair<int, int>>& target, int lo,
                                       int hi, const std::string& what) {
  const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  const CLI::Validator check = integer_check(lo, hi);
  const std::string flag = names.substr(names.rfind(',') + 1);
  return m_app
      .add_option_function<std::vector<std::string>>(
          names,
          [&target, lo, hi, flag](const std::vector<std::string>& v) {
            // CLI11 passes on one value when the arguments run out.
            if (v.size() != 2) throw InputError(flag + ": missing value (expected W H)");
            target = std::make_pair(*to_integer(v[0], lo, hi), *to_integer(v[1], lo, hi));
          },
          what)
      ->expected(2)
      ->type_name("W H, each INT in " + range)
      ->check(check);
}

CLI::Option* CommandLine::text(const std::string& names, std::string& target, const std::string& type,
                               const std::string& what) {
  return m_app.add_option(names, target, what)->type_name(type);
}

CLI::Option* CommandLine::flag(const std::string& names, bool& target, const std::string& what) {
  return m_app.add_flag(names, target, what);
}

void CommandLine::positionals(std::vector<std::string>& target, const std::string& name, int max) {
  m_positionals = &target;
  m_max_positionals = size_t(max);
  m_app.add_option(name, target)->type_name("")->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::string CommandLine::error_line(const CLI::ParseError& e) const {
  const std::string message = e.what();
  const size_t colon = message.find(':');
  const CLI::Option* opt = colon == std::string::npos ? nullptr : m_app.get_option_no_throw(message.substr(0, colon));
  if (!opt) return message;
  const std::string name = shown_name(*opt);
  // CLI11 says "--output: 1 required TEXT missing".
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e)) return name + ": missing value";
  return name + message.substr(colon);
}

bool CommandLine::parse(const std::vector<std::string>& args) {
  try {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 reads from the back
    m_app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", m_app.help().c_str());
    return false;
  } catch (const CLI::ParseError& e) {
    fail(error_line(e));
  } catch (const InputError& e) {
    fail(e.what());  // from a flag's own callback, which names the flag
  }
  std::vector<std::string> rest = m_app.remaining();
  if (m_positionals && m_positionals->size() > m_max_positionals)
    rest.insert(rest.begin(), (*m_positionals)[m_max_positionals]);
  if (!rest.empty()) {
    const std::string& a = rest.front();
    if (a.size() > 1 && a[0] == '-')
      fail("unknown option '" + a + "' (see radiant " + m_command + " --help)");
    fail("unexpected argument '" + a + "'");
  }
  return true;
}

}  // namespace radiant
