#include "integrators/sh_control_variate.h"

#include "bsdfs/lambert.h"
#include "lights/environment.h"

#include <radiant/sampling.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace radiant {

const EnvironmentLight* sh_control_variate(const Light& light) {
  const auto* env = dynamic_cast<const EnvironmentLight*>(&light);
  return env && env->control() ? env : nullptr;
}

bool sh_control_variate_applies(const Light& light, const Bsdf& bsdf) {
  return sh_control_variate(light) && dynamic_cast<const Lambert*>(&bsdf) != nullptr;
}

static_assert(EnvironmentLight::kMaxSuns <= kShClusters);

namespace {
Vec3d shading_normal(const SurfaceHit& hit) { return glm::normalize(Vec3d(hit.ns)); }
}  // namespace

Vec3d sh_unshadowed_reflection(const EnvironmentLight& env, const SurfaceHit& hit) {
  const Vec3d rho_over_pi = Vec3d(hit.bsdf->diffuse_albedo()) * (1.0 / std::numbers::pi);
  return rho_over_pi * env.control()->rest().irradiance(shading_normal(hit));
}

std::optional<LightSample> sh_sample(const EnvironmentLight& env, const SurfaceHit& hit, Vec2 u) {
  const ShadingPoint sp = hit.shading_point();
  LightSample s;
  if (u.x < 0.5f) {
    const auto ls = env.sample_li(sp, Vec2(2.0f * u.x, u.y), LightStrategy::Best);
    if (!ls) return std::nullopt;
    s = *ls;
  } else {
    const Vec3 local = square_to_cosine_hemisphere(Vec2(std::min(2.0f * u.x - 1.0f, kOneMinusEpsilon), u.y));
    if (!(local.z > 0.0f)) return std::nullopt;
    s.wi = glm::normalize(Frame::from_normal(sp.n).to_world(local));
    s.li = env.radiance(s.wi);
    s.dist = kInfinity;
  }
  // The mixture's density in the direction drawn.
  const float cos_n = std::max(0.0f, glm::dot(s.wi, sp.n));
  s.pdf = 0.5f * (env.pdf_li(sp, s.wi, LightHit{}, LightStrategy::Best) + cos_n * kInvPi);
  if (!(s.pdf > 0.0f) || !std::isfinite(s.pdf)) return std::nullopt;
  return s;
}

ShDraw sh_draw(const EnvironmentLight& env, const SurfaceHit& hit, Vec3 wi, Rgb f_cos, float pdf) {
  const EnvironmentControl& control = *env.control();
  return {Vec3d(f_cos) * control.rest().radiance(Vec3d(wi)) / double(pdf),
          control.cluster_above(env.texel_index(wi), shading_normal(hit))};
}

ShClusterTerms sh_cluster_terms(const EnvironmentLight& env, const SurfaceHit& hit,
                                const std::array<Vec3d, kShClusters>& in_cluster, int n) {
  const EnvironmentControl& control = *env.control();
  const Vec3d normal = shading_normal(hit);
  const Vec3d rho_over_pi = Vec3d(hit.bsdf->diffuse_albedo()) * (1.0 / std::numbers::pi);
  ShClusterTerms terms;
  for (size_t c = 0; c < control.cluster_count(); ++c) {
    if (!control.above(c, normal)) continue;
    const Vec3d u = rho_over_pi * control.irradiance(c, normal);
    terms.wi[size_t(terms.count)] = Vec3(control.axis(c));
    terms.coefficient[size_t(terms.count)] = u - in_cluster[c] / double(n);
    ++terms.count;
  }
  return terms;
}

Rgb sh_cluster_estimate(const Scene& scene, bool shadows, const EnvironmentLight& env, int k, const SurfaceHit& hit,
                        const std::array<Vec3d, kShClusters>& in_cluster, int n, Rgb probe, ShadowQueue* deferred) {
  const ShClusterTerms terms = sh_cluster_terms(env, hit, in_cluster, n);
  const ShadingPoint sp = hit.shading_point();
  Rgb sum(0.0f);
  for (int t = 0; t <= terms.count; ++t) {
    const Rgb c = t < terms.count ? Rgb(terms.coefficient[size_t(t)]) : probe;
    const Vec3 wi = t < terms.count ? terms.wi[size_t(t)] : hit.ns;
    const LightSample ray{.li = Rgb(1.0f), .wi = wi, .pdf = 1.0f, .dist = kInfinity, .delta = false};
    const bool visible = !shadows ? true
                         : deferred ? visible_now(scene, sp, wi, kInfinity, c, deferred)
                                    : light_sample_visible(scene, sp, ray, k);
    if (visible) sum += c;
  }
  return sum;
}

}  // namespace radiant
