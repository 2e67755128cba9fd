#include "integrators/control_variates.h"

#include "integrators/analytic.h"
#include "integrators/ray_queues.h"
#include "integrators/sh_control_variate.h"

#include "bsdfs/lambert.h"
#include "bsdfs/phong.h"

#include <glm/vec3.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

namespace radiant {

namespace {

// One light sample of the control variate: its unshadowed value F (double,
// so that the coefficients below cancel to U where everything is visible)
// and the control's value H at it (F itself for an exact closed form).
struct CvDraw {
  glm::dvec3 f{0.0};
  glm::dvec3 g{0.0};
  bool valid = false;
  int cluster = -1;  // SH: the bright cluster it fell in (its own beta), else -1
};

// A hit's n light samples: their square points, the light's samples and
// their values, on the stack for up to kInline (so that a hit allocates
// nothing), on the heap past that. Only the n in use are constructed: the
// whole inline arrays, initialised on every call, cost more than the
// control variate's arithmetic (perf: a rep stos of 900 bytes per light and
// hit).
class CvDraws {
 public:
  static constexpr size_t kInline = 16;
  explicit CvDraws(size_t n) {
    if (n > kInline) {
      m_u_heap.resize(n);
      m_ls_heap.resize(n);
      m_draws_heap.resize(n);
      u = m_u_heap;
      ls = m_ls_heap;
      draws = m_draws_heap;
      return;
    }
    u = std::span<Vec2>(m_u).first(n);
    // Both types are trivially destructible: nothing to destroy after.
    std::uninitialized_value_construct_n(reinterpret_cast<std::optional<LightSample>*>(m_ls_bytes), n);
    std::uninitialized_value_construct_n(reinterpret_cast<CvDraw*>(m_draw_bytes), n);
    ls = {std::launder(reinterpret_cast<std::optional<LightSample>*>(m_ls_bytes)), n};
    draws = {std::launder(reinterpret_cast<CvDraw*>(m_draw_bytes)), n};
  }
  CvDraws(const CvDraws&) = delete;
  CvDraws& operator=(const CvDraws&) = delete;

  std::span<Vec2> u;
  std::span<std::optional<LightSample>> ls;
  std::span<CvDraw> draws;

