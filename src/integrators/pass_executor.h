// Who renders the tiles of a pass. Without one (RenderControl::executor
// null) render_film renders them on this process's threads; radiant-mpi's
// (app/mpi_job.h) also hands them to other processes. Either way a pass
// never changes a pixel's samples, only who draws them.
#pragma once

#include "integrators/pass_plan.h"
#include "integrators/stop_policy.h"

#include <radiant/film.h>

#include <cstdint>
#include <functional>

namespace radiant {

// What render_film lends an executor for a pass.
struct LocalTiles {
  // Renders the tile into the film on the calling thread with the tile
  // renderer of `slot` (0 <= slot < PassExecutor::local_threads(); one thread
  // per slot at a time); returns the samples drawn.
  std::function<uint64_t(int slot, const TileRect& tile)> render;
  // Samples another process drew into the film (for the progress report).
  std::function<void(uint64_t samples)> drawn_elsewhere;
};

class PassExecutor {
 public:
  virtual ~PassExecutor() = default;
  // Threads that render on this process.
  virtual int local_threads() const = 0;
  // Threads that render over the whole job (how finely a pass is cut).
  virtual int total_threads() const = 0;
  // Renders the tiles of `pass` into `film`, all of them unless `stop` pauses
  // the pass; when it returns every pixel of `film` holds a whole state.
  virtual void run_pass(Film& film, const PassTiles& pass, StopPolicy& stop, const LocalTiles& local) = 0;
};

}  // namespace radiant
