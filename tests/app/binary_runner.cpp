#include "app/binary_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace radiant::test {

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> RunResult::err_lines() const {
  std::vector<std::string> lines;
  std::stringstream ss(err);
  std::string line;
  while (std::getline(ss, line)) lines.push_back(line);
  return lines;
}

namespace {

// Starts RADIANT_BINARY with stdout and stderr going to the two files.
pid_t spawn_radiant(const std::vector<std::string>& args, const std::string& out_file, const std::string& err_file,
                    const std::filesystem::path& cwd) {
  std::vector<std::string> argv_strings = {RADIANT_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, RADIANT_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + std::string(RADIANT_BINARY));
  return pid;
}

}  // namespace

RunResult run_radiant(const std::vector<std::string>& args, const std::filesystem::path& cwd) {
  // stdout and stderr go to files in a scratch directory of their own, so
  // they never land in the directory under test.
  ScratchDir capture;
  const std::string out_file = (capture / "stdout").string(), err_file = (capture / "stderr").string();
  const pid_t pid = spawn_radiant(args, out_file, err_file, cwd);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);

  RunResult r;
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  r.out = read_all(out_file);
  r.err = read_all(err_file);
  return r;
}

RadiantProcess::RadiantProcess(const std::vector<std::string>& args) {
  m_pid = spawn_radiant(args, (m_capture / "stdout").string(), (m_capture / "stderr").string(), {});
}

RadiantProcess::~RadiantProcess() {
  if (!m_reaped) {
    ::kill(m_pid, SIGKILL);
    waitpid(m_pid, nullptr, 0);
  }
}

void RadiantProcess::send(int signal) const {
  if (!m_reaped) ::kill(m_pid, signal);
}

bool RadiantProcess::running() const {
  if (m_reaped) return false;
  siginfo_t info{};
  // WNOWAIT: look without reaping, so that wait() still gets the status.
  if (waitid(P_PID, id_t(m_pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) return false;
  return info.si_pid == 0;
}

RunResult RadiantProcess::wait() {
  RunResult r;
  if (m_reaped) return r;
  int wstatus = 0;
  waitpid(m_pid, &wstatus, 0);
  m_reaped = true;
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  m_killed_by = WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0;
  r.out = read_all(m_capture / "stdout");
  r.err = read_all(m_capture / "stderr");
  return r;
}

ScratchDir::ScratchDir() {
  std::string templ = (std::filesystem::temp_directory_path() / "radiant-test-XXXXXX").string();
  if (!::mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  m_path = templ;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(m_path, ec);
}

std::vector<std::string> ScratchDir::entries() const {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(m_path)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::filesystem::path ScratchDir::write(const std::string& name, const std::string& text) const {
  const std::filesystem::path p = m_path / name;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(RADIANT_SOURCE_DIR) / relative;
}

}  // namespace radiant::test
