#include "lights/environment.h"

#include <radiant/error.h>
#include <radiant/image_io.h>
#include <radiant/params.h>

#include <radiant/scene_builder.h>
#include "lights/directional.h"

#include <algorithm>

#include <iostream>

namespace radiant {

EnvironmentLight::EnvironmentLight(Rgb radiance) : m_constant(radiance), m_mean(radiance) {}

EnvironmentLight::EnvironmentLight(int width, int height, std::vector<Rgb> texels)
    : m_width(width), m_height(height), m_texels(std::move(texels)) {
  // Weights: luminance times the row's solid angle per texel, which is
  // proportional to the mean of sin(theta) over the row.
  std::vector<float> weights(m_texels.size());
  Vec3d mean(0.0);
  for (int y = 0; y < m_height; ++y) {
    const double cos0 = std::cos(kPi * double(y) / m_height), cos1 = std::cos(kPi * double(y + 1) / m_height);
    const double row_solid_angle = kTwoPi * (cos0 - cos1) / m_width;  // per texel
    const float w_row = static_cast<float>((cos0 - cos1) * m_height);  // ~ mean sin(theta) of the row
    for (int x = 0; x < m_width; ++x) {
      const Rgb& t = m_texels[size_t(y) * m_width + x];
      weights[size_t(y) * m_width + x] = luminance(t) * w_row;
      mean += Vec3d(t) * row_solid_angle;
    }
  }
  m_mean = Rgb(mean / (4.0 * kPi));
  m_distribution = Distribution2D(weights, m_width, m_height);
  // The control variate's stand-in: the stand-in's thresholds for the sun.
  m_control = EnvironmentControl(m_width, m_height, m_texels, kBrightRatio, double(radians(kSunAngle)), kMaxSuns);
  m_control_usable = true;
}

std::unique_ptr<Light> EnvironmentLight::create(const ParamSet& params, SceneBuilder& builder) {
  if (!params.has("file")) {
    if (params.has("scale")) params.fail("scale", "only applies to a \"file\" environment");
    return std::make_unique<EnvironmentLight>(params.get_rgb("radiance", Rgb(1.0f)));
  }
  if (params.has("radiance")) params.fail("radiance", "give either radiance or file, not both");
  const auto path = params.get_file("file");
  const float scale = params.get_non_negative("scale", 1.0f);
  Image image;
  try {
    image = read_image(path.string());
  } catch (const InputError& e) {
    params.fail("file", e.what());
  }
  if (image.channel("R") < 0 && image.channel("G") < 0 && image.channel("B") < 0) {
    params.fail("file", path.string() + ": the image has no R, G, B or Y channel");
  }
  const auto pixel_name = [&](int x, int y) {
    return path.string() + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) + ")";
  };
  // Real HDR photographs carry slightly negative texels (round-off of their
  // colour conversion: every map in Debian's blender-data has some, down to
  // -4e-3). Those are clamped to zero; a negative texel larger than 1e-3 of
  // the map's brightest luminance is damage, and an error, as is NaN or Inf.
  float max_luminance = 0.0f;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = image.rgb(x, y);
      if (!is_finite(c)) params.fail("file", pixel_name(x, y) + " is not finite");
      max_luminance = std::max(max_luminance, luminance(c));
    }
  }
  const float tolerated = -1e-3f * max_luminance;
  size_t clamped = 0;
  double total_luminance = 0.0;  // the sampling distribution sums it in float
  std::vector<Rgb> texels(size_t(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const Rgb c = image.rgb(x, y);
      if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f) {
        if (std::min(c.x, std::min(c.y, c.z)) < tolerated) params.fail("file", pixel_name(x, y) + " is negative");
        ++clamped;
      }
      const Rgb t = glm::max(c, Rgb(0.0f)) * scale;
      if (!is_finite(t)) params.fail("scale", "overflows: " + pixel_name(x, y) + " times the scale is infinite");
      texels[size_t(y) * image.width + x] = t;
      total_luminance += double(luminance(t));
    }
  }
  if (!(total_luminance <= 1e37)) {
    params.fail(params.has("scale") ? "scale" : "file",
                path.string() + ": the map's total luminance is out of float range");
  }
  if (clamped > 0) {
    builder.warn(params.where("file") + ": " + std::to_string(clamped) +
                     " slightly negative texels clamped to 0");
  }
  return std::make_unique<EnvironmentLight>(image.width, image.height, std::move(texels));
}

