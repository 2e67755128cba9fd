// radiant's command-line arguments, read flag by flag, with the flag named
// in every error (docs/command_line.md).
#pragma once

#include <radiant/error.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace radiant {

// Reads the value after a flag.
class Args {
 public:
  Args(int argc, char** argv) : m_args(argv + 1, argv + argc) {}
  bool done() const { return m_pos >= m_args.size(); }
  std::string next() { return m_args[m_pos++]; }
  std::string value(const std::string& flag) {
    if (done()) throw InputError(flag + ": missing value");
    return next();
  }
  int integer(const std::string& flag, int lo, int hi) {
    const std::string v = value(flag);
    try {
      size_t used = 0;
      const long long n = std::stoll(v, &used);
      if (used != v.size() || n < lo || n > hi) throw std::out_of_range(v);
      return static_cast<int>(n);
    } catch (const std::exception&) {
      throw InputError(flag + ": expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                       "], got '" + v + "'");
    }
  }
  // The value after `flag` parsed by `parse` (parse_estimator, ...), with
  // the flag named in the error.
  template <typename Parse>
  auto named(const std::string& flag, Parse parse) {
    const std::string v = value(flag);
    try {
      return parse(v);
    } catch (const InputError& e) {
      throw InputError(flag + ": " + e.what());
    }
  }
  float number(const std::string& flag) {
    const std::string v = value(flag);
    try {
      size_t used = 0;
      const float x = std::stof(v, &used);
      if (used != v.size() || !std::isfinite(x)) throw std::out_of_range(v);
      return x;
    } catch (const std::exception&) {
      throw InputError(flag + ": expected a number, got '" + v + "'");
    }
  }

 private:
  std::vector<std::string> m_args;
  size_t m_pos = 0;
};

}  // namespace radiant
