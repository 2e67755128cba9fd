#include "app/mpi_job.h"

#include <radiant/checkpoint.h>
#include <radiant/error.h>

#include "integrators/tile_state.h"
#include "io/scene_inputs.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

namespace radiant {

namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); }

}  // namespace

// --- The messages ----------------------------------------------------------

mpi::Bytes encode(const JobSpec& s) {
  mpi::Writer w;
  const RenderOptions& o = s.options;
  w.put<int32_t>(s.code).put_string(s.scene_path).put_string(s.scene_digest).put_string(s.scene_files);
  w.put<int32_t>(o.spp).put(o.estimator).put(o.sampler).put<int32_t>(o.replicates).put<uint64_t>(o.seed);
  w.put<uint8_t>(o.shadows).put(o.shading).put(o.light_selection).put<int32_t>(o.light_samples);
  w.put<int32_t>(o.bsdf_samples).put<int32_t>(o.threads).put<uint8_t>(s.strict_energy).put(o.cv_samples);
  return w.bytes;
}

JobSpec decode_job(const mpi::Bytes& bytes) {
  mpi::Reader r(bytes);
  JobSpec s;
  s.code = r.get<int32_t>();
  if (s.code != 0) return s;
  s.scene_path = r.get_string();
  s.scene_digest = r.get_string();
  s.scene_files = r.get_string();
  RenderOptions& o = s.options;
  o.spp = r.get<int32_t>();
  o.estimator = r.get<Estimator>();
  o.sampler = r.get<SamplerType>();
  o.replicates = r.get<int32_t>();
  o.seed = r.get<uint64_t>();
  o.shadows = r.get<uint8_t>() != 0;
  o.shading = r.get<ShadingMode>();
  o.light_selection = r.get<LightSelection>();
  o.light_samples = r.get<int32_t>();
  o.bsdf_samples = r.get<int32_t>();
  o.threads = r.get<int32_t>();
  s.strict_energy = r.get<uint8_t>() != 0;
  o.cv_samples = r.get<CvSamples>();
  return s;
}

mpi::Bytes encode(const FilmLayout& l) {
  mpi::Writer w;
  w.put<int32_t>(l.width).put<int32_t>(l.height).put<int32_t>(l.replicates).put<uint32_t>(uint32_t(l.aovs.size()));
  for (const std::string& a : l.aovs) w.put_string(a);
  return w.bytes;
}

FilmLayout decode_layout(const mpi::Bytes& bytes) {
  mpi::Reader r(bytes);
  FilmLayout l;
  l.width = r.get<int32_t>();
  l.height = r.get<int32_t>();
  l.replicates = r.get<int32_t>();
  const uint32_t n = r.get<uint32_t>();
  for (uint32_t i = 0; i < n; ++i) l.aovs.push_back(r.get_string());
  return l;
}

// --- Rank 0 ----------------------------------------------------------------

MpiRenderJob::MpiRenderJob() : m_ranks(mpi::size()) {}

void MpiRenderJob::start(const std::string& scene_path, const SceneDescription& desc, const RenderOptions& options,
                         bool strict_energy) {
  m_threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  JobSpec spec;
  spec.scene_path = scene_path;
  spec.scene_digest = file_digest(scene_path);
  spec.scene_files = scene_files_digest(desc);
  spec.options = options;
  spec.strict_energy = strict_energy;
  mpi::Bytes bytes = encode(spec);
  mpi::broadcast(bytes);
  m_stage = Stage::Started;
}

void MpiRenderJob::loaded(const Film& film) {
  const mpi::Agreement a = mpi::agree(0, "");
  if (a.code != 0) {
    m_stage = Stage::Finished;  // the other ranks have gone
    const std::string what = "rank " + std::to_string(a.rank) + ": " + a.message;
    if (a.code == 2) throw InputError(what);
    throw RenderError(what);
  }
  mpi::Bytes bytes = encode(FilmLayout{film.width(), film.height(), film.replicates(), film.aovs()});
  mpi::broadcast(bytes);
  m_rank_threads = mpi::gather(m_threads);
  m_in_flight.assign(size_t(m_ranks), 0);
  m_figures.assign(size_t(m_ranks), RankFigures{});
  m_state_bytes = pixel_state_bytes(film);
  m_stage = Stage::Loaded;
}

