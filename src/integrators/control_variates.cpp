#include "integrators/control_variates.h"

#include "integrators/analytic.h"

#include <glm/vec3.hpp>

#include <optional>

namespace radiant {

namespace {

// One light sample of the control variate: its unshadowed value F (double,
// so that the coefficients below cancel to U where everything is visible).
struct CvDraw {
  std::optional<LightSample> ls;
  glm::dvec3 f{0.0};
  bool valid = false;
};

}  // namespace

ControlVariates::ControlVariates(const Scene& scene, const RenderOptions& options)
    : m_scene(scene), m_shadows(options.shadows), m_samples(2 * options.light_samples) {
  m_candidate.assign(scene.lights.size(), 0);
  for (size_t k = 0; k < scene.lights.size(); ++k) {
    const Light& light = *scene.lights[k];
    if (light.is_delta()) continue;
    for (const auto& bsdf : scene.bsdfs)
      if (has_closed_form(light, *bsdf)) m_candidate[k] = 1;
  }
}

bool ControlVariates::covers(int k, const SurfaceHit& hit) const {
  if (m_samples <= 0 || !m_candidate[size_t(k)] || !hit.bsdf) return false;
  const Light& light = *m_scene.lights[size_t(k)];
  return has_closed_form(light, *hit.bsdf) && closed_form_matches_sampling(light, hit);
}

Rgb ControlVariates::estimate(const SurfaceHit& hit, const Frame& frame, Vec3 wo, Vec3 wo_world, Sampler& sampler,
                              DeferredShadows* deferred) const {
  Rgb sum(0.0f);
  for (size_t k = 0; k < m_scene.lights.size(); ++k) {
    if (covers(int(k), hit)) sum += light_estimate(int(k), hit, frame, wo, wo_world, sampler, deferred);
  }
  return sum;
}

Rgb ControlVariates::light_estimate(int k, const SurfaceHit& hit, const Frame& frame, Vec3 wo, Vec3 wo_world,
                                    Sampler& sampler, DeferredShadows* deferred) const {
  const Light& light = *m_scene.lights[size_t(k)];
  const glm::dvec3 U(unshadowed_reflection(light, hit, wo_world));
  // Without shadows every V is 1 and X is U exactly.
  if (!m_shadows) return Rgb(U);

  // The light samples and their unshadowed values.
  const ShadingPoint sp = hit.shading_point();
  const int n = m_samples;
  std::vector<CvDraw> draws(static_cast<size_t>(n));
  int valid = 0;
  for (CvDraw& d : draws) {
    d.ls = light.sample_li(sp, sampler.get_2d(), LightStrategy::Best);
    if (!d.ls || !(d.ls->pdf > 0.0f) || is_black(d.ls->li) || glm::dot(d.ls->wi, sp.ng) <= 0.0f) continue;
    const Vec3 wi = frame.to_local(d.ls->wi);
    const Rgb f = hit.bsdf->eval(wo, wi) * wi.z;
    if (is_black(f)) continue;
    d.f = glm::dvec3(f * d.ls->li) / double(d.ls->pdf);
    d.valid = true;
    ++valid;
  }

  // X = c_0 + sum_i V_i c_i: with m_j the valid samples other than j,
  // c_0 = (1/n) sum_{j: m_j = 0} (U - F_j) (beta_j = 1) and
  // c_i = (1/n) [F_i + sum_{j != i} (U - F_j) / m_j].
  glm::dvec3 share(0.0);  // sum_j (U - F_j) / m_j over the j with m_j > 0
  glm::dvec3 constant(0.0);
  for (const CvDraw& d : draws) {
    const int m = valid - (d.valid ? 1 : 0);
    if (m > 0) share += (U - d.f) / double(m);
    else constant += U - d.f;
  }
  Rgb sum(constant / double(n));
  for (const CvDraw& d : draws) {
    if (!d.valid) continue;
    const int m = valid - 1;
    const glm::dvec3 own = m > 0 ? (U - d.f) / double(m) : glm::dvec3(0.0);
    const Rgb c((d.f + share - own) / double(n));
    // Its shadow ray: deferred when occlusion alone decides (as in mis).
    const bool now = deferred && !light.can_occlude_own_samples()
                         ? visible_now(m_scene, sp, d.ls->wi, d.ls->dist, c, deferred)
                         : light_sample_visible(m_scene, sp, *d.ls, k);
    if (now) sum += c;
  }
  return sum;
}

}  // namespace radiant

namespace radiant {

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
      bool any = false;
      for (const auto& bsdf : scene.bsdfs) any = any || has_closed_form(light, *bsdf);
      method = any && options.light_samples > 0 ? "cv where the material has a closed form, else mis" : "mis";
    }
    out += (out.empty() ? "" : "; ") + ("lights[" + std::to_string(k) + "] " + light.name() + ": " + method);
  }
  return out;
}

}  // namespace radiant
