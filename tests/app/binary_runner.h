// Running the real radiant binary (RADIANT_BINARY) from tests: exit status,
// stdout and stderr, and scratch directories that clean up after themselves.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace radiant::test {

struct RunResult {
  int status = -1;  // exit status, or -1 when the process did not exit normally
  std::string out, err;
  // stderr split into lines (a trailing newline does not start a new line).
  std::vector<std::string> err_lines() const;
};

// Runs RADIANT_BINARY with `args` (no shell involved), working directory
// `cwd` (empty: the current one).
RunResult run_radiant(const std::vector<std::string>& args, const std::filesystem::path& cwd = {});

// The whole of a file, as bytes (empty when it cannot be read).
std::string read_all(const std::filesystem::path& p);

// A fresh empty directory under the system temp dir, removed on destruction.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return m_path; }
  std::filesystem::path operator/(const std::string& name) const { return m_path / name; }
  // Every entry in the directory, hidden ones included, sorted.
  std::vector<std::string> entries() const;
  // Writes `text` to `name` inside the directory and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path m_path;
};

// RADIANT_BINARY started in the background, to be signalled while it runs.
class RadiantProcess {
 public:
  explicit RadiantProcess(const std::vector<std::string>& args);
  ~RadiantProcess();  // kills and reaps the process if wait() was not called
  RadiantProcess(const RadiantProcess&) = delete;
  RadiantProcess& operator=(const RadiantProcess&) = delete;
  void send(int signal) const;
  bool running() const;  // not exited yet
  // Waits for the exit; status -1 and `killed_by` set when a signal ended it.
  RunResult wait();
  int killed_by() const { return m_killed_by; }

 private:
  ScratchDir m_capture;  // stdout and stderr
  int m_pid = -1;
  bool m_reaped = false;
  int m_killed_by = 0;
};

// The source tree's path for a repository-relative name ("scenes/errors").
std::filesystem::path source_path(const std::string& relative);

}  // namespace radiant::test