 private:
  static_assert(std::is_trivially_destructible_v<CvDraw> && std::is_trivially_destructible_v<std::optional<LightSample>>);
  std::array<Vec2, kInline> m_u;
  alignas(std::optional<LightSample>) std::byte m_ls_bytes[kInline * sizeof(std::optional<LightSample>)];
  alignas(CvDraw) std::byte m_draw_bytes[kInline * sizeof(CvDraw)];
  std::vector<Vec2> m_u_heap;
  std::vector<std::optional<LightSample>> m_ls_heap;
  std::vector<CvDraw> m_draws_heap;
};

}  // namespace

ControlVariates::ControlVariates(const Scene& scene, const RenderOptions& options)
    : m_scene(scene),
      m_shadows(options.shadows),
      m_samples(control_variate_samples(options)),
      m_samples_wide(control_variate_samples_wide(scene, options)) {
  const size_t lights = scene.lights.size();
  m_check_hemisphere.assign(lights, 0);
  for (size_t k = 0; k < lights; ++k) m_sh.push_back(sh_control_variate(*scene.lights[k]));
  // A hit whose normals disagree completely tells which lights' closed
  // forms match the estimators' domain whatever the normals (polygons).
  const SurfaceHit disagreeing{.ng = Vec3(0.0f), .ns = Vec3(0, 0, 1)};
  for (size_t k = 0; k < lights; ++k) m_check_hemisphere[k] = !closed_form_matches_sampling(*scene.lights[k], disagreeing);
  for (size_t b = 0; b < scene.bsdfs.size(); ++b) {
    m_row.emplace_back(scene.bsdfs[b].get(), b);
    for (size_t k = 0; k < lights; ++k) {
      m_table.push_back(applies(*scene.lights[k], *scene.bsdfs[b], options.estimator) ? 1 : 0);
      m_forms.emplace_back(*scene.lights[k], *scene.bsdfs[b]);
    }
  }
  std::sort(m_row.begin(), m_row.end(), [](const auto& a, const auto& b) { return std::less<const Bsdf*>()(a.first, b.first); });
}

size_t ControlVariates::row_of(const Bsdf* hit_bsdf) const {
  const auto it = std::lower_bound(m_row.begin(), m_row.end(), hit_bsdf, [](const auto& e, const Bsdf* b) {
    return std::less<const Bsdf*>()(e.first, b);
  });
  return it != m_row.end() && it->first == hit_bsdf ? it->second : kNoRow;
}

int control_variate_samples(const RenderOptions& options) {
  return kSamplesPerLightSample * std::max(options.light_samples, 0);
}

int control_variate_samples_wide(const Scene& scene, const RenderOptions& options) {
  return adaptive_cv_samples(scene, options) ? kWideFactor * control_variate_samples(options)
                                             : control_variate_samples(options);
}

int wide_cv_lights(const Scene& scene, Estimator estimator) {
  int count = 0;
  for (const auto& light : scene.lights)
    count += !light->is_delta() && !light->is_environment() && ControlVariates::applies_somewhere(scene, *light, estimator);
  return count;
}

bool adaptive_cv_samples(const Scene& scene, const RenderOptions& options) {
  if (options.cv_samples == CvSamples::Fixed) return false;
  const bool cv = options.estimator == Estimator::Cv || options.estimator == Estimator::Auto;
  // One randomisation of a quasi-random sampler has no independent earlier
  // samples to decide from (docs/estimators.md): fixed n there.
  const bool independent_peers =
      options.sampler == SamplerType::Independent || effective_replicates(options.sampler, options.replicates) > 1;
  if (!cv || !options.shadows || options.light_samples <= 0 || !independent_peers) return false;
  return options.cv_samples == CvSamples::Adaptive || wide_cv_lights(scene, options.estimator) == 1;
}

bool ControlVariates::applies(const Light& light, const Bsdf& bsdf, Estimator estimator) {
  if (sh_control_variate_applies(light, bsdf)) return estimator == Estimator::Cv;  // SH: cv only (measured)
  if (light.is_delta() || !has_closed_form(light, bsdf)) return false;
  if (estimator == Estimator::Auto && light.is_environment()) return dynamic_cast<const Lambert*>(&bsdf) != nullptr;
  const auto* phong = dynamic_cast<const Phong*>(&bsdf);
  if (estimator == Estimator::Auto && phong && phong->exponent() > float(kAutoMaxPhongExponent)) return false;
  return true;
}

bool ControlVariates::applies_somewhere(const Scene& scene, const Light& light, Estimator estimator) {
  return std::any_of(scene.bsdfs.begin(), scene.bsdfs.end(),
                     [&](const auto& bsdf) { return applies(light, *bsdf, estimator); });
}

bool ControlVariates::covers(int k, const SurfaceHit& hit) const {
  return hit.bsdf && covers_in_row(row_of(hit.bsdf), k, hit);
}

bool ControlVariates::covers_in_row(size_t row, int k, const SurfaceHit& hit) const {
  if (m_samples <= 0 || row == kNoRow || !m_table[row * m_scene.lights.size() + size_t(k)]) return false;
  return !m_check_hemisphere[size_t(k)] || closed_form_matches_sampling(*m_scene.lights[size_t(k)], hit);
}

Rgb ControlVariates::estimate(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Vec3 wo_world, Sampler& sampler,
                              ShadowQueue* deferred) const {
  Rgb sum(0.0f);
  if (!hit.bsdf) return sum;
  const size_t row = row_of(hit.bsdf);
  for (size_t k = 0; k < m_scene.lights.size(); ++k) {
    if (covers_in_row(row, int(k), hit))
      sum += light_estimate(row, int(k), hit, frame, wo, wo_world, sampler, deferred);
  }
  return sum;
}

Rgb ControlVariates::light_estimate(size_t row, int k, const SurfaceHit& hit, const Frame& frame, Vec3 wo,
                                    Vec3 wo_world, Sampler& sampler, ShadowQueue* deferred) const {
  const Light& light = *m_scene.lights[size_t(k)];
  const EnvironmentLight* sh = m_sh[size_t(k)];  // an approximate control G, or the closed form
  const ClosedForm& form = m_forms[row * m_scene.lights.size() + size_t(k)];
  const glm::dvec3 U = sh ? sh_unshadowed_reflection(*sh, hit) : glm::dvec3(form.unshadowed(hit, wo_world));
  // Without shadows every V is 1 and X is U exactly (for G: still sampled).
  if (!m_shadows && !sh) return Rgb(U);

  // The light samples and their unshadowed values.
  const ShadingPoint sp = hit.shading_point();
  // Environments keep the narrow n (docs/estimators.md, adaptive n).
  const bool may_widen = !light.is_environment();
  const int n = may_widen && deferred && deferred->wants_wide(k) ? m_samples_wide : m_samples;
  // The sampler's points first (one 2D request each, in order; the wide
  // n's dimensions are reserved whatever n is, so that every later request
  // keeps its dimensions), then the light's samples from one set-up for the
  // receiver.
  CvDraws buffers(static_cast<size_t>(n));
  const std::span<CvDraw> draws = buffers.draws;
  for (Vec2& u : buffers.u) u = sampler.get_2d();
  sampler.skip(2 * static_cast<uint32_t>(m_samples_wide - n));
  if (sh) {
    for (size_t j = 0; j < draws.size(); ++j) buffers.ls[j] = sh_sample(*sh, hit, buffers.u[j]);
  } else {
    light.sample_li_n(sp, buffers.u, LightStrategy::Best, buffers.ls);
  }
  int valid = 0;
  for (size_t j = 0; j < draws.size(); ++j) {
    const std::optional<LightSample>& ls = buffers.ls[j];
    if (!ls || !(ls->pdf > 0.0f) || is_black(ls->li) || glm::dot(ls->wi, sp.ng) <= 0.0f) continue;
    const Vec3 wi = frame.to_local(ls->wi);
    const Rgb f = hit.bsdf->eval(wo, wi) * wi.z;
    if (is_black(f)) continue;
    CvDraw& d = draws[j];
    d.f = glm::dvec3(f * ls->li) / double(ls->pdf);
    d.g = d.f;
    d.valid = true;
    if (sh) {
      const ShDraw s = sh_draw(*sh, hit, ls->wi, f, ls->pdf);
      d.g = s.h;
      d.cluster = s.cluster;
    }
    if (d.cluster < 0) ++valid;  // the samples whose visibility makes beta
  }
  if (sh) ++valid;  // SH: and the probe along the normal (sh_cluster_estimate)

  // X = c_0 + sum_i V_i c_i: with m_j the valid samples other than j,
  // c_0 = (1/n) sum_{j: m_j = 0} (U - H_j) (beta_j = 1) and
  // c_i = (1/n) [F_i + sum_{j != i} (U - H_j) / m_j]  (H = F but for SH).
  // m_j is valid - 1 or valid: the two reciprocals and 1 / n once, not a
  // division per term and component (exact where the divisors are 1, 2 or
  // 4: the default n = 2 with a closed form; the SH control's extra probe
  // makes them 2 and 3).
  const double inv_n = 1.0 / double(n);
  const double inv_valid = valid > 0 ? 1.0 / double(valid) : 0.0;
  const double inv_others = valid > 1 ? 1.0 / double(valid - 1) : 0.0;
  glm::dvec3 share(0.0);  // sum_j (U - H_j) / m_j over the j with m_j > 0
  glm::dvec3 constant(0.0);
  for (const CvDraw& d : draws) {
    const bool counted = d.valid && d.cluster < 0;
    const int m = valid - (counted ? 1 : 0);
    if (m > 0) share += (U - d.g) * (counted ? inv_others : inv_valid);
    else constant += U - d.g;
  }
  Rgb sum(constant * inv_n);
  // Draws 0 and 1 probe the pixel's penumbra when both count (adaptive n).
  const bool probe = may_widen && !sh && draws.size() >= 2 && draws[0].valid && draws[1].valid && deferred &&
                     deferred->current < deferred->partial.size();
  for (size_t j = 0; j < draws.size(); ++j) {
    const CvDraw& d = draws[j];
    if (!d.valid) continue;
    const glm::dvec3 own = valid > 1 ? (U - d.g) * inv_others : glm::dvec3(0.0);
    const Rgb c((d.f + (d.cluster < 0 ? share - own : glm::dvec3(0.0))) * inv_n);
    const uint32_t probe_bit = probe && j < 2 ? 1u << (unsigned(k) % 32u) : 0u;
    if (shadow_test(k, sp, *buffers.ls[j], c, deferred, probe_bit)) sum += c;
  }
  if (sh) {
    std::array<Vec3d, kShClusters> in_cluster{};
    for (const CvDraw& d : draws)
      if (d.valid && d.cluster >= 0) in_cluster[size_t(d.cluster)] += d.f;
    sum += sh_cluster_estimate(m_scene, m_shadows, *sh, k, hit, in_cluster, n, Rgb(share * inv_n), deferred);
  }
  return sum;
}

bool ControlVariates::shadow_test(int k, const ShadingPoint& sp, const LightSample& ls, Rgb c, ShadowQueue* deferred,
                                  uint32_t probe_bit) const {
  if (!m_shadows) return true;
  const Light& light = *m_scene.lights[size_t(k)];
  // Deferred when occlusion alone decides (as in mis).
  const size_t queued = deferred ? deferred->rays.size() : 0;
  const bool now = deferred && !light.can_occlude_own_samples() ? visible_now(m_scene, sp, ls.wi, ls.dist, c, deferred)
                                                                : light_sample_visible(m_scene, sp, ls, k);
  // A probe's visibility flips the sample's bit for the light: set when
  // exactly one of the two probes reaches it.
  if (probe_bit && deferred->rays.size() > queued) deferred->probes.emplace_back(uint32_t(queued), probe_bit);
  else if (probe_bit && now) deferred->partial[deferred->current] ^= probe_bit;
  return now;
}

std::string light_estimators(const Scene& scene, const RenderOptions& options) {
  const bool cv = options.estimator == Estimator::Cv || options.estimator == Estimator::Auto;
  std::string out;
  for (size_t k = 0; k < scene.lights.size(); ++k) {
    const Light& light = *scene.lights[k];
    std::string method;
    if (light.is_delta()) {
      method = "exact";
    } else if (!cv) {
      method = to_string(options.estimator);
    } else {
      const bool any = ControlVariates::applies_somewhere(scene, light, options.estimator);
      const bool lambert_only = options.estimator == Estimator::Auto && light.is_environment();
      // Environments keep the narrow n (light_estimate).
      const std::string n = "n = " + std::to_string(control_variate_samples(options)) +
                            (adaptive_cv_samples(scene, options) && !light.is_environment()
                                 ? ", " + std::to_string(control_variate_samples_wide(scene, options)) + " in penumbra"
                                 : "");
      method = !any || options.light_samples <= 0 ? "mis"
               : sh_control_variate(light)        ? "cv (order-2 spherical harmonics, " + n + ") on lambert, else mis"
               : lambert_only                     ? "cv (" + n + ") on lambert, else mis"
                                                  : "cv (" + n + ") where the material has a closed form, else mis";
    }
    out += (out.empty() ? "" : "; ") + ("lights[" + std::to_string(k) + "] " + light.name() + ": " + method);
  }
  return out;
}

}  // namespace radiant