int MpiRenderJob::total_threads() const {
  int n = 0;
  for (int t : m_rank_threads) n += t;
  return std::max(1, n);
}

// Keeps rank `r` one tile ahead of its threads, so that it never waits for
// the next tile while rank 0 is busy.
void MpiRenderJob::hand_out(Film& film, int r, const PassTiles& pass, std::atomic<size_t>& next, StopPolicy& stop) {
  while (m_in_flight[size_t(r)] < m_rank_threads[size_t(r)] + 1) {
    if (stop.should_stop()) return;
    const size_t k = next.fetch_add(1);
    if (k >= pass.tiles.size()) return;
    const auto t0 = clock::now();
    const TileRect rect = pass.rect(k);
    const TileHeader head{m_next_key, rect.x0, rect.y0, rect.x1, rect.y1};
    mpi::Bytes bytes(sizeof head);
    std::memcpy(bytes.data(), &head, sizeof head);
    pack_tile_state(film, rect, bytes);
    m_outbox.post(r, mpi::kTile, std::move(bytes));
    m_outstanding[m_next_key++] = {r, rect};
    ++m_in_flight[size_t(r)];
    m_pack_seconds += seconds_since(t0);
  }
}

// One result into the film, if one has come; false when none had.
bool MpiRenderJob::receive(Film& film, const LocalTiles& local, StopPolicy& stop) {
  std::optional<mpi::Message> m = mpi::poll(MPI_ANY_SOURCE);
  if (!m) return false;
  const auto t0 = clock::now();
  if (m->tag != mpi::kResult || m->bytes.size() < sizeof(TileHeader))
    throw RenderError("radiant-mpi: rank " + std::to_string(m->source) + " sent an unexpected message");
  m_bytes_received += m->bytes.size();
  TileHeader head;
  std::memcpy(&head, m->bytes.data(), sizeof head);
  const auto it = m_outstanding.find(head.key);
  // A tile given up on when the render was interrupted: its pixels keep
  // the states they were sent with.
  if (it == m_outstanding.end()) return true;
  unpack_tile_state(film, it->second.rect, m->bytes.data() + sizeof head, m->bytes.size() - sizeof head);
  --m_in_flight[size_t(it->second.rank)];
  m_outstanding.erase(it);
  RankFigures& f = m_figures[size_t(m->source)];
  ++f.tiles;
  m_remote_nonfinite += head.nonfinite;
  if (head.drawn > 0) {
    local.drawn_elsewhere(head.drawn);
    stop.progressed();
  }
  m_merge_seconds += seconds_since(t0);
  return true;
}

void MpiRenderJob::run_pass(Film& film, const PassTiles& pass, StopPolicy& stop, const LocalTiles& local) {
  const auto pass_start = clock::now();
  std::atomic<size_t> next{0};
  std::atomic<int> running{m_threads};
  std::vector<double> busy(size_t(m_threads), 0.0);
  std::vector<uint64_t> drawn(size_t(m_threads), 0), tiles(size_t(m_threads), 0);
  // Rank 0's own threads take tiles from the same queue.
  std::vector<std::thread> pool;
  for (int slot = 0; slot < m_threads; ++slot)
    pool.emplace_back([&, slot] {
      const size_t s = size_t(slot);
      for (;;) {
        if (stop.should_stop()) break;
        const size_t k = next.fetch_add(1);
        if (k >= pass.tiles.size()) break;
        const auto t0 = clock::now();
        drawn[s] += local.render(slot, pass.rect(k));
        busy[s] += seconds_since(t0);
        ++tiles[s];
      }
      running.fetch_sub(1);
    });
  // This thread serves the other ranks until every tile is back.
  for (int r = 1; r < m_ranks; ++r) hand_out(film, r, pass, next, stop);
  for (;;) {
    const bool got = receive(film, local, stop);
    if (got)
      for (int r = 1; r < m_ranks; ++r) hand_out(film, r, pass, next, stop);
    m_outbox.progress();
    // An interrupt does not wait for the tiles out on other ranks.
    if (stop.pause() == Pause::Interrupt) {
      m_outstanding.clear();
      std::fill(m_in_flight.begin(), m_in_flight.end(), 0);
    }
    if (running.load() == 0 && m_outstanding.empty()) break;
    if (!got) {
      stop.should_stop();  // the clock, for passes the other ranks render
      mpi::nap();
    }
  }
  for (std::thread& t : pool) t.join();
  RankFigures& mine = m_figures[0];
  const double wall = seconds_since(pass_start);
  for (size_t s = 0; s < busy.size(); ++s) {
    mine.camera_samples += drawn[s];
    mine.tiles += tiles[s];
    mine.busy_seconds += busy[s];
    mine.waiting_seconds += std::max(0.0, wall - busy[s]);
  }
}

