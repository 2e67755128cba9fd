#include "bsdf_check.h"

#include <radiant/hash.h>

#include <cmath>

namespace radiant::test {

Vec3 direction_deg(double theta, double phi) {
  const double t = theta * M_PI / 180.0, p = phi * M_PI / 180.0;
  return Vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

double integrate_sphere(const std::function<double(Vec3)>& g, Vec3 axis, int n_theta, int n_phi) {
  const Frame f = Frame::from_normal(glm::normalize(axis));
  double sum = 0.0;
  for (int i = 0; i < n_theta; ++i) {
    // theta = pi t^2, dtheta = 2 pi t dt.
    const double t = (i + 0.5) / n_theta, theta = M_PI * t * t;
    const double weight = std::sin(theta) * 2.0 * M_PI * t / n_theta * (2.0 * M_PI / n_phi);
    double ring = 0.0;
    for (int j = 0; j < n_phi; ++j) {
      const double phi = 2.0 * M_PI * (j + 0.5) / n_phi;
      const Vec3 local(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)),
                       float(std::cos(theta)));
      ring += g(f.to_world(local));
    }
    sum += ring * weight;
  }
  return sum;
}

Vec3d directional_albedo(const Bsdf& bsdf, Vec3 wo, Vec3 axis, int n_theta, int n_phi) {
  Vec3d out;
  for (int c = 0; c < 3; ++c) {
    out[c] = integrate_sphere(
        [&](Vec3 wi) { return wi.z > 0.0f ? double(bsdf.eval(wo, wi)[c]) * wi.z : 0.0; }, axis, n_theta, n_phi);
  }
  return out;
}

namespace {

// Area-preserving maps, each with a constant Jacobian. hemisphere_to_sphere:
// z -> 2 z - 1 at fixed azimuth (the upper hemisphere onto the sphere, the
// horizon onto the pole z = -1). cap_to_sphere: the cap 1 - cos < cap about
// +z onto the sphere, 1 - cos -> 2 (1 - cos) / cap. Both move a direction
// along its meridian: set its z and rescale x, y.
Vec3 with_z(Vec3 w, double z) {
  const double r_old = std::sqrt(std::max(0.0, 1.0 - double(w.z) * w.z));
  const double r_new = std::sqrt(std::max(0.0, 1.0 - z * z));
  // At a pole the azimuth is arbitrary, but the direction must stay unit.
  if (!(r_old > 0.0)) return Vec3(float(r_new), 0.0f, float(z));
  return Vec3(float(w.x * r_new / r_old), float(w.y * r_new / r_old), float(z));
}

}  // namespace

Chi2Result chi2_bsdf_zoomed(const Bsdf& bsdf, Vec3 wo, Vec3 axis, double cap_angle, const Chi2Options& options) {
  // The upper hemisphere first goes onto the sphere, so the horizon, where
  // every BRDF's density jumps to zero, is a single point (the pole) and no
  // longer cuts through cells (where Simpson's rule would misjudge the jump);
  // then the cap about the (mapped) axis is zoomed onto the sphere. The maps
  // collapse a circle into a pole, where the density depends on the
  // azimuth of approach; a fixed generic rotation at the end moves those
  // points off the grid's poles and edges, so the quadrature of every cell
  // sees a bounded function sampled away from its singular point.
  const Vec3 a = glm::normalize(axis);
  const Vec3 mapped_axis = with_z(a, 2.0 * a.z - 1.0);
  const Frame f = Frame::from_normal(glm::normalize(mapped_axis));
  const Frame rot = Frame::from_normal(glm::normalize(Vec3(0.31f, -0.47f, 0.83f)));
  const double cap = cap_angle >= M_PI ? 2.0 : 1.0 - std::cos(cap_angle);
  // The density is steep near the collapsed points: the callers raise
  // `sub` (64 Simpson steps per cell side for grazing lobes; 16 are not
  // enough for a Blinn-Phong lobe at 85 degrees).
  const Chi2Options& o = options;
  return chi2_test(
      [&](Vec2 u, float u_lobe) -> std::optional<Vec3> {
        const auto s = bsdf.sample(wo, u_lobe, u);
        if (!s || !(s->wi.z > 0.0f)) return std::nullopt;
        const Vec3 h = with_z(s->wi, 2.0 * double(s->wi.z) - 1.0);
        const Vec3 l = f.to_local(h);
        const double x = 1.0 - double(l.z);
        if (x >= cap) return std::nullopt;
        return rot.to_world(with_z(l, 1.0 - 2.0 * x / cap));
      },
      [&](Vec3 w) {
        const Vec3 l = rot.to_local(w);
        const Vec3 h = f.to_world(with_z(l, 1.0 - (1.0 - double(l.z)) * 0.5 * cap));
        const Vec3 wi = with_z(h, (double(h.z) + 1.0) * 0.5);
        return double(bsdf.pdf(wo, wi)) * 0.5 * (cap * 0.5);
      },
      o);
}

Chi2Result chi2_bsdf(const Bsdf& bsdf, Vec3 wo, const Chi2Options& options) {
  return chi2_bsdf_zoomed(bsdf, wo, Vec3(0.0f, 0.0f, 1.0f), M_PI, options);
}

