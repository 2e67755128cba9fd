// radiant-mpi (docs/scale_out.md): one render over the ranks of an MPI job,
// image-parallel with the scene replicated. Rank 0 parses the command line,
// plans every pass from the whole film and hands the pass's tiles, with
// their pixels' states, to whichever rank asks next, its own threads
// included; the ranks send back the states their tiles reached. Only rank 0
// writes anything. A pixel's samples depend only on its own sample index
// and its statistics continue from the state it was sent with, so the
// pixels are those of one process for any rank count and tile assignment.
#pragma once

#include "app/mpi_comm.h"
#include "app/render_job.h"
#include "integrators/pass_executor.h"

#include <map>
#include <string>
#include <vector>

namespace radiant {

// What every rank needs to load the scene (rank 0 -> all); `code` != 0:
// rank 0 stopped before rendering, exit with it.
struct JobSpec {
  int code = 0;
  std::string scene_path, scene_digest, scene_files;
  RenderOptions options;
  bool strict_energy = false;
};
mpi::Bytes encode(const JobSpec& spec);
JobSpec decode_job(const mpi::Bytes& bytes);

// The film every rank renders into (rank 0 -> all, once the scene is loaded).
struct FilmLayout {
  int width = 0, height = 0, replicates = 1;
  std::vector<std::string> aovs;
};
mpi::Bytes encode(const FilmLayout& layout);
FilmLayout decode_layout(const mpi::Bytes& bytes);

// The head of a kTile and a kResult message; the tile's states follow.
struct TileHeader {
  uint32_t key = 0;  // rank 0's number for the hand-out
  int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  uint32_t unused = 0;
  uint64_t drawn = 0, nonfinite = 0;  // kResult only
};

// A rank's figures (its kStats message; rank 0 fills in its own).
struct RankFigures {
  uint64_t camera_samples = 0, shadow_rays = 0, bsdf_rays = 0, tiles = 0;
  double busy_seconds = 0.0, waiting_seconds = 0.0;
  uint64_t bytes_sent = 0;
  int32_t threads = 0;
};

// Rank 0's side of the job.
class MpiRenderJob final : public RenderJob, public PassExecutor {
 public:
  MpiRenderJob();
  void start(const std::string& scene_path, const SceneDescription& desc, const RenderOptions& options,
             bool strict_energy) override;
  void loaded(const Film& film) override;
  PassExecutor* executor() override { return this; }
  void finish(RenderResult& result) override;
  nlohmann::json stats_json() const override;
  // After the command returned `code`: whatever the other ranks still wait
  // for (the job, the agreement, the end); returns the exit status.
  int end(int code);

  int local_threads() const override { return m_threads; }
  int total_threads() const override;
  void run_pass(Film& film, const PassTiles& pass, StopPolicy& stop, const LocalTiles& local) override;

 private:
  struct Outstanding {
    int rank;
    TileRect rect;
  };
  void hand_out(Film& film, int rank, const PassTiles& pass, std::atomic<size_t>& next, StopPolicy& stop);
  bool receive(Film& film, const LocalTiles& local, StopPolicy& stop);
  void collect_figures();

  enum class Stage { Idle, Started, Loaded, Finished } m_stage = Stage::Idle;
  int m_ranks = 1, m_threads = 1;
  std::vector<int> m_rank_threads;  // per rank
  std::vector<int> m_in_flight;     // tiles per rank
  std::map<uint32_t, Outstanding> m_outstanding;
  uint32_t m_next_key = 0;
  bool m_end_sent = false;
  mpi::Outbox m_outbox;
  std::vector<RankFigures> m_figures;
  double m_merge_seconds = 0.0, m_pack_seconds = 0.0;  // rank 0's main thread
  uint64_t m_bytes_received = 0, m_remote_nonfinite = 0;
  size_t m_state_bytes = 0;
};

// The other ranks: load the scene, render tiles until rank 0 says so;
// returns the exit status.
int run_mpi_worker();

}  // namespace radiant
