#include "app/mpi_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace radiant::test {

namespace {

#ifdef RADIANT_MPIEXEC
pid_t spawn_mpirun(const std::vector<std::string>& args, const ScratchDir& capture) {
  std::vector<std::string> strings = {RADIANT_MPIEXEC};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, (capture / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (capture / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, RADIANT_MPIEXEC, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + std::string(RADIANT_MPIEXEC));
  return pid;
}
#else
pid_t spawn_mpirun(const std::vector<std::string>&, const ScratchDir&) {
  throw std::runtime_error("radiant-mpi was not built");
}
#endif

void fill(RunResult& r, int wstatus, const ScratchDir& capture) {
  r.status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : -1;
  r.out = read_all(capture / "stdout");
  r.err = read_all(capture / "stderr");
}

}  // namespace

bool mpi_available(std::string* why) {
#if defined(RADIANT_MPI_BINARY) && defined(RADIANT_MPIEXEC)
  if (std::filesystem::exists(RADIANT_MPIEXEC)) return true;
  if (why) *why = std::string(RADIANT_MPIEXEC) + " is missing (apt-get install openmpi-bin)";
  return false;
#else
  if (why) *why = "radiant-mpi was not built: CMake found no MPI (apt-get install openmpi-bin libopenmpi-dev)";
  return false;
#endif
}

std::vector<std::string> mpirun_args(int ranks, const std::vector<std::string>& args) {
  std::vector<std::string> all = {"--oversubscribe", "--allow-run-as-root", "--bind-to", "none",
                                  "-np", std::to_string(ranks)};
  // Under AddressSanitizer (tools/test.sh's second stage) the ranks keep
  // every check but leak detection: Open MPI's plugins, unloaded by
  // MPI_Finalize, leave allocations that LeakSanitizer reports from an
  // unknown module, which no suppression can match (docs/fuzzing.md).
  if (const char* asan = std::getenv("ASAN_OPTIONS")) {
    all.push_back("-x");
    all.push_back("ASAN_OPTIONS=" + std::string(asan) + ":detect_leaks=0");
  }
#ifdef RADIANT_MPI_BINARY
  all.push_back(RADIANT_MPI_BINARY);
#endif
  all.insert(all.end(), args.begin(), args.end());
  return all;
}

RunResult run_mpirun(const std::vector<std::string>& args, double timeout_seconds) {
  MpiJob job(args);
  RunResult r;
  if (!job.wait(timeout_seconds, r)) {
    r.status = -1;
    r.err = "mpirun did not end within " + std::to_string(timeout_seconds) + " s";
  }
  return r;
}

MpiJob::MpiJob(const std::vector<std::string>& args) : m_pid(spawn_mpirun(args, m_capture)) {}

// SIGTERM first: mpirun then ends its ranks, which SIGKILL would orphan.
MpiJob::~MpiJob() {
  if (m_reaped) return;
  ::kill(m_pid, SIGTERM);
  for (int i = 0; i < 100; ++i) {
    if (waitpid(m_pid, nullptr, WNOHANG) == m_pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(m_pid, SIGKILL);
  waitpid(m_pid, nullptr, 0);
}

int MpiJob::rank_pid(int rank, const std::string& marker) const {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_all(entry.path() / "cmdline");
    if (cmdline.find(marker) == std::string::npos || cmdline.find("radiant-mpi") == std::string::npos) continue;
    const std::string env = read_all(entry.path() / "environ");
    std::stringstream vars(env);
    std::string var;
    while (std::getline(vars, var, '\0'))
      if (var == want) return std::stoi(name);
  }
  return -1;
}

bool MpiJob::wait(double seconds, RunResult& result) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int wstatus = 0;
  while (waitpid(m_pid, &wstatus, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  m_reaped = true;
  fill(result, wstatus, m_capture);
  return true;
}

}  // namespace radiant::test
