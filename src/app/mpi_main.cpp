// `radiant-mpi`: radiant's command line under MPI (docs/scale_out.md).
// `mpirun -np N radiant-mpi render ...` renders one image over N ranks; rank
// 0 runs the command line and writes every output, the others render tiles.
#include "app/mpi_job.h"

#include <signal.h>

#include <cstdio>

int main(int argc, char** argv) {
  // SIGINT and SIGTERM stay blocked in every thread, MPI's own included, so
  // that only rank 0's signal watcher (app/signal_watcher.h) sees them:
  // rank 0 decides when the job stops; the other ranks ignore them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  // Only the main thread of each rank calls MPI.
  int provided = 0;
  if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    std::fprintf(stderr, "radiant: error: MPI_Init_thread failed\n");
    return 1;
  }
  int code = 0;
  if (radiant::mpi::rank() == 0) {
    radiant::MpiRenderJob job;
    code = job.end(radiant::command_main(argc, argv, &job));
  } else {
    code = radiant::run_mpi_worker();
  }
  MPI_Finalize();
  return code;
}
