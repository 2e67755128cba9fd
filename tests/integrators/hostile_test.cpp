// The hostile scenes (scenes/hostile/, docs/robustness.md): every pixel of
// every render is finite and no sample was non-finite (the header's
// nonfinite_samples is 0), and where a closed form exists the render matches
// it within a t-test built from the measured standard error (fixed seeds).
// Closed forms are checked at "probes": the scene's camera replaced by a 1x1
// orthographic one of tiny footprint aimed at one receiver point, so that
// one pixel is one shading point.
#include "bsdfs/ashikhmin_shirley.h"
#include "tools/image_metrics.h"

#include <radiant/render.h>
#include <radiant/scene_file.h>
#include <radiant/scene_loader.h>

#include <gtest/gtest.h>

#include "integrators/estimator_support.h"
#include "support/closed_forms.h"

#include <cmath>
#include <cstdio>

namespace radiant::test {
namespace {

using DVec3 = glm::dvec3;

constexpr double kRho = 0.7;  // the hostile scenes' Lambert albedo
// |z| above this fails: a two-sided t-test at about 1e-4 significance (the
// images have many pixels, so the statistic is close to normal).
constexpr double kZ = 4.0;

Scene hostile(const std::string& name) {
  return load_scene(std::string(RADIANT_SOURCE_DIR) + "/scenes/hostile/" + name + ".json");
}

double deg(double d) { return d * M_PI / 180.0; }

// Every value of every channel finite, and the render loop saw no
// non-finite sample.
void expect_clean(const Image& image, const std::string& what) {
  EXPECT_EQ(image.metadata.at("nonfinite_samples"), "0") << what;
  size_t bad = 0;
  for (const auto& plane : image.planes)
    for (float v : plane) bad += !std::isfinite(v);
  EXPECT_EQ(bad, 0u) << what << ": non-finite pixel values";
}

// The slow variant runs every check with this many times the samples.
int g_spp_scale = 1;

RenderOptions options(Estimator e, int spp, uint64_t seed = 11) {
  return estimator_options(e, spp * g_spp_scale, SamplerType::Independent, seed);
}

// Renders the scene's own camera with every estimator: all clean. With a
// reference image (the analytic mode, same camera samples), the image means
// of `checked` estimators agree with it within |z| < kZ.
void check_images(const Scene& scene, const std::string& name, int spp, const Image* reference,
                  std::initializer_list<Estimator> checked) {
  for (Estimator e : kUnbiasedEstimators) {
    const Image image = render(scene, options(e, spp), {"stderr"});
    expect_clean(image, name + " " + to_string(e));
    if (!reference || std::find(checked.begin(), checked.end(), e) == checked.end()) continue;
    const BiasResult b = image_bias(image, *reference);
    std::printf("  %-26s %-10s image mean %.6g, analytic %.6g, z %+.2f\n", name.c_str(), to_string(e).c_str(),
                b.mean_a, b.mean_b, b.z);
    EXPECT_LT(std::abs(b.z), kZ) << name << " " << to_string(e) << ": mean " << b.mean_a << " against analytic "
                                 << b.mean_b << " (stderr " << b.stderr_ << ")";
  }
}

Image analytic_image(const Scene& scene, int spp) {
  const Image image = render(scene, options(Estimator::Analytic, spp), {"stderr"});
  expect_clean(image, "analytic");
  return image;
}

// Replaces the camera by a 1x1 orthographic one `distance` from `target`
// along `towards_camera`, `footprint` metres high.
void aim_probe(Scene& scene, DVec3 target, DVec3 towards_camera, double footprint, double distance = 3.0) {
  const DVec3 d = glm::normalize(towards_camera);
  CameraDesc c;
  c.projection = Projection::Orthographic;
  c.position = Vec3(target + distance * d);
  c.look_at = Vec3(target);
  c.up = std::abs(d.y) > 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
  c.height = static_cast<float>(footprint);
  c.width_px = c.height_px = 1;
  scene.camera = Camera(c);
}

// The probe's estimate with estimator e against `expected`: the t-test of
// render_t_test (zero-variance estimates must match to 1e-5 relative), or,
// with `float_floor` > 0, a normal test whose spread also includes that
// relative float-precision floor.
void expect_probe(const Scene& scene, Estimator e, int spp, double expected, const std::string& what,
                  double float_floor = 0.0) {
  const Estimate est = render_estimate(scene, options(e, spp));
  const double spread = std::sqrt(est.stderr_ * est.stderr_ + (float_floor * expected) * (float_floor * expected));
  const double z = spread > 0.0 ? (est.mean - expected) / spread : 0.0;
  std::printf("  %-40s %-10s %.7g expected %.7g (relative %+.2e, stderr %.1e, z %+.2f)\n", what.c_str(),
              to_string(e).c_str(), est.mean, expected, expected != 0.0 ? est.mean / expected - 1.0 : est.mean,
              est.stderr_, z);
  if (float_floor > 0.0) {
    EXPECT_LT(std::abs(z), kZ) << what << " " << to_string(e) << ": " << est.mean << " against " << expected;
  } else {
    const TTestResult t = render_t_test(est, expected, 1e-4);
    EXPECT_TRUE(t.passed) << what << " " << to_string(e) << ": " << t.report;
  }
}

DVec3 reflect_d(DVec3 w, DVec3 n) { return 2.0 * glm::dot(n, w) * n - w; }

// w rotated by angle a towards (or, for negative a, away from) n, in their plane.
DVec3 rotate_towards(DVec3 w, DVec3 n, double a) {
  const DVec3 axis = glm::normalize(glm::cross(w, n));
  return w * std::cos(a) + glm::cross(axis, w) * std::sin(a) + axis * glm::dot(axis, w) * (1.0 - std::cos(a));
}

// Lambert irradiance of a sphere light seen from floor point p (normal +y).
double sphere_on_floor(double L, double R, DVec3 c, DVec3 p) {
  const DVec3 d = c - p;
  const double dist = glm::length(d);
  return sphere_irradiance(L, R, dist, std::acos(d.y / dist));
}

// A delta light that gives nothing: stands in for a light of a built scene
// (keeping the other lights' indices).
class NoLight final : public Light {
 public:
  std::optional<LightSample> sample_li(const ShadingPoint&, Vec2, LightStrategy) const override { return std::nullopt; }
  float pdf_li(const ShadingPoint&, Vec3, const LightHit&, LightStrategy) const override { return 0.0f; }
  bool is_delta() const override { return true; }
  float power() const override { return 0.0f; }
  std::string name() const override { return "none"; }
};

const Estimator kLightEstimators[] = {Estimator::Light, Estimator::LightArea, Estimator::Mis};

// ---------------------------------------------------------------------------

void TinySphereLightIsThePointLight() {
  // (The analytic mode has no Phong-under-sphere form: the probes check.)
  Scene scene = hostile("tiny_sphere_light");
  check_images(scene, "tiny_sphere_light", 16, nullptr, {});
  const DVec3 c(0.3, 1.5, 0.2);
  const double I = 2.0;
  {
    // Lambert: (rho / pi) I cos / d^2 at any radius (fully above the horizon).
    const DVec3 p(-0.5, 0.0, 0.1), l = c - p;
    const double expected = kRho / M_PI * I * (l.y / glm::length(l)) / glm::dot(l, l);
    aim_probe(scene, p, {0.2, 1.0, 0.1}, 1e-3);
    for (Estimator e : kLightEstimators) expect_probe(scene, e, 64, expected, "tiny sphere, lambert");
  }
  {
    // Phong 30, viewed 6 degrees off the mirror direction: a radius of 1e-6
    // blurs the lobe by ~1e-12 relative.
    const DVec3 p(0.5, 0.0, -0.2), l = glm::normalize(c - p), n(0, 1, 0);
    const double d2 = glm::dot(c - p, c - p), a = deg(6);
    const DVec3 v = rotate_towards(reflect_d(l, n), n, a);
    const double expected = I / d2 * l.y * (0.2 / M_PI + 0.6 * 32.0 / (2 * M_PI) * std::pow(std::cos(a), 30));
    aim_probe(scene, p, v, 1e-5);
    for (Estimator e : kLightEstimators) expect_probe(scene, e, 64, expected, "tiny sphere, phong 30", 1e-5);
  }
}

void FarSphereLightsMatchTheClosedForm() {
  Scene scene = hostile("far_sphere_lights");
  const Image reference = analytic_image(scene, 16);
  check_images(scene, "far_sphere_lights", 16, &reference, {Estimator::Light, Estimator::LightArea, Estimator::Mis});
  // Both centres are 1e6 from the origin.
  const double E = sphere_irradiance(1.0 / (M_PI * 1e-6), 1000.0, 1e6, deg(30)) +
                   sphere_irradiance(1e12 / M_PI, 1.0, 1e6, deg(50));
  aim_probe(scene, {0, 0, 0}, {0.1, 1.0, 0.2}, 1e-3);
  for (Estimator e : kLightEstimators) expect_probe(scene, e, 64, kRho / M_PI * E, "far spheres, lambert");
}

// The probes look from a clear direction: above the floor, grazing along +x
// from 1 cm away (the wedge between a touching sphere and the floor is
// thin); for a cutting sphere from below (the floor's underside faces -y and
// sees the part of the sphere below the floor), or, for points the sphere
// encloses, from inside it.
void check_sphere_on_floor(const std::string& name, double cy, std::initializer_list<double> xs, bool from_below) {
  Scene scene = hostile(name);
  const Image reference = analytic_image(scene, 16);
  check_images(scene, name, 16, &reference, {Estimator::Light, Estimator::LightArea, Estimator::Mis, Estimator::Bsdf});
  const DVec3 c(0, cy, 0);
  for (double x : xs) {
    const DVec3 p(x, 0.0, 0.0);
    double expected = 0.0;
    if (glm::length(c - p) > 0.5) {
      // The underside: mirror the sphere through the floor plane.
      expected = kRho / M_PI * sphere_on_floor(1.0, 0.5, from_below ? DVec3(0, -cy, 0) : c, p);
    }
    if (!from_below) {
      aim_probe(scene, p, {1.0, 0.02, 0.0}, 1e-5, 0.01);
    } else if (expected > 0.0) {
      aim_probe(scene, p, {0.3, -1.0, 0.4}, 1e-4);
    } else {
      aim_probe(scene, p, {0.0, 1.0, 0.1}, 1e-4, 0.05);  // inside the sphere, which encloses p
    }
    for (Estimator e : {Estimator::Light, Estimator::LightArea, Estimator::Mis, Estimator::Bsdf}) {
      // BSDF sampling sees the sphere (nearly) everywhere: enough samples
      // for a few to escape.
      expect_probe(scene, e, e == Estimator::Bsdf ? 4096 : 256, expected, name + " x " + std::to_string(x));
    }
  }
}

void SphereLightTouchingTheFloor() {
  // At x = 0.02 the sphere is 4e-4 above the floor (four ray offsets).
  check_sphere_on_floor("sphere_touching_floor", 0.5, {0.02, 0.05, 0.3, 1.0}, false);
}

void SphereLightCuttingTheFloor() {
  // The circle of intersection has radius sqrt(0.25 - 0.04) = 0.458; seen
  // from above the sphere is in the way, so from below.
  check_sphere_on_floor("sphere_cutting_floor", 0.2, {0.3, 0.4582, 0.47, 0.6, 1.2}, true);
}

void check_quad_on_floor(const std::string& name, DVec3 corner, DVec3 eu, DVec3 ev, double z_edge) {
  Scene scene = hostile(name);
  const Image reference = analytic_image(scene, 16);
  check_images(scene, name, 16, &reference, {Estimator::Light, Estimator::LightArea, Estimator::Mis, Estimator::Bsdf});
  const std::vector<DVec3> quad = {corner, corner + eu, corner + eu + ev, corner + ev};
  for (double dz : {1e-4, 1e-2, 0.5}) {
    const DVec3 p(0.1, 0.0, z_edge + dz);
    const double expected = kRho / M_PI * polygon_irradiance(2.0, quad, p, {0, 1, 0});
    aim_probe(scene, p, {0.1, 1.0, 1.0}, 1e-6, 0.05);
    for (Estimator e : {Estimator::Light, Estimator::LightArea, Estimator::Mis, Estimator::Bsdf}) {
      // Uniform area sampling's variance grows like 1/dz^2 next to the
      // light: too heavy-tailed for a t-test at 256 samples.
      if (e == Estimator::LightArea && dz < 0.1) continue;
      expect_probe(scene, e, 256, expected, name + " dz " + std::to_string(dz));
    }
  }
}

void QuadLightTouchingTheFloor() {
  check_quad_on_floor("quad_touching_floor", {-0.5, 0.0, -0.5}, {1, 0, 0}, {0, 0.8, -0.3}, -0.5);
}

void QuadLightCuttingTheFloor() {
  check_quad_on_floor("quad_cutting_floor", {-0.5, -0.3, -0.6}, {1, 0, 0}, {0, 0.9, 0.3}, -0.5);
}

void CameraInsideASphereLightSeesNothing() {
  // The sphere emits outwards only and hides the floor and the other light.
  const Scene scene = hostile("camera_inside_sphere_light");
  for (Estimator e : kUnbiasedEstimators) {
    const Image image = render(scene, options(e, 8), {"stderr"});
    expect_clean(image, to_string(e));
    double max_value = 0.0;
    for (int c = 0; c < 3; ++c)
      for (float v : image.planes[c]) max_value = std::max(max_value, double(std::abs(v)));
    EXPECT_EQ(max_value, 0.0) << to_string(e);
  }
}

// Phong and Blinn-Phong of exponent 1e5 under a point light: the closed form
// at views where the lobe is at half its peak. Float directions carry ~1e-7
// of error, and the lobe's value moves by p sin(alpha) d(alpha) ~ 4e-5
// relative for that: the tolerance floor is 2e-4 relative.
void Exponent1e5UnderAPointLightIsExact() {
  Scene scene = hostile("phong_1e5_point");
  check_images(scene, "phong_1e5_point", 4, nullptr, {});
  const double p = 1e5, I = 2.0, kd = 0.2, ks = 0.6;
  const DVec3 c(0.2, 1.5, 0.1), n(0, 1, 0);
  const double half = std::acos(std::pow(0.5, 1.0 / p));  // cos^p = 1/2
  {
    const DVec3 x(-0.5, 0.0, 0.0), l = glm::normalize(c - x);
    const DVec3 v = rotate_towards(reflect_d(l, n), n, half);
    const double cos_a = glm::dot(reflect_d(l, n), v);
    const double expected = I / glm::dot(c - x, c - x) * l.y * (kd / M_PI + ks * (p + 2) / (2 * M_PI) * std::pow(cos_a, p));
    aim_probe(scene, x, v, 1e-7);
    for (Estimator e : {Estimator::Light, Estimator::Mis}) expect_probe(scene, e, 4, expected, "phong 1e5, point", 2e-4);
  }
  {
    // Blinn-Phong: the half vector `half` from the normal, v its reflection of l.
    const DVec3 x(0.5, 0.0, 0.0), l = glm::normalize(c - x);
    const DVec3 h = std::cos(half) * n + std::sin(half) * glm::normalize(DVec3(l.x, 0.0, l.z));
    const DVec3 v = reflect_d(l, h);
    const double expected =
        I / glm::dot(c - x, c - x) * l.y * (kd / M_PI + ks * (p + 8) / (8 * M_PI) * std::pow(h.y, p));
    aim_probe(scene, x, v, 1e-7);
    for (Estimator e : {Estimator::Light, Estimator::Mis}) expect_probe(scene, e, 4, expected, "blinn-phong 1e5, point", 2e-4);
  }
}

// Ashikhmin-Shirley's lobe at nu = nv = 1e5 (specular 1, so the Fresnel
// term is 1) against its formula in double, where (n.h)^e = 1/2: the float
// pow(n.h, e) it had was 0.4% off there, like Blinn-Phong's.
TEST(Hostile, AshikhminShirleyExponent1e5IsExact) {
  const double e = 1e5;
  const AshikhminShirley as(Rgb(0.0f), Rgb(1.0f), 1e5f, 1e5f);
  const double half = std::acos(std::pow(0.5, 1.0 / e));
  const DVec3 l = glm::normalize(DVec3(0.3, 0.1, 1.0));  // local frame, normal +z
  const DVec3 h(std::sin(half) * std::cos(0.4), std::sin(half) * std::sin(0.4), std::cos(half));
  const DVec3 v = 2.0 * glm::dot(h, l) * h - l;
  const double k = glm::dot(v, h);
  const double expected = (e + 1) / (8 * M_PI) * std::pow(h.z, e) / (k * std::max(v.z, l.z));
  const double got = as.eval_specular(Vec3(v), Vec3(l)).x;
  std::printf("  ashikhmin-shirley 1e5: %.7g expected %.7g (relative %+.2e)\n", got, expected, got / expected - 1);
  EXPECT_NEAR(got / expected, 1.0, 2e-4);
}

// Exponent 1e5 under a 4 x 4 quad light that covers the whole lobe: the
// specular part is L times the lobe's directional albedo (normalized Phong:
// CLOSED_FORMS.md's a_p; Blinn-Phong at normal incidence: its exact
// normalization against the (p+8)/(8 pi) one), the diffuse part Lambert's
// formula.
void Exponent1e5UnderAnAreaLight() {
  Scene scene = hostile("phong_1e5_area");
  check_images(scene, "phong_1e5_area", 8, nullptr, {});
  const int p = 100000;
  const double kd = 0.2, ks = 0.6;
  const std::vector<DVec3> quad = {{-2, 1, -2}, {2, 1, -2}, {2, 1, 2}, {-2, 1, 2}};
  {
    const DVec3 x(-0.5, 0.0, 0.0);
    const double expected =
        kd / M_PI * polygon_irradiance(1.0, quad, x, {0, 1, 0}) + ks * normalized_phong_albedo(p, deg(30));
    aim_probe(scene, x, {-std::sin(deg(30)), std::cos(deg(30)), 0.0}, 1e-3, 0.5);
    for (Estimator e : {Estimator::Bsdf, Estimator::Mis}) expect_probe(scene, e, 1024, expected, "phong 1e5, quad");
  }
  {
    const DVec3 x(0.5, 0.0, 0.3);
    const double pd = p;
    const double expected = kd / M_PI * polygon_irradiance(1.0, quad, x, {0, 1, 0}) +
                            ks * (pd + 8) * pd / ((pd + 2) * (pd + 4));
    aim_probe(scene, x, {0, 1, 0}, 1e-3, 0.5);
    for (Estimator e : {Estimator::Bsdf, Estimator::Mis}) expect_probe(scene, e, 1024, expected, "blinn-phong 1e5, quad");
  }
}

void GrazingAt89_99Degrees() {
  Scene scene = hostile("grazing_89_99");
  const Image reference = analytic_image(scene, 16);
  check_images(scene, "grazing_89_99", 16, &reference, {Estimator::Light, Estimator::LightArea, Estimator::Mis});
  const double g = deg(89.99), a = deg(20);
  const DVec3 wl(std::sin(g), std::cos(g), 0.0);  // towards the directional light
  const DVec3 view(std::sin(g) * std::cos(deg(170)), std::cos(g), std::sin(g) * std::sin(deg(170)));
  const DVec3 c(2 * std::sin(g) * std::cos(a), 2 * std::cos(g), 2 * std::sin(g) * std::sin(a));
  const DVec3 eu(-0.2 * std::sin(a), 0.0, 0.2 * std::cos(a)), ev(0.0, 0.2, 0.0), corner = c - 0.5 * eu - 0.5 * ev;
  const std::vector<DVec3> quad = {corner, corner + eu, corner + eu + ev, corner + ev};
  {
    const DVec3 x(-0.05, 0.0, 0.0);
    const double E = 1000.0 * std::cos(g) + polygon_irradiance(50.0, quad, x, {0, 1, 0});
    aim_probe(scene, x, view, 1e-6);
    for (Estimator e : kLightEstimators) expect_probe(scene, e, 256, kRho / M_PI * E, "grazing, lambert", 1e-5);
  }
  {
    // Phong 30: the directional part in closed form, the quad's from the
    // analytic mode (Arvo's moments) at the same probe.
    const DVec3 x(0.05, 0.0, 0.0);
    const double cos_a = glm::dot(reflect_d(wl, {0, 1, 0}), glm::normalize(view));
    const double directional =
        1000.0 * std::cos(g) * (0.2 / M_PI + 0.6 * 32.0 / (2 * M_PI) * std::pow(std::max(cos_a, 0.0), 30));
    aim_probe(scene, x, view, 1e-6);
    Scene quad_only = hostile("grazing_89_99");
    quad_only.lights[0] = std::make_unique<NoLight>();  // instead of the directional light
    quad_only.camera = scene.camera;
    const Estimate area = render_estimate(quad_only, options(Estimator::Analytic, 16));
    for (Estimator e : kLightEstimators) {
      expect_probe(scene, e, 256, directional + area.mean, "grazing, phong 30", 1e-5);
    }
  }
}

void DegenerateAndSliverTriangles() {
  Scene scene = hostile("degenerate_triangles");
  const Image reference = analytic_image(scene, 16);
  check_images(scene, "degenerate_triangles", 16, &reference,
               {Estimator::Light, Estimator::LightArea, Estimator::Mis, Estimator::Bsdf});
  const std::vector<DVec3> square = {{-0.3, 1, -0.3}, {0.3, 1, -0.3}, {0.3, 1, 0.3}, {-0.3, 1, 0.3}};
  for (DVec3 x : {DVec3(0, 0, 0), DVec3(-0.4, 0, 1e-7), DVec3(0.5, 0, -0.35)}) {
    const double expected = kRho / M_PI * polygon_irradiance(2.0, square, x, {0, 1, 0});
    aim_probe(scene, x, {0.1, 1.0, 0.2}, 1e-3, 0.5);  // below the light
    for (Estimator e : {Estimator::Light, Estimator::LightArea, Estimator::Mis, Estimator::Bsdf}) {
      expect_probe(scene, e, 256, expected, "degenerate, x " + std::to_string(x.x));
    }
  }
}

void ZeroFlippedAndBentObjNormals() {
  Scene scene = hostile("obj_normals");
  check_images(scene, "obj_normals", 4, nullptr, {});
  const DVec3 c(0.3, 1.2, 0.4), up(0, 1, 0);
  const double I = 3.0;
  struct Probe {
    DVec3 x, ns;  // the shading normal the renderer must use (flipped towards ng)
    const char* what;
  };
  const double s60 = std::sin(deg(60)), c60 = std::cos(deg(60));
  const Probe probes[] = {
      {{-1.0, 0, -0.75}, up, "vn 0 0 0"},
      {{0.0, 0, -0.75}, up, "flipped normals"},
      {{0.6, 0, -0.75}, {s60, c60, 0}, "ns 60 degrees, lit"},
      {{1.4, 0, -0.75}, {s60, c60, 0}, "ns 60 degrees, light below ns"},
      {{1.2, 0, 0.75}, {-s60, c60, 0}, "ns 120 degrees (flipped)"},
      {{-1.2, 0, 0.75}, {-s60, c60, 0}, "ns 120 degrees (flipped), view"},
  };
  for (const Probe& pr : probes) {
    const DVec3 d = c - pr.x, l = glm::normalize(d);
    const DVec3 view = glm::normalize(DVec3(0.05, 1.0, 0.1));
    const bool lit = glm::dot(l, up) > 0 && glm::dot(l, pr.ns) > 0 && glm::dot(view, pr.ns) > 0;
    const double expected = lit ? kRho / M_PI * I * glm::dot(l, pr.ns) / glm::dot(d, d) : 0.0;
    aim_probe(scene, pr.x, view, 1e-7);
    expect_probe(scene, Estimator::Mis, 16, expected, pr.what, 1e-5);
  }
}

// The same scene at the origin and translated by (1e5, 1e5, 1e5): same
// image (t-test on the mean, and at most one pixel off by more than 5
// standard errors and 10%: self-shadowing shows as dark speckles, leaks as
// bright ones), and a floor point the occluder hides from every light is
// exactly 0 in both.
void FarFromTheOriginMatchesTheOrigin() {
  const Scene near_scene = hostile("at_origin");
  const Scene far_scene = hostile("far_from_origin");
  // Unshadowed, BSDF rays step from emitter to emitter along the ray: each
  // step must clear the hit's round-off too.
  const std::pair<Estimator, bool> runs[] = {
      {Estimator::Mis, true}, {Estimator::Light, true}, {Estimator::Bsdf, true}, {Estimator::Mis, false}};
  for (const auto& [e, shadows] : runs) {
    RenderOptions o = options(e, 64);
    o.shadows = shadows;
    const Image a = render(near_scene, o, {"stderr"});
    const Image b = render(far_scene, o, {"stderr"});
    expect_clean(a, "at_origin");
    expect_clean(b, "far_from_origin");
    const BiasResult bias = image_bias(b, a);
    int outliers = 0;
    const int se = a.channel("stderr.R");
    for (size_t i = 0; i < a.planes[0].size(); ++i) {
      const double s = std::hypot(a.planes[se][i], b.planes[se][i]);
      // Geometry at 1e5 is resolved to 7.8 mm (a float ulp): shadow edges
      // move by a few percent of a pixel's footprint. Speckles and leaks
      // are larger than 10%.
      const double d = std::abs(a.planes[0][i] - b.planes[0][i]);
      const bool out = d > 5.0 * s && d > 0.1 * std::max(a.planes[0][i], b.planes[0][i]);
      if (out) std::printf("    pixel %zu,%zu: %g vs %g (stderr %g %g)\n", i % a.width, i / a.width, a.planes[0][i], b.planes[0][i], a.planes[se][i], b.planes[se][i]);
      outliers += out;
    }
    std::printf("  far from origin %-10s shadows %-3s mean %.6g at origin %.6g, z %+.2f, %d pixels beyond 5 sigma and 10%%\n",
                to_string(e).c_str(), shadows ? "on" : "off", bias.mean_a, bias.mean_b, bias.z, outliers);
    EXPECT_LT(std::abs(bias.z), kZ) << to_string(e) << " shadows " << shadows;
    EXPECT_LE(outliers, 1) << to_string(e) << " shadows " << shadows;
  }
  const double off = 1e5;
  for (double shift : {0.0, off}) {
    Scene scene = hostile(shift == 0.0 ? "at_origin" : "far_from_origin");
    aim_probe(scene, DVec3(-0.9, 0.0, -0.2) + shift, {0.0, 1.0, 0.3}, 1e-3, 0.1);  // under the occluder
    for (Estimator e : {Estimator::Mis, Estimator::LightArea}) {
      expect_probe(scene, e, 64, 0.0, shift == 0.0 ? "in the shadow, at origin" : "in the shadow, far");
    }
  }
}

// ---------------------------------------------------------------------------

TEST(Hostile, TinySphereLightIsThePointLight) { TinySphereLightIsThePointLight(); }
TEST(Hostile, FarSphereLightsMatchTheClosedForm) { FarSphereLightsMatchTheClosedForm(); }
TEST(Hostile, SphereLightTouchingTheFloor) { SphereLightTouchingTheFloor(); }
TEST(Hostile, SphereLightCuttingTheFloor) { SphereLightCuttingTheFloor(); }
TEST(Hostile, QuadLightTouchingTheFloor) { QuadLightTouchingTheFloor(); }
TEST(Hostile, QuadLightCuttingTheFloor) { QuadLightCuttingTheFloor(); }
TEST(Hostile, CameraInsideASphereLightSeesNothing) { CameraInsideASphereLightSeesNothing(); }
TEST(Hostile, Exponent1e5UnderAPointLightIsExact) { Exponent1e5UnderAPointLightIsExact(); }
TEST(Hostile, Exponent1e5UnderAnAreaLight) { Exponent1e5UnderAnAreaLight(); }
TEST(Hostile, GrazingAt89_99Degrees) { GrazingAt89_99Degrees(); }
TEST(Hostile, DegenerateAndSliverTriangles) { DegenerateAndSliverTriangles(); }
TEST(Hostile, ZeroFlippedAndBentObjNormals) { ZeroFlippedAndBentObjNormals(); }
TEST(Hostile, FarFromTheOriginMatchesTheOrigin) { FarFromTheOriginMatchesTheOrigin(); }

// The heavier variant (label "slow"): every hostile check with 16 times the
// samples, so that the t-tests see biases 4 times smaller.
TEST(Hostile, SlowEveryCheckAtSixteenTimesTheSamples) {
  g_spp_scale = 16;
  TinySphereLightIsThePointLight();
  FarSphereLightsMatchTheClosedForm();
  SphereLightTouchingTheFloor();
  SphereLightCuttingTheFloor();
  QuadLightTouchingTheFloor();
  QuadLightCuttingTheFloor();
  CameraInsideASphereLightSeesNothing();
  Exponent1e5UnderAPointLightIsExact();
  Exponent1e5UnderAnAreaLight();
  GrazingAt89_99Degrees();
  DegenerateAndSliverTriangles();
  ZeroFlippedAndBentObjNormals();
  FarFromTheOriginMatchesTheOrigin();
  g_spp_scale = 1;
}

}  // namespace
}  // namespace radiant::test
