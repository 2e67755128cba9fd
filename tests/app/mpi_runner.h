// Running radiant-mpi under mpirun from tests (RADIANT_MPI_BINARY,
// RADIANT_MPIEXEC; docs/scale_out.md): in the foreground or in the
// background, to kill one of its ranks.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/binary_runner.h"

namespace radiant::test {

// Whether radiant-mpi was built (CMake found MPI); else why not.
bool mpi_available(std::string* why);

// mpirun's arguments for `ranks` ranks of radiant-mpi with `args`:
// oversubscribed, allowed to run as root (CI), unbound.
std::vector<std::string> mpirun_args(int ranks, const std::vector<std::string>& args);

// mpirun with `args` (no shell) in the foreground; status -1 when it had
// to be stopped after `timeout_seconds` (a hung job fails, never hangs).
RunResult run_mpirun(const std::vector<std::string>& args, double timeout_seconds = 120.0);

// mpirun in the background.
class MpiJob {
 public:
  explicit MpiJob(const std::vector<std::string>& args);
  ~MpiJob();  // kills mpirun if wait() was not called
  MpiJob(const MpiJob&) = delete;
  MpiJob& operator=(const MpiJob&) = delete;
  // The pid of the job's rank `rank` (a process whose command line holds
  // `marker`), or -1 when there is none (yet).
  int rank_pid(int rank, const std::string& marker) const;
  // Waits at most `seconds` for mpirun to exit; false when it did not (the
  // destructor then stops it).
  bool wait(double seconds, RunResult& result);

 private:
  ScratchDir m_capture;
  int m_pid = -1;
  bool m_reaped = false;
};

}  // namespace radiant::test