void expect_reciprocal(const Bsdf& bsdf, uint32_t salt) {
  for (int i = 0; i < 500; ++i) {
    const uint64_t h = hash_values(uint64_t(i), salt), k = hash_values(uint64_t(i), salt + 1);
    const Vec3 wo = direction_deg(89.0 * bits_to_unit_float(uint32_t(h)), 360.0 * bits_to_unit_float(uint32_t(h >> 32)));
    const Vec3 wi = direction_deg(89.0 * bits_to_unit_float(uint32_t(k)), 360.0 * bits_to_unit_float(uint32_t(k >> 32)));
    const Rgb a = bsdf.eval(wo, wi), b = bsdf.eval(wi, wo);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(a[c], b[c], 1e-5f * a[c]) << bsdf.name() << " pair " << i;
  }
}

void expect_phong_lobe_chi2(const std::function<std::unique_ptr<Bsdf>(PhongVariant, float)>& make) {
  struct Case {
    PhongVariant variant;
    float p;
    double angle;
  };
  std::vector<Case> cases;
  for (float p : {1.0f, 10.0f, 100.0f}) {
    for (double a : {0.0, 30.0, 60.0, 85.0}) cases.push_back({PhongVariant::Normalized, p, a});
  }
  for (PhongVariant v : {PhongVariant::Classic, PhongVariant::Modified}) {
    for (double a : {30.0, 85.0}) cases.push_back({v, 10.0f, a});
  }
  Chi2Options o;
  o.tests = int(cases.size());
  for (const Case& c : cases) {
    const std::unique_ptr<Bsdf> bsdf = make(c.variant, c.p);
    o.sub = c.angle >= 80.0 ? 64 : 24;
    const auto r = chi2_bsdf(*bsdf, direction_deg(c.angle, 20.0), o);
    EXPECT_TRUE(r.passed) << bsdf->name() << " p " << c.p << " at " << c.angle << " deg: " << r.report;
  }
}

void expect_sample_consistent(const Bsdf& bsdf, Vec3 wo, int count) {
  // Pointwise: each sample reports the pdf() and eval() of its direction.
  int valid = 0;
  double mean = 0.0, m2 = 0.0;
  for (int i = 0; i < count; ++i) {
    const uint64_t h = hash_values(uint64_t(i), uint64_t(11));
    const Vec2 u(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32)));
    const float u_lobe = bits_to_unit_float(uint32_t(hash_values(uint64_t(i), uint64_t(12))));
    const auto s = bsdf.sample(wo, u_lobe, u);
    double x = 0.0;
    if (s) {
      ++valid;
      ASSERT_GT(s->wi.z, 0.0f);
      ASSERT_NEAR(glm::length(s->wi), 1.0f, 1e-4f);
      ASSERT_GT(s->pdf, 0.0f);
      const float p = bsdf.pdf(wo, s->wi);
      ASSERT_NEAR(s->pdf, p, 1e-4f * p) << bsdf.name() << " sample " << i;
      const Rgb f = bsdf.eval(wo, s->wi);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(s->f[c], f[c], 1e-4f * std::abs(f[c]) + 1e-12f) << bsdf.name();
      x = double(s->f.x + s->f.y + s->f.z) * s->wi.z / s->pdf;
    }
    const double d = x - mean;
    mean += d / (i + 1);
    m2 += d * (x - mean);
  }
  EXPECT_GT(valid, count / 4) << bsdf.name();

  // Independent of pdf(): the samples' E[f cos / pdf] (channels summed) is
  // the directional albedo only if the pdf is the density the samples are
  // drawn from, and the albedo comes from a quadrature of f cos alone. The
  // quadrature's error is estimated from the same rule at half resolution,
  // with a floor of float precision; it adds to the Monte Carlo error.
  const Vec3 mirror(-wo.x, -wo.y, wo.z);
  const auto f_cos = [&](Vec3 wi) {
    if (!(wi.z > 0.0f)) return 0.0;
    const Rgb f = bsdf.eval(wo, wi);
    return double(f.x + f.y + f.z) * wi.z;
  };
  // Near grazing the horizon cuts every ring of the rule about the mirror
  // direction: it needs the finer azimuth there.
  const int n_phi = wo.z < 0.2f ? 512 : 128;
  const double albedo = integrate_sphere(f_cos, mirror, 512, n_phi);
  const double coarse = integrate_sphere(f_cos, mirror, 256, n_phi / 2);
  const double quadrature_error = std::max(std::abs(albedo - coarse), 1e-5 * albedo);
  const double stderr_ = count > 1 ? std::sqrt(m2 / (double(count) * (count - 1))) : 0.0;
  const double z = (mean - albedo) / std::sqrt(stderr_ * stderr_ + quadrature_error * quadrature_error);
  const double p = student_t_two_sided_p(z, count - 1);
  EXPECT_GT(p, 1e-4) << bsdf.name() << " at wo.z " << wo.z << ": E[f cos / pdf] = " << mean << " +- " << stderr_
                     << " but the quadrature of f cos gives " << albedo << " +- " << quadrature_error << " (z " << z
                     << ")";
}

