// Shared pieces of the libFuzzer harnesses (docs/fuzzing.md): a private
// temporary directory made once per process and removed at exit, and the
// rule for which exceptions count as the expected answer to bad input.
#pragma once

#include <radiant/error.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace radiant::fuzz {

// Inputs larger than this are skipped: the harnesses look for wrong
// behaviour, not for the (linear) cost of reading a long file.
constexpr size_t kMaxInputBytes = 64 * 1024;

// The per-process scratch directory, /tmp/radiant-fuzz-XXXXXX. The path
// lives on the heap and is never freed: the exit handler that removes the
// directory runs after function-local statics are destroyed.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path* const dir = [] {
    std::string templ = (std::filesystem::temp_directory_path() / "radiant-fuzz-XXXXXX").string();
    if (!mkdtemp(templ.data())) {
      std::perror("radiant fuzz: mkdtemp");
      std::abort();
    }
    auto* made = new std::filesystem::path(templ);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratch_dir(), ec);
    });
    return made;
  }();
  return *dir;
}

inline void write_file(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::perror(("radiant fuzz: cannot write " + path.string()).c_str());
    std::abort();
  }
}

// Runs `body`; InputError and nlohmann::json's exceptions are radiant's
// answer to bad input and pass. Any other exception escapes to libFuzzer,
// which reports it (uncaught exception -> abort) as a finding.
template <class Body>
void expect_input_errors_only(Body&& body) {
  // RADIANT_FUZZ_VERBOSE=1 prints the outcome of each input (to check what
  // a seed exercises: `fuzz_scene seed.json`).
  static const bool verbose = std::getenv("RADIANT_FUZZ_VERBOSE") != nullptr;
  try {
    body();
    if (verbose) std::fprintf(stderr, "fuzz: accepted\n");
  } catch (const InputError& e) {
    if (verbose) std::fprintf(stderr, "fuzz: InputError: %s\n", e.what());
  } catch (const nlohmann::json::exception& e) {
    if (verbose) std::fprintf(stderr, "fuzz: json exception: %s\n", e.what());
  }
}

}  // namespace radiant::fuzz