Vec2 EnvironmentLight::direction_to_uv(Vec3 w) {
  float u = std::atan2(w.x, -w.z) * kInvTwoPi;
  if (u < 0.0f) u += 1.0f;
  const float v = safe_acos(w.y) * kInvPi;
  return {std::min(u, kOneMinusEpsilon), std::min(v, kOneMinusEpsilon)};
}

Vec3 EnvironmentLight::uv_to_direction(Vec2 uv) {
  const float theta = kPi * uv.y, phi = kTwoPi * uv.x;
  const float sin_theta = std::sin(theta);
  return {sin_theta * std::sin(phi), std::cos(theta), -sin_theta * std::cos(phi)};
}

Rgb EnvironmentLight::texel(Vec2 uv) const { return m_texels[texel_index(uv)]; }

size_t EnvironmentLight::texel_index(Vec2 uv) const {
  const int x = std::clamp(static_cast<int>(uv.x * m_width), 0, m_width - 1);
  const int y = std::clamp(static_cast<int>(uv.y * m_height), 0, m_height - 1);
  return size_t(y) * size_t(m_width) + size_t(x);
}

size_t EnvironmentLight::texel_index(Vec3 w) const { return texel_index(direction_to_uv(w)); }

Rgb EnvironmentLight::radiance(Vec3 w) const {
  if (is_constant()) return m_constant;
  return texel(direction_to_uv(w));
}

float EnvironmentLight::power() const { return kPi * m_scene_radius * m_scene_radius * luminance(m_mean); }

std::optional<LightSample> EnvironmentLight::sample_li(const ShadingPoint& sp, Vec2 u, LightStrategy strategy) const {
  LightSample s;
  s.dist = kInfinity;
  if (strategy == LightStrategy::Area) {
    // Uniform over the sphere.
    s.wi = square_to_uniform_sphere(u);
    s.pdf = uniform_sphere_pdf();
    s.li = radiance(s.wi);
  } else if (is_constant()) {
    // Cosine-weighted about the shading normal.
    const Vec3 local = square_to_cosine_hemisphere(u);
    if (!(local.z > 0.0f)) return std::nullopt;
    s.wi = glm::normalize(Frame::from_normal(sp.n).to_world(local));
    s.pdf = local.z * kInvPi;
    s.li = m_constant;
  } else {
    // The texel distribution, then the lat-long Jacobian 2 pi^2 sin(theta).
    float pdf_uv;
    const Vec2 uv = m_distribution.sample(u, &pdf_uv);
    const float sin_theta = std::sin(kPi * uv.y);
    if (!(pdf_uv > 0.0f) || !(sin_theta > 0.0f)) return std::nullopt;
    s.wi = uv_to_direction(uv);
    s.pdf = pdf_uv / (2.0f * kPi * kPi * sin_theta);
    s.li = texel(uv);
  }
  if (!(s.pdf > 0.0f) || !std::isfinite(s.pdf)) return std::nullopt;
  return s;
}

float EnvironmentLight::pdf_li(const ShadingPoint& sp, Vec3 wi, const LightHit&, LightStrategy strategy) const {
  if (strategy == LightStrategy::Area) return uniform_sphere_pdf();
  if (is_constant()) return std::max(0.0f, glm::dot(wi, sp.n)) * kInvPi;
  const float sin_theta = std::sqrt(wi.x * wi.x + wi.z * wi.z);
  if (!(sin_theta > 0.0f)) return 0.0f;
  return m_distribution.pdf(direction_to_uv(wi)) / (2.0f * kPi * kPi * sin_theta);
}

