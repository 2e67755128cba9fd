// GGX: the distribution's and the visible normals' normalizations, sampling
// against the pdf (rough, sharp, anisotropic, grazing), reciprocity, energy
// conservation with the Fresnel-weighted base, the alpha 1 albedo 1 - ln 2
// by quadrature, sampling and a white-furnace render, and a point light.
#include "bsdfs/ggx.h"

#include "bsdf_check.h"
#include "support/scene_support.h"

#include <radiant/error.h>
#include <radiant/hash.h>

#include <gtest/gtest.h>

namespace radiant {
namespace {

using test::direction_deg;

TEST(Ggx, DistributionAndVisibleNormalsAreNormalized) {
  for (auto [au, av] : {std::pair{0.05f, 0.05f}, {0.3f, 0.3f}, {1.0f, 1.0f}, {0.1f, 0.6f}}) {
    const Ggx g(Rgb(0.0f), Rgb(1.0f), au, av);
    // int D(h) cos(theta_h) dh = 1.
    const double d = test::integrate_sphere([&](Vec3 h) { return double(g.distribution(h)) * std::max(0.0f, h.z); },
                                            Vec3(0, 0, 1), 2048, 256);
    EXPECT_NEAR(d, 1.0, 2e-3) << au << " " << av;
    // int G1(wo) max(0, wo.h) D(h) dh = cos(theta_o) (Heitz 2014, eq. 2).
    for (double a : {30.0, 70.0, 85.0}) {
      const Vec3 wo = direction_deg(a, 30.0);
      const double g1 = 1.0 / (1.0 + g.lambda(wo));
      const double v = test::integrate_sphere(
          [&](Vec3 h) { return g1 * std::max(0.0f, glm::dot(wo, h)) * g.distribution(h); }, Vec3(0, 0, 1), 2048, 256);
      EXPECT_NEAR(v, wo.z, 3e-3 * wo.z + 1e-4) << au << " " << av << " at " << a;
    }
  }
}

TEST(Ggx, Chi2SamplingMatchesPdf) {
  struct Case {
    Rgb kd;
    float au, av;
    double angle;
  };
  std::vector<Case> cases;
  for (double a : {0.0, 30.0, 60.0, 85.0}) {
    cases.push_back({Rgb(0.0f), 0.3f, 0.3f, a});
    cases.push_back({Rgb(0.5f, 0.3f, 0.2f), 1.0f, 1.0f, a});
    cases.push_back({Rgb(0.2f), 0.1f, 0.5f, a});
  }
  test::Chi2Options o;
  o.tests = int(cases.size());
  for (const Case& c : cases) {
    const Ggx g(c.kd, Rgb(0.04f), c.au, c.av);
    o.sub = c.angle >= 80.0 ? 64 : 24;
    const auto r = test::chi2_bsdf(g, direction_deg(c.angle, 20.0), o);
    EXPECT_TRUE(r.passed) << "alpha " << c.au << "/" << c.av << " kd " << c.kd.x << " at " << c.angle << ": " << r.report;
  }
}

TEST(Ggx, Chi2SharpLobeZoomedOnMirror) {
  // alpha 0.02: the reflected lobe is a few degrees wide.
  test::Chi2Options o;
  o.tests = 2;
  o.sub = 64;
  o.theta_bins = o.phi_bins = 21;
  const Ggx g(Rgb(0.1f), Rgb(0.5f), 0.02f, 0.02f);
  for (double a : {30.0, 80.0}) {
    const Vec3 wo = direction_deg(a, 40.0);
    const auto r = test::chi2_bsdf_zoomed(g, wo, Vec3(-wo.x, -wo.y, wo.z), 0.15, o);
    EXPECT_TRUE(r.passed) << "at " << a << ": " << r.report;
  }
  // Not blind: the isotropic pdf claimed for an anisotropic sampler fails.
  const Ggx aniso(Rgb(0.0f), Rgb(0.5f), 0.02f, 0.04f), iso(Rgb(0.0f), Rgb(0.5f), 0.02f, 0.02f);
  struct Mixed final : Bsdf {
    const Bsdf &s, &p;
    Mixed(const Bsdf& a, const Bsdf& b) : s(a), p(b) {}
    Rgb eval(Vec3 wo, Vec3 wi) const override { return s.eval(wo, wi); }
    std::optional<BsdfSample> sample(Vec3 wo, float ul, Vec2 u) const override { return s.sample(wo, ul, u); }
    float pdf(Vec3 wo, Vec3 wi) const override { return p.pdf(wo, wi); }
    Rgb diffuse_albedo() const override { return Rgb(0.0f); }
    std::string name() const override { return "mixed"; }
  } wrong(aniso, iso);
  const Vec3 wo = direction_deg(30.0, 40.0);
  EXPECT_FALSE(test::chi2_bsdf_zoomed(wrong, wo, Vec3(-wo.x, -wo.y, wo.z), 0.15, o).passed);
}

TEST(Ggx, SamplePdfAndValueMatchQueries) {
  for (auto [au, av] : {std::pair{0.01f, 0.01f}, {0.3f, 0.3f}, {1.0f, 1.0f}, {0.05f, 0.8f}}) {
    const Ggx g(Rgb(0.3f), Rgb(0.04f, 0.5f, 1.0f), au, av);
    for (double a : {0.0, 45.0, 80.0, 89.0}) test::expect_sample_consistent(g, direction_deg(a, 10.0), 5000);
  }
}

TEST(Ggx, Reciprocal) {
  const Ggx g(Rgb(0.6f), Rgb(0.1f, 0.4f, 0.9f), 0.2f, 0.5f);
  test::expect_reciprocal(g, 41);
}

TEST(Ggx, DirectionalAlbedoAtMostOneUpTo89Degrees) {
  // Any diffuse and specular in [0, 1]: the worst cases are a white base.
  for (float f0 : {0.0f, 0.04f, 0.5f, 1.0f}) {
    for (auto [au, av] : {std::pair{0.02f, 0.02f}, {0.3f, 0.3f}, {1.0f, 1.0f}, {0.05f, 0.6f}}) {
      const Ggx g(Rgb(1.0f), Rgb(f0), au, av);
      for (double a : {0.0, 30.0, 60.0, 80.0, 89.0}) {
        const Vec3 wo = direction_deg(a, 45.0);
        const double albedo = test::directional_albedo(g, wo, Vec3(-wo.x, -wo.y, wo.z), 512, 128).x;
        EXPECT_LE(albedo, 1.0 + 2e-3) << "F0 " << f0 << " alpha " << au << "/" << av << " at " << a;
      }
    }
  }
  // The same integration catches an unweighted base: diffuse 1 plus a
  // smooth lobe at 60 degrees reflects well over 1.
  const Ggx g(Rgb(0.0f), Rgb(0.04f), 0.02f, 0.02f);
  const Vec3 wo = direction_deg(60.0);
  const double lobe = test::directional_albedo(g, wo, Vec3(-wo.x, -wo.y, wo.z), 512, 128).x;
  EXPECT_GT(lobe + 1.0, 1.05);
}

TEST(Ggx, AlphaOneWithoutFresnelReflectsOneMinusLn2AtNormalIncidence) {
  const double expected = 1.0 - std::log(2.0);
  const Ggx g(Rgb(0.0f), Rgb(1.0f), 1.0f, 1.0f);  // F0 = 1: F = 1
  const Vec3 n(0.0f, 0.0f, 1.0f);
  EXPECT_NEAR(test::directional_albedo(g, n, n, 1024, 64).x, expected, 2e-4);
  const auto t = test::t_test(test::sampled_albedo(g, n, 100000), expected);
  EXPECT_TRUE(t.passed) << t.report;
  for (Estimator e : {Estimator::Bsdf, Estimator::Mis}) {
    const auto r = test::t_test(test::white_furnace(R"({"type": "ggx", "specular": 1, "alpha": 1})", 0.0, 4096, e),
                                expected);
    EXPECT_TRUE(r.passed) << to_string(e) << ": " << r.report;
  }
  // A separable-Smith G (G1 G1) would give a different value, and the
  // render tells them apart.
  const auto wrong = test::t_test(test::white_furnace(R"({"type": "ggx", "specular": 1, "alpha": 1})", 0.0, 4096),
                                  expected * 0.95);
  EXPECT_FALSE(wrong.passed) << wrong.report;
}

TEST(Ggx, PointLightMatchesFormula) {
  const Vec3d n = test::tilted_quad_normal(), e(0.0, 0.0, 1.0);
  const Vec3d l = test::rotate(test::rotate(n, Vec3d(0, 1, 0), 30.0 * M_PI / 180.0), n, 0.4);
  // The quad's tangent is (cos 35, 0, -sin 35), its bitangent n x t = +y.
  const Vec3d t(std::cos(35.0 * M_PI / 180.0), 0.0, -std::sin(35.0 * M_PI / 180.0)), b = glm::cross(n, t);
  const auto local = [&](Vec3d w) { return Vec3d(glm::dot(w, t), glm::dot(w, b), glm::dot(w, n)); };
  const Vec3d wo = local(e), wi = local(l), h = glm::normalize(wo + wi);
  const double au = 0.2, av = 0.4, f0 = 0.3, kd = 0.25;
  const double dd = h.x * h.x / (au * au) + h.y * h.y / (av * av) + h.z * h.z;
  const double d = 1.0 / (M_PI * au * av * dd * dd);
  const auto lambda = [&](Vec3d w) {
    return 0.5 * (std::sqrt(1.0 + (au * au * w.x * w.x + av * av * w.y * w.y) / (w.z * w.z)) - 1.0);
  };
  const auto schlick = [&](double c) { return f0 + (1.0 - f0) * std::pow(1.0 - c, 5); };
  const double f = d * schlick(glm::dot(wo, h)) / (1.0 + lambda(wo) + lambda(wi)) / (4.0 * wo.z * wi.z) +
                   kd / M_PI * (1.0 - schlick(wo.z)) * (1.0 - schlick(wi.z));
  const double expected = f * 0.25 * wi.z;
  RenderOptions options;
  options.spp = 4;
  options.threads = 1;
  const auto est = test::render_pixel(
      test::tilted_quad_scene(R"({"type": "ggx", "diffuse": 0.25, "specular": 0.3, "alpha_u": 0.2, "alpha_v": 0.4})", l),
      options);
  EXPECT_EQ(est.stderr_, 0.0);
  EXPECT_NEAR(est.mean, expected, 1e-5 * expected);
}

TEST(Ggx, AnisotropicHighlightStretchesAlongTheRougherDirection) {
  // alpha_u along the sphere's tangent (+x at the image centre).
  const auto [wx, wy] = test::highlight_extent(
      test::highlight_image(R"({"type": "ggx", "specular": 0.5, "alpha_u": 0.04, "alpha_v": 0.2})"));
  EXPECT_GT(wy, 2 * wx) << wx << " x " << wy;
  const auto [sx, sy] = test::highlight_extent(
      test::highlight_image(R"({"type": "ggx", "specular": 0.5, "alpha_u": 0.2, "alpha_v": 0.04})"));
  EXPECT_GT(sx, 2 * sy) << sx << " x " << sy;
  const auto [ix, iy] =
      test::highlight_extent(test::highlight_image(R"({"type": "ggx", "specular": 0.5, "alpha": 0.1})"));
  EXPECT_LE(std::abs(ix - iy), 2) << ix << " x " << iy;
  RecordProperty("extents", std::to_string(wx) + "x" + std::to_string(wy) + ", " + std::to_string(sx) + "x" +
                                std::to_string(sy) + ", " + std::to_string(ix) + "x" + std::to_string(iy));
}

TEST(Ggx, BadParameters) {
  const auto build = [](const std::string& m) {
    return test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "materials": {"m": )" + m + "}}");
  };
  EXPECT_NO_THROW(build(R"({"type": "ggx"})"));
  EXPECT_THROW(build(R"({"type": "ggx", "alpha": 0})"), InputError);
  EXPECT_THROW(build(R"({"type": "ggx", "alpha": 1.5})"), InputError);
  EXPECT_THROW(build(R"({"type": "ggx", "alpha": 0.2, "alpha_u": 0.1, "alpha_v": 0.3})"), InputError);
  EXPECT_THROW(build(R"({"type": "ggx", "alpha_u": 0.1})"), InputError);
  EXPECT_THROW(build(R"({"type": "ggx", "specular": 1.2})"), InputError);
}

}  // namespace
}  // namespace radiant
