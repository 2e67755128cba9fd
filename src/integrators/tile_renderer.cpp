#include "integrators/tile_renderer.h"

#include "integrators/direct.h"

#include <algorithm>

namespace radiant {

namespace {
// A round of a tile traces about this many samples at once: four samples of
// each pixel of a 16x16 tile, when the pass asks for that many. A pixel's
// samples then lie side by side in the round, and so do their camera rays
// and shadow rays in the 16-wide packets: the point-light box traced 158 ns
// a camera sample (8 spp minus 1 spp, one thread) in rounds of 256, 139 in
// rounds of 1,024 (docs/performance_rounds.md, branch i12box3).
constexpr size_t kRoundSamples = 4 * 16 * 16;
// A round lists a tile's pixels in blocks of this many a side.
constexpr int kBlock = 4;
}  // namespace

TileRenderer::TileRenderer(const Scene& scene, const Integrator& integrator, const Sampler& prototype,
                           const Film& film)
    : m_scene(scene),
      m_integrator(integrator),
      m_direct(dynamic_cast<const DirectIntegrator*>(&integrator)),
      m_sampler(prototype.clone()),
      m_aov_albedo(film.has_aov("albedo")),
      m_aov_normal(film.has_aov("normal")),
      m_aov_depth(film.has_aov("depth")),
      m_cv_adaptive(m_direct && m_direct->cv_adaptive()) {
  // The queues at their most for a round, so that no round grows them (up
  // to a bound on memory; past it they grow in the first rounds).
  if (!m_direct) return;
  constexpr size_t kMaxReserved = size_t(1) << 16;
  const size_t delta_lights = size_t(std::count_if(scene.lights.begin(), scene.lights.end(),
                                                   [](const auto& light) { return light->is_delta(); }));
  m_delta.reserve(kRoundSamples);
  m_delta_shadows.make_room(kRoundSamples * delta_lights);
  const size_t shadows = std::min(kRoundSamples * (m_direct->max_queued_shadow_rays() + delta_lights), kMaxReserved);
  const size_t directions = std::min(kRoundSamples * m_direct->max_queued_direction_rays(), kMaxReserved);
  m_queues.shadows.rays.reserve(shadows);
  m_queues.shadows.contributions.reserve(shadows);
  m_queues.shadows.samples.reserve(shadows);
  m_queues.directions.rays.reserve(directions);
  m_queues.directions.entries.reserve(directions);
  m_direction_hits.reserve(directions);
  m_blocked.reserve(shadows);
}

uint64_t TileRenderer::render(Film& film, const TileRect& tile, StopPolicy& stop) {
  uint64_t drawn = 0;
  while (!stop.should_stop() && plan_round(film, tile)) {
    trace_and_shade();
    accumulate(film);
    drawn += m_active.size();
    stop.progressed();
  }
  return drawn;
}

// One sample per pending pixel, or several in a row when the pass asks for
// more and kRoundSamples leaves room (four a pixel of a full tile, more
// when few pixels are pending: late adaptive passes). Each pixel draws
// sample numbers n, n + 1, ... from its count n. One scan of the tile lists
// the pending pixels; that list is the round when each takes one sample,
// else it is expanded.
bool TileRenderer::plan_round(const Film& film, const TileRect& tile) {
  // Written through pointers into arrays of the tile's size (kept across
  // rounds), then cut to the pending pixels.
  m_active.resize(size_t(tile.x1 - tile.x0) * size_t(tile.y1 - tile.y0));
  m_remaining.resize(m_active.size());
  PixelSample* active = m_active.data();
  uint32_t* remaining = m_remaining.data();
  size_t listed = 0;
  // Block by block of kBlock x kBlock pixels, each row-major: a 16-wide
  // packet of one sample a pixel is a compact block, not a row.
  for (int by = tile.y0; by < tile.y1; by += kBlock)
    for (int bx = tile.x0; bx < tile.x1; bx += kBlock)
      for (int y = by; y < std::min(by + kBlock, tile.y1); ++y) {
        const PixelState* row = &film.pixel(0, y);
        for (int x = bx; x < std::min(bx + kBlock, tile.x1); ++x) {
          const PixelState& p = row[x];
          const uint32_t n = p.radiance.n;
          if (n >= p.pass_target) continue;
          uint32_t left = p.pass_target - n;
          // Adaptive n: a round stops at the pixel's next power of two, so
          // that every sample's snapshot exists before it is drawn
          // (Film::cv_wide).
          if (m_cv_adaptive) left = std::min(left, film.cv_round_limit(size_t(y) * film.width() + x));
          active[listed] = {Pixel(x, y), n};
          remaining[listed] = left;
          ++listed;
        }
      }
  m_active.resize(listed);
  const size_t pending = m_active.size();
  if (pending == 0) return false;
  const uint32_t per_pixel = static_cast<uint32_t>(std::max<size_t>(1, kRoundSamples / pending));
  if (per_pixel > 1) {
    // Pixel k takes `take` samples; written from the back, in place, since
    // pixel k's first entry never lies before its listing.
    size_t total = 0;
    for (size_t k = 0; k < pending; ++k) total += std::min(per_pixel, m_remaining[k]);
    m_active.resize(total);
    for (size_t k = pending, end = total; k-- > 0;) {
      const PixelSample first = m_active[k];
      const uint32_t take = std::min(per_pixel, m_remaining[k]);
      end -= take;
      for (uint32_t j = 0; j < take; ++j) m_active[end + j] = {first.pixel, first.index + j};
    }
  }
  if (m_cv_adaptive) {
    m_wide.resize(m_active.size());
    for (size_t i = 0; i < m_active.size(); ++i)
      m_wide[i] = film.cv_wide(size_t(m_active[i].pixel.y) * film.width() + m_active[i].pixel.x, m_active[i].index);
  }
  return true;
}

void TileRenderer::trace_and_shade() {
  // Camera rays for the round, written straight into the batch, traced
  // together.
  const size_t count = m_active.size();
  m_rays.resize(count);
  m_film_points.resize(count);
  m_sampler->first_2d(m_active, m_film_points);
  for (size_t i = 0; i < count; ++i) m_film_points[i] += Vec2(float(m_active[i].pixel.x), float(m_active[i].pixel.y));
  m_scene.camera.generate_rays(m_film_points, m_rays);
  if (m_direct) {
    // dpdu only where a shading frame is built from it: the extended lights
    // build one at every hit, the delta lights only for the materials that
    // are not constant.
    m_hits.resize(count);
    m_found.resize(count);
    m_scene.intersect(m_rays, m_hits, m_found, m_direct->has_extended_lights());
  } else {
    m_li_hits.resize(count);
    m_scene.intersect(m_rays, m_li_hits);
  }
  shade();
  trace_directions();
  trace_shadows();
}

// Shading: the delta lights for all hits at once, then each sample's
// extended lights, resuming its sample after the two camera dimensions; the
// rays that can wait go to the round's queues.
void TileRenderer::shade() {
  const size_t count = m_active.size();
  m_values.resize(count);
  m_queues.shadows.clear();
  m_queues.directions.clear(count);
  if (!m_direct) {
    for (size_t i = 0; i < count; ++i) {
      m_sampler->start_pixel_sample(m_active[i].pixel, m_active[i].index, 2);
      m_values[i] = m_integrator.li(m_rays[i], m_li_hits[i], *m_sampler);
    }
    return;
  }
  m_delta_shadows.clear();
  std::fill(m_values.begin(), m_values.end(), Rgb(0.0f));
  m_delta.shade(m_scene, m_rays, m_hits, m_found, m_direct->shadows(), m_delta_shadows, m_values);
  const bool extended = m_direct->has_extended_lights();
  if (m_cv_adaptive) {
    m_queues.shadows.wide.resize(count);
    for (size_t i = 0; i < count; ++i) m_queues.shadows.wide[i] = m_wide[i];
    m_queues.shadows.partial.assign(count, 0);
  }
  for (size_t i = 0; i < count; ++i) {
    if (!m_found[i] || !m_hits[i].bsdf) {
      m_values[i] = emitted_radiance(m_scene, m_rays[i], hit(i));
    } else if (extended) {
      m_sampler->start_pixel_sample(m_active[i].pixel, m_active[i].index, 2);
      m_queues.begin_sample(static_cast<uint32_t>(i));
      m_values[i] = m_direct->extended_queued(m_rays[i], m_hits[i], *m_sampler, m_queues, m_values[i]);
    }
  }
}

// The round's direction samples in one batch; each sample's direction sum
// is formed in the order its directions were drawn, then added to the
// sample, as li() adds it.
void TileRenderer::trace_directions() {
  DirectionQueue& q = m_queues.directions;
  if (q.rays.empty() && std::find(q.has_sum.begin(), q.has_sum.end(), 1) == q.has_sum.end()) return;
  m_direction_hits.resize(q.rays.size());
  m_scene.trace_closest(q.rays, m_direction_hits);
  m_direction_sums.assign(m_active.size(), Rgb(0.0f));
  for (size_t j = 0; j < q.rays.size(); ++j) {
    const DirectionQueue::Entry& e = q.entries[j];
    m_direct->add_direction(m_hits[e.sample], e, q.rays[j], m_direction_hits[j], m_direction_sums[e.sample]);
  }
  for (size_t i = 0; i < m_active.size(); ++i)
    if (q.has_sum[i]) m_values[i] += m_direction_sums[i];
}

// The round's shadow rays as 16-wide packets, coherent (one light,
// neighbouring pixels); unblocked ones add their light: each sample's delta
// lights' in light order, then its extended lights' in queue order, the
// order in which li() adds them.
void TileRenderer::trace_shadows() {
  // The delta lights' rays, already in packets.
  const ShadowPackets& d = m_delta_shadows;
  m_blocked.resize(d.size());
  m_scene.occluded(m_delta_shadows.packets, d.size(), m_blocked);
  for (size_t j = 0; j < d.size(); ++j)
    if (!m_blocked[j]) m_values[d.samples[j]] += d.contributions[j];
  ShadowQueue& q = m_queues.shadows;
  m_blocked.resize(q.rays.size());
  m_scene.occluded(q.rays, m_blocked);
  for (size_t j = 0; j < q.rays.size(); ++j)
    if (!m_blocked[j]) m_values[q.samples[j]] += q.contributions[j];
  // The penumbra probes that reached their light (adaptive n).
  for (const auto& probe : q.probes)
    if (!m_blocked[probe.first]) q.partial[q.samples[probe.first]] ^= probe.second;
}

// The samples into the pixels' statistics, each pixel's in the order of
// their numbers.
void TileRenderer::accumulate(Film& film) {
  const bool aovs = m_aov_albedo || m_aov_normal || m_aov_depth;
  for (size_t i = 0; i < m_active.size(); ++i) {
    const size_t index = size_t(m_active[i].pixel.y) * film.width() + m_active[i].pixel.x;
    m_nonfinite += !film.add_sample(index, m_values[i]);
    if (m_cv_adaptive) film.note_cv_sample(index, m_queues.shadows.partial[i]);
    const SurfaceHit* h = aovs ? hit(i) : nullptr;
    if (!h) continue;
    PixelExtras& p = film.extras(index);
    if (m_aov_albedo && h->bsdf) p.albedo += Vec3d(h->bsdf->diffuse_albedo());
    if (m_aov_normal) p.normal += Vec3d(h->ns);
    if (m_aov_depth) p.depth += h->t;
  }
}

}  // namespace radiant
