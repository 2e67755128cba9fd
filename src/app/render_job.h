// A render shared by several processes (radiant-mpi, docs/scale_out.md), as
// `radiant render` sees it: the process that parses the command line (rank
// 0) tells the job what to render, lends it the film's passes through a
// PassExecutor and takes back the other processes' figures. A plain
// `radiant` has no job (null) and pays nothing for it.
#pragma once

#include <radiant/film.h>
#include <radiant/integrator.h>
#include <radiant/render.h>
#include <radiant/scene_file.h>

#include <nlohmann/json.hpp>

#include <string>

namespace radiant {

class RenderJob {
 public:
  virtual ~RenderJob() = default;
  // The render is decided (options merged, scene parsed): the other
  // processes start loading the same scene.
  virtual void start(const std::string& scene_path, const SceneDescription& desc, const RenderOptions& options,
                     bool strict_energy) = 0;
  // Every process has built the scene and gets the film's layout. Throws
  // InputError naming the rank (and its message) that could not load it.
  virtual void loaded(const Film& film) = 0;
  virtual PassExecutor* executor() = 0;
  // After render_film: adds the other processes' rays to the stats.
  virtual void finish(RenderResult& result) = 0;
  // The job's figures for --stats-json ("mpi": per rank, rank 0's merging).
  virtual nlohmann::json stats_json() const = 0;
};

// radiant's command line (app/main.cpp) with `job` null for a plain run;
// returns the exit status (0, 1 render failure, 2 bad input).
int command_main(int argc, char** argv, RenderJob* job);

}  // namespace radiant