namespace {

// The first moment of texel (x, y) of a w x h map, int w dw over its solid
// angle (sr): with theta = pi v, phi = 2 pi u and
// w = (sin(theta) sin(phi), cos(theta), -sin(theta) cos(phi)),
// dw = sin(theta) dtheta dphi.
Vec3d texel_moment(int x, int y, int w, int h) {
  const double t0 = kPi * double(y) / h, t1 = kPi * double(y + 1) / h;
  const double p0 = kTwoPi * double(x) / w, p1 = kTwoPi * double(x + 1) / w;
  const double sin2 = (t1 - t0) / 2.0 - (std::sin(2.0 * t1) - std::sin(2.0 * t0)) / 4.0;  // int sin^2
  const double sin_cos = (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2.0;  // int sin cos
  return {sin2 * (std::cos(p0) - std::cos(p1)), sin_cos * (p1 - p0), -sin2 * (std::sin(p1) - std::sin(p0))};
}

// Bright texels grouped about one direction: their int L w dw, weighted by
// luminance and per channel, and their int L dw (what they add to 4 pi
// times the map's mean radiance).
struct Sun {
  Vec3d moment_lum{0.0};
  Vec3d moment[3] = {Vec3d(0.0), Vec3d(0.0), Vec3d(0.0)};
  Vec3d integral{0.0};
};

}  // namespace

StandIn EnvironmentLight::stand_in() const {
  StandIn s;
  if (is_constant()) {
    s.ambient = m_constant;
    s.description = "environment -> its radiance in the ambient term";
    return s;
  }
  // The bright texels, brightest first.
  const float threshold = kBrightRatio * luminance(m_mean);
  std::vector<size_t> bright;
  for (size_t i = 0; i < m_texels.size(); ++i)
    if (luminance(m_texels[i]) > 0.0f && luminance(m_texels[i]) >= threshold) bright.push_back(i);
  std::sort(bright.begin(), bright.end(),
            [&](size_t a, size_t b) { return luminance(m_texels[a]) > luminance(m_texels[b]); });

  // Each joins the first sun within kSunAngle, or starts one.
  std::vector<Sun> suns;
  const double cos_angle = std::cos(radians(kSunAngle));
  for (const size_t i : bright) {
    const int x = int(i % size_t(m_width)), y = int(i / size_t(m_width));
    const Vec3d m = texel_moment(x, y, m_width, m_height);
    const double solid_angle =
        kTwoPi * (std::cos(kPi * double(y) / m_height) - std::cos(kPi * double(y + 1) / m_height)) / m_width;
    auto it = std::find_if(suns.begin(), suns.end(), [&](const Sun& sun) {
      return glm::dot(glm::normalize(sun.moment_lum), glm::normalize(m)) >= cos_angle;
    });
    if (it == suns.end()) {
      if (int(suns.size()) == kMaxSuns) continue;  // stays in the ambient term
      it = suns.insert(suns.end(), Sun{});
    }
    const Rgb& t = m_texels[i];
    it->moment_lum += double(luminance(t)) * m;
    for (int c = 0; c < 3; ++c) it->moment[c] += double(t[c]) * m;
    it->integral += Vec3d(t) * solid_angle;
  }

  // E = n . int L w dw for a receiver that sees the whole sun: a directional
  // light along the luminance-weighted moment with E_c = d . moment_c.
  Vec3d removed(0.0);
  for (const Sun& sun : suns) {
    const Vec3d d = glm::normalize(sun.moment_lum);
    const Rgb irradiance(float(glm::dot(d, sun.moment[0])), float(glm::dot(d, sun.moment[1])),
                         float(glm::dot(d, sun.moment[2])));
    s.lights.push_back(std::make_unique<DirectionalLight>(-Vec3(d), glm::max(irradiance, Rgb(0.0f))));
    removed += sun.integral;
  }
  s.ambient = glm::max(m_mean - Rgb(removed / (4.0 * kPi)), Rgb(0.0f));
  s.description = suns.empty() ? "environment -> its mean radiance in the ambient term"
                               : "environment -> " + std::to_string(suns.size()) +
                                     " directional light(s) for its brightest texels, the mean radiance of the rest "
                                     "in the ambient term";
  return s;
}

}  // namespace radiant
