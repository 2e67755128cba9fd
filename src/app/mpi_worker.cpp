// The ranks other than 0 (app/mpi_job.h): load the scene rank 0 names,
// then render the tiles it sends, each from the pixel states that come with
// it, and send the states back. They write nothing.
#include "app/mpi_job.h"

#include <radiant/checkpoint.h>
#include <radiant/error.h>
#include <radiant/sampler.h>
#include <radiant/scene_loader.h>

#include "integrators/tile_renderer.h"
#include "integrators/tile_state.h"
#include "io/scene_inputs.h"

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

namespace radiant {

namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); }

// The scene as rank 0 has it: the same file (by digest) and the same files
// it reads. Throws InputError naming what differs.
Scene load_scene(const JobSpec& spec) {
  const SceneDescription desc = parse_scene_file(spec.scene_path);
  if (file_digest(spec.scene_path) != spec.scene_digest)
    throw InputError(spec.scene_path + ": not the same file as rank 0's (its digest differs)");
  if (scene_files_digest(desc) != spec.scene_files)
    throw InputError(spec.scene_path + ": the files it reads are not the same as rank 0's (their digests differ)");
  return build_scene(desc, {.strict_energy = spec.strict_energy});
}

class Worker {
 public:
  Worker(const Scene& scene, const RenderOptions& options, const FilmLayout& layout, int threads)
      : m_scene(scene),
        m_integrator(make_integrator(scene, options)),
        m_prototype(make_sampler(options.sampler, options.spp, options.seed, options.replicates)),
        m_film(layout.width, layout.height, layout.aovs, layout.replicates),
        m_threads(threads) {}

  void run();

 private:
  void render_thread();
  bool serve(mpi::Outbox& out);

  const Scene& m_scene;
  std::unique_ptr<Integrator> m_integrator;
  std::unique_ptr<Sampler> m_prototype;
  Film m_film;  // only the pixels of the tiles in hand are current
  const int m_threads;
  const RenderControl m_never{};  // rank 0 decides when to stop
  StopPolicy m_stop{m_never};
  std::mutex m_mutex;
  std::condition_variable m_wake;
  std::deque<TileHeader> m_todo;
  std::vector<mpi::Bytes> m_done;
  bool m_ending = false;
  RankFigures m_figures;
};

// A render thread: tiles from the queue, their states into m_done.
void Worker::render_thread() {
  TileRenderer renderer(m_scene, *m_integrator, *m_prototype, m_film);
  for (;;) {
    TileHeader head;
    {
      std::unique_lock lock(m_mutex);
      const auto t0 = clock::now();
      m_wake.wait(lock, [this] { return m_ending || !m_todo.empty(); });
      if (m_ending) return;
      m_figures.waiting_seconds += seconds_since(t0);
      head = m_todo.front();
      m_todo.pop_front();
    }
    const auto t0 = clock::now();
    const TileRect rect{head.x0, head.y0, head.x1, head.y1};
    const uint64_t nonfinite = renderer.nonfinite();
    head.drawn = renderer.render(m_film, rect, m_stop);
    head.nonfinite = renderer.nonfinite() - nonfinite;
    mpi::Bytes bytes(sizeof head);
    std::memcpy(bytes.data(), &head, sizeof head);
    pack_tile_state(m_film, rect, bytes);
    std::lock_guard lock(m_mutex);
    m_figures.busy_seconds += seconds_since(t0);
    m_figures.camera_samples += head.drawn;
    ++m_figures.tiles;
    m_done.push_back(std::move(bytes));
  }
}

// Tiles in, results out; false once rank 0 has sent kEnd.
bool Worker::serve(mpi::Outbox& out) {
  bool busy = false;
  while (std::optional<mpi::Message> m = mpi::poll(0)) {
    busy = true;
    if (m->tag == mpi::kEnd) return false;
    if (m->tag != mpi::kTile || m->bytes.size() < sizeof(TileHeader))
      throw RenderError("rank 0 sent an unexpected message");
    TileHeader head;
    std::memcpy(&head, m->bytes.data(), sizeof head);
    unpack_tile_state(m_film, {head.x0, head.y0, head.x1, head.y1}, m->bytes.data() + sizeof head,
                      m->bytes.size() - sizeof head);
    {
      std::lock_guard lock(m_mutex);
      m_todo.push_back(head);
    }
    m_wake.notify_one();
  }
  std::vector<mpi::Bytes> done;
  {
    std::lock_guard lock(m_mutex);
    done.swap(m_done);
  }
  for (mpi::Bytes& b : done) out.post(0, mpi::kResult, std::move(b));
  busy = busy || !done.empty();
  out.progress();
  if (!busy) mpi::nap();
  return true;
}

void Worker::run() {
  const RayCounts before = m_scene.ray_counts();
  std::vector<std::thread> pool;
  for (int t = 0; t < m_threads; ++t) pool.emplace_back([this] { render_thread(); });
  mpi::Outbox out;
  while (serve(out)) {
  }
  // Tiles not started are dropped (rank 0 gave up on them); the ones being
  // rendered finish and go back, to be ignored.
  {
    std::lock_guard lock(m_mutex);
    m_ending = true;
    m_todo.clear();
  }
  m_wake.notify_all();
  for (std::thread& t : pool) t.join();
  for (mpi::Bytes& b : m_done) out.post(0, mpi::kResult, std::move(b));
  const RayCounts after = m_scene.ray_counts();
  const uint64_t closest = after.closest - before.closest;
  m_figures.shadow_rays = after.occluded - before.occluded;
  m_figures.bsdf_rays = closest > m_figures.camera_samples ? closest - m_figures.camera_samples : 0;
  m_figures.threads = m_threads;
  m_figures.bytes_sent = out.bytes_sent() + sizeof m_figures;
  mpi::Bytes bytes(sizeof m_figures);
  std::memcpy(bytes.data(), &m_figures, sizeof m_figures);
  out.post(0, mpi::kStats, std::move(bytes));
  out.flush();
}

}  // namespace

int run_mpi_worker() {
  mpi::Bytes bytes;
  mpi::broadcast(bytes);
  const JobSpec spec = decode_job(bytes);
  if (spec.code != 0) return spec.code < 0 ? 0 : spec.code;
  // Load, then agree: a rank that cannot load the scene ends the job.
  std::optional<Scene> scene;
  int code = 0;
  std::string error;
  try {
    scene.emplace(load_scene(spec));
  } catch (const InputError& e) {
    code = 2, error = e.what();
  } catch (const std::exception& e) {
    code = 1, error = e.what();
  }
  if (const int worst = mpi::agree(code, error).code; worst != 0) return worst;
  bytes.clear();
  mpi::broadcast(bytes);
  const FilmLayout layout = decode_layout(bytes);
  CameraDesc camera = scene->camera.desc();
  camera.width_px = layout.width;
  camera.height_px = layout.height;
  scene->camera = Camera(camera);
  const int threads =
      spec.options.threads > 0 ? spec.options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  mpi::gather(threads);
  try {
    Worker(*scene, spec.options, layout, threads).run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radiant: render failed: rank %d: %s\n", mpi::rank(), e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  return 0;
}

}  // namespace radiant
