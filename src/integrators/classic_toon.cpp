// The toon mode (classic.h): cel shading after Lake et al. 2000 ("Stylized
// rendering techniques for scalable real-time 3D animation"), on the
// delta lights and the ambient term:
//   L = [silhouette: |n.v| < edge_cos] ? 0
//       : sum_k ( f_d(wo, wi_k) li_k band(cos theta_k)
//                 + [f_s(wo, wi_k) >= ratio peak_k] peak_k li_k band(cos theta_k) )
//         + albedo c_a,
// with f_d = eval - eval_specular the diffuse part, f_s = eval_specular the
// specular part and peak_k = f_s at the mirror direction of wi_k (the lobe's
// largest value for Phong and Blinn-Phong). n is the shading normal (the
// interpolated one on meshes), v the direction towards the camera. With a
// directional light and a reciprocal lobe (modified or normalized Phong,
// Blinn-Phong) the image takes only a few distinct values.
#include "integrators/classic.h"

namespace radiant {

float toon_band(float cos_theta, int bands) {
  if (!(cos_theta > 0.0f)) return 0.0f;
  const int k = std::min(static_cast<int>(cos_theta * float(bands)), bands - 1);
  return (float(k) + 0.5f) / float(bands);
}

Rgb ClassicIntegrator::shade_toon(const Ray& ray, const SurfaceHit& hit) const {
  const Vec3 wo_world = -ray.d;
  // Silhouette edges.
  if (std::abs(glm::dot(hit.ns, wo_world)) < m_toon.edge_cos) return Rgb(0.0f);

  const Bsdf& bsdf = *hit.bsdf;
  const ShadingPoint sp = hit.shading_point();
  const Frame frame = Frame::from_normal_tangent(hit.ns, hit.dpdu);
  const Vec3 wo = frame.to_local(wo_world);
  Rgb sum = bsdf.diffuse_albedo() * m_ambient;
  for (const Light* light : m_lights) {
    const auto ls = light->sample_li(sp, Vec2(0.5f), LightStrategy::Best);
    if (!ls || is_black(ls->li)) continue;
    if (glm::dot(ls->wi, sp.ng) <= 0.0f) continue;
    const Vec3 wi = frame.to_local(ls->wi);
    const Rgb f_s = bsdf.eval_specular(wo, wi);
    const Rgb f_d = glm::max(bsdf.eval(wo, wi) - f_s, Rgb(0.0f));
    if (is_black(f_d) && is_black(f_s)) continue;
    if (m_options.shadows && m_scene.occluded(sp, ls->wi, ls->dist)) continue;

    // Diffuse: cos(theta_i) quantised into bands.
    sum += f_d * ls->li * toon_band(wi.z, m_toon.bands);
    // Specular: all or nothing, against the lobe's peak for this light.
    const Rgb peak = bsdf.eval_specular(Vec3(-wi.x, -wi.y, wi.z), wi);
    const float peak_lum = luminance(peak);
    if (peak_lum > 0.0f && luminance(f_s) >= m_toon.highlight_ratio * peak_lum) sum += peak * ls->li * toon_band(wi.z, m_toon.bands);
  }
  return sum;
}

}  // namespace radiant