Estimate sampled_albedo(const Bsdf& bsdf, Vec3 wo, size_t n, int channel, uint64_t seed) {
  return estimate_of(
      [&](size_t i) {
        const uint64_t h = hash_values(uint64_t(i), seed);
        const Vec2 u(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32)));
        const float u_lobe = bits_to_unit_float(uint32_t(hash_values(uint64_t(i), seed, 5u)));
        const auto s = bsdf.sample(wo, u_lobe, u);
        if (!s) return 0.0;
        return double(s->f[channel]) * s->wi.z / s->pdf;
      },
      n);
}

}  // namespace radiant::test

#include "support/scene_support.h"

#include <cstdio>

namespace radiant::test {

Scene tilted_quad_scene(const std::string& material, const std::string& lights, double tilt_deg) {
  const double b = tilt_deg * M_PI / 180.0, h = 1e-3;  // half size of the quad
  char buf[4096];
  std::snprintf(buf, sizeof buf, R"({
    "camera": {"type": "orthographic", "position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0],
               "height": 1e-20, "resolution": [1, 1]},
    "materials": {"m": %s},
    "shapes": [{"type": "quad", "corner": [%.12g, %.12g, %.12g], "edge_u": [%.12g, 0, %.12g],
                "edge_v": [0, %.12g, 0], "material": "m"}],
    "lights": [%s]})",
                material.c_str(), -h * std::cos(b), -h, h * std::sin(b), 2 * h * std::cos(b), -2 * h * std::sin(b),
                2 * h, lights.c_str());
  return scene_from_json(buf);
}

Scene tilted_quad_scene(const std::string& material, Vec3d l) {
  char light[512];
  std::snprintf(light, sizeof light, R"({"type": "point", "position": [%.12g, %.12g, %.12g], "intensity": 1})",
                2.0 * l.x, 2.0 * l.y, 2.0 * l.z);
  return tilted_quad_scene(material, light, 35.0);
}

Vec3d rotate(Vec3d v, Vec3d k, double a) {
  return v * std::cos(a) + glm::cross(k, v) * std::sin(a) + k * glm::dot(k, v) * (1.0 - std::cos(a));
}

}  // namespace radiant::test

namespace radiant::test {

namespace {

RenderOptions furnace_options(int spp, Estimator estimator) {
  RenderOptions o;
  o.spp = spp;
  o.estimator = estimator;
  o.sampler = SamplerType::Independent;
  o.seed = 5;
  o.threads = 1;
  o.quiet = true;
  return o;
}

// Forwards to a BSDF owned elsewhere.
class BorrowedBsdf final : public Bsdf {
 public:
  explicit BorrowedBsdf(const Bsdf& b) : m_b(b) {}
  Rgb eval(Vec3 wo, Vec3 wi) const override { return m_b.eval(wo, wi); }
  std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const override { return m_b.sample(wo, u_lobe, u); }
  float pdf(Vec3 wo, Vec3 wi) const override { return m_b.pdf(wo, wi); }
  Rgb diffuse_albedo() const override { return m_b.diffuse_albedo(); }
  std::string name() const override { return m_b.name(); }

 private:
  const Bsdf& m_b;
};

}  // namespace

Estimate white_furnace(const std::string& material, double view_deg, int spp, Estimator estimator, int channel) {
  const Scene scene = tilted_quad_scene(material, R"({"type": "environment", "radiance": 1})", view_deg);
  return render_pixel(scene, furnace_options(spp, estimator), 0, 0, channel);
}

Estimate white_furnace(const Bsdf& bsdf, double view_deg, int spp, Estimator estimator) {
  Scene scene = tilted_quad_scene(R"({"type": "lambert"})", R"({"type": "environment", "radiance": 1})", view_deg);
  scene.bsdfs.at(0) = std::make_unique<BorrowedBsdf>(bsdf);
  return render_pixel(scene, furnace_options(spp, estimator));
}

}  // namespace radiant::test

#include <radiant/render.h>

namespace radiant::test {

Image highlight_image(const std::string& material, const std::string& shape_extra) {
  const Scene scene = scene_from_json(R"({
    "camera": {"position": [0, 0, 5], "look_at": [0, 0, 0], "fov_y": 15, "resolution": [64, 64]},
    "materials": {"m": )" + material + R"(},
    "shapes": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m")" + shape_extra + R"(}],
    "lights": [{"type": "point", "position": [0, 0, 5], "intensity": 10}]})");
  RenderOptions o;
  o.spp = 4;
  o.threads = 2;
  o.quiet = true;
  return render(scene, o, {});
}

std::pair<int, int> highlight_extent(const Image& im) {
  int px = 0, py = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (im.at(0, x, y) > im.at(0, px, py)) px = x, py = y;
  const float half = 0.5f * im.at(0, px, py);
  int wx = 0, wy = 0;
  for (int x = 0; x < im.width; ++x) wx += im.at(0, x, py) >= half;
  for (int y = 0; y < im.height; ++y) wy += im.at(0, px, y) >= half;
  return {wx, wy};
}

}  // namespace radiant::test