// No more tiles: every rank sends its figures, tiles given up on before them.
void MpiRenderJob::collect_figures() {
  if (!m_end_sent)
    for (int r = 1; r < m_ranks; ++r) m_outbox.post(r, mpi::kEnd, {});
  m_end_sent = true;
  int pending = m_ranks - 1;
  while (pending > 0) {
    std::optional<mpi::Message> m = mpi::poll(MPI_ANY_SOURCE);
    m_outbox.progress();
    if (!m) {
      mpi::nap();
      continue;
    }
    m_bytes_received += m->bytes.size();
    if (m->tag != mpi::kStats) continue;
    if (m->bytes.size() == sizeof(RankFigures)) std::memcpy(&m_figures[size_t(m->source)], m->bytes.data(), sizeof(RankFigures));
    --pending;
  }
  m_outbox.flush();
  m_stage = Stage::Finished;
}

void MpiRenderJob::finish(RenderResult& result) {
  if (m_stage != Stage::Loaded) return;
  if (result.end == RenderEnd::Interrupted) {
    // The checkpoint first: mpirun, which signalled every rank, kills them
    // a second later, and a killed rank never answers. The figures are
    // collected afterwards (end()).
    for (int r = 1; r < m_ranks; ++r) m_outbox.post(r, mpi::kEnd, {});
    m_end_sent = true;
    return;
  }
  RankFigures& mine = m_figures[0];
  mine.shadow_rays = result.stats.shadow_rays;
  mine.bsdf_rays = result.stats.bsdf_rays;
  mine.threads = m_threads;
  collect_figures();
  mine.bytes_sent = m_outbox.bytes_sent();
  for (size_t r = 1; r < m_figures.size(); ++r) {
    result.stats.shadow_rays += m_figures[r].shadow_rays;
    result.stats.bsdf_rays += m_figures[r].bsdf_rays;
  }
  result.stats.nonfinite_samples += m_remote_nonfinite;
}

int MpiRenderJob::end(int code) {
  switch (m_stage) {
    case Stage::Idle: {
      // The command ended before a render started (--help, bad input).
      JobSpec spec;
      spec.code = code != 0 ? code : -1;
      mpi::Bytes bytes = encode(spec);
      mpi::broadcast(bytes);
      break;
    }
    case Stage::Started: mpi::agree(code != 0 ? code : 1, ""); break;
    case Stage::Loaded: collect_figures(); break;
    case Stage::Finished: break;
  }
  m_stage = Stage::Finished;
  return code;
}

nlohmann::json MpiRenderJob::stats_json() const {
  nlohmann::json ranks = nlohmann::json::array();
  for (size_t r = 0; r < m_figures.size(); ++r) {
    const RankFigures& f = m_figures[r];
    ranks.push_back({{"rank", r},
                     {"threads", f.threads},
                     {"tiles", f.tiles},
                     {"camera_samples", f.camera_samples},
                     {"rays", {{"camera", f.camera_samples}, {"shadow", f.shadow_rays}, {"bsdf", f.bsdf_rays}}},
                     {"busy_seconds", f.busy_seconds},
                     {"waiting_seconds", f.waiting_seconds},
                     {"bytes_sent", f.bytes_sent}});
  }
  return {{"ranks", m_ranks},
          {"per_rank", ranks},
          {"state_bytes_per_pixel", m_state_bytes},
          {"rank0_bytes_received", m_bytes_received},
          {"rank0_merge_seconds", m_merge_seconds},
          {"rank0_pack_seconds", m_pack_seconds},
          {"tiles_sent", m_next_key}};
}

}  // namespace radiant
