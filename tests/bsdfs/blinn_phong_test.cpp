// Blinn-Phong: sampling of the half vector against the pdf, reciprocity,
// energy conservation and the energy rule, the normal-incidence albedo
// against its closed form, and point-light renders against the formula.
#include "bsdfs/blinn_phong.h"

#include "bsdf_check.h"
#include "support/scene_support.h"

#include <radiant/error.h>
#include <radiant/hash.h>

#include <gtest/gtest.h>

#include <cstdio>

namespace radiant {
namespace {

using test::direction_deg;

constexpr PhongVariant kVariants[] = {PhongVariant::Classic, PhongVariant::Modified, PhongVariant::Normalized};

TEST(BlinnPhong, Chi2SamplingMatchesPdf) {
  test::expect_phong_lobe_chi2([](PhongVariant v, float p) {
    return std::make_unique<BlinnPhong>(Rgb(0.3f, 0.2f, 0.1f), Rgb(0.15f), p, v);
  });
}

TEST(BlinnPhong, Chi2SharpLobeZoomedOnMirror) {
  test::Chi2Options o;
  o.tests = 2;
  o.theta_bins = o.phi_bins = 21;
  const BlinnPhong bsdf(Rgb(0.1f), Rgb(0.8f), 1000.0f, PhongVariant::Normalized);
  o.sub = 64;
  // (Beyond about 85 degrees the hemisphere map squeezes this lobe into the
  // horizon's point and the zoomed quadrature loses accuracy; the plain test
  // covers 85 degrees at p 100.)
  for (double a : {30.0, 80.0}) {
    const Vec3 wo = direction_deg(a, 40.0);
    // The reflected lobe is about twice as wide as the half-vector lobe.
    const double cap = std::acos(1.0 - 24.0 / 1000.0);
    const auto r = test::chi2_bsdf_zoomed(bsdf, wo, Vec3(-wo.x, -wo.y, wo.z), cap, o);
    EXPECT_TRUE(r.passed) << "at " << a << " deg: " << r.report;
  }
}

TEST(BlinnPhong, SamplePdfAndValueMatchQueries) {
  for (PhongVariant v : kVariants) {
    for (float p : {0.0f, 3.0f, 1000.0f}) {
      const BlinnPhong bsdf(Rgb(0.3f), Rgb(0.1f, 0.2f, 0.3f), p, v);
      for (double a : {0.0, 45.0, 80.0, 89.0}) test::expect_sample_consistent(bsdf, direction_deg(a, 10.0), 5000);
    }
  }
  const BlinnPhong bsdf(Rgb(0.5f), Rgb(0.4f), 5.0f, PhongVariant::Normalized);
  EXPECT_EQ(bsdf.eval(direction_deg(30), direction_deg(100)), Rgb(0.0f));
  EXPECT_EQ(bsdf.pdf(direction_deg(100), direction_deg(30)), 0.0f);
}

TEST(BlinnPhong, ModifiedAndNormalizedAreReciprocalClassicIsNot) {
  for (int i = 0; i < 500; ++i) {
    const uint64_t h = hash_values(uint64_t(i), 31u), g = hash_values(uint64_t(i), 32u);
    const Vec3 wo = direction_deg(89.0 * bits_to_unit_float(uint32_t(h)), 360.0 * bits_to_unit_float(uint32_t(h >> 32)));
    const Vec3 wi = direction_deg(89.0 * bits_to_unit_float(uint32_t(g)), 360.0 * bits_to_unit_float(uint32_t(g >> 32)));
    for (PhongVariant v : {PhongVariant::Modified, PhongVariant::Normalized}) {
      const BlinnPhong bsdf(Rgb(0.2f), Rgb(0.5f), 4.0f, v);
      const Rgb a = bsdf.eval(wo, wi), b = bsdf.eval(wi, wo);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(a[c], b[c], 1e-5f * a[c]) << bsdf.name();
    }
  }
  const BlinnPhong classic(Rgb(0.0f), Rgb(0.5f), 4.0f, PhongVariant::Classic);
  const Vec3 wo = direction_deg(10.0, 0.0), wi = direction_deg(70.0, 180.0);
  EXPECT_NEAR(classic.eval(wo, wi).x / classic.eval(wi, wo).x, wo.z / wi.z, 1e-4f);
  EXPECT_GT(classic.eval(wo, wi).x, 2.0f * classic.eval(wi, wo).x) << "classic Blinn-Phong is not reciprocal";
}

TEST(BlinnPhong, NormalIncidenceAlbedoMatchesClosedForms) {
  // CLOSED_FORMS.md: the (p+8)/(8 pi) normalization reflects 1.0243 (p 1),
  // 1.0625 (p 4), 1.0748 (p 10) at normal incidence.
  const std::pair<float, double> known[] = {{1.0f, 1.0243}, {4.0f, 1.0625}, {10.0f, 1.0748}};
  for (auto [p, a] : known) {
    EXPECT_NEAR(BlinnPhong::normal_lobe_albedo(p, PhongVariant::Normalized), a, 1e-4);
    const BlinnPhong bsdf(Rgb(0.0f), Rgb(1.0f), p, PhongVariant::Normalized);
    EXPECT_NEAR(test::directional_albedo(bsdf, Vec3(0, 0, 1), Vec3(0, 0, 1), 1024, 64).x, a, 2e-4);
    EXPECT_TRUE(test::t_test(test::sampled_albedo(bsdf, Vec3(0, 0, 1), 100000), a).passed);
  }
  for (PhongVariant v : {PhongVariant::Classic, PhongVariant::Modified}) {
    const BlinnPhong bsdf(Rgb(0.0f), Rgb(1.0f), 7.0f, v);
    EXPECT_NEAR(test::directional_albedo(bsdf, Vec3(0, 0, 1), Vec3(0, 0, 1), 1024, 64).x,
                BlinnPhong::normal_lobe_albedo(7.0f, v), 2e-4 * BlinnPhong::normal_lobe_albedo(7.0f, v));
  }
}

TEST(BlinnPhong, DirectionalAlbedoAtMostOneUpTo89Degrees) {
  for (PhongVariant v : kVariants) {
    for (float p : {0.0f, 1.0f, 10.0f, 1000.0f}) {
      const float bound = BlinnPhong::max_lobe_albedo(p, v);
      RecordProperty("max_lobe_albedo_" + to_string(v) + "_p" + std::to_string(int(p)), std::to_string(bound));
      EXPECT_GE(bound, BlinnPhong::normal_lobe_albedo(p, v) * (1.0f - 1e-3f));
      for (float kd : {0.0f, 0.4f}) {
        const float ks = std::min(1.0f, (1.0f - kd) / bound);
        const BlinnPhong bsdf(Rgb(kd), Rgb(ks), p, v);
        for (double a : {0.0, 30.0, 60.0, 80.0, 89.0}) {
          const Vec3 wo = direction_deg(a);
          const double albedo = test::directional_albedo(bsdf, wo, Vec3(-wo.x, -wo.y, wo.z), 512, 128).x;
          EXPECT_LE(albedo, 1.0 + 2e-3) << bsdf.name() << " p " << p << " kd " << kd << " at " << a;
        }
      }
    }
  }
  // The rule is not vacuous: ks = 1 normalized Blinn-Phong breaks it.
  const BlinnPhong bright(Rgb(0.0f), Rgb(1.0f), 10.0f, PhongVariant::Normalized);
  EXPECT_GT(test::directional_albedo(bright, Vec3(0, 0, 1), Vec3(0, 0, 1), 512, 128).x, 1.05);
  const auto build = [](const std::string& m) {
    return test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "materials": {"m": )" + m + "}}",
                                 {.strict_energy = true});
  };
  EXPECT_THROW(build(R"({"type": "blinn_phong", "diffuse": 0, "specular": 1, "exponent": 10})"), InputError);
  EXPECT_NO_THROW(build(R"({"type": "blinn_phong", "diffuse": 0, "specular": 0.9, "exponent": 10})"));
  EXPECT_THROW(build(R"({"type": "blinn_phong", "diffuse": 0.6, "specular": 0.45})"), InputError);
}

TEST(BlinnPhong, PointLightRenderMatchesFormulaExactly) {
  // The quad of phong_test.cpp: normal tilted 35 degrees about y, viewer +z.
  const Vec3d n = test::tilted_quad_normal(), e(0.0, 0.0, 1.0);
  const Vec3d l0 = test::rotate(n, Vec3d(0, 1, 0), 30.0 * M_PI / 180.0);
  RenderOptions options;
  options.spp = 4;
  options.threads = 1;
  for (const Vec3d& l : {l0, test::rotate(l0, n, 25.0 * M_PI / 180.0)}) {
    const double cos_l = glm::dot(n, l), cos_h = glm::dot(n, glm::normalize(l + e));
    ASSERT_LT(cos_h, 0.99999);
    ASSERT_GT(cos_h, 0.98);
    const double irradiance = 0.25 * cos_l;
    const std::pair<std::string, double> cases[] = {
        {R"({"type": "blinn_phong", "diffuse": 0.1, "specular": 0.8, "exponent": 30})",
         irradiance * (0.1 / M_PI + 0.8 * 38.0 / (8.0 * M_PI) * std::pow(cos_h, 30))},
        {R"({"type": "blinn_phong", "diffuse": 0.2, "specular": 0.5, "exponent": 30, "variant": "modified"})",
         irradiance * (0.2 / M_PI + 0.5 * std::pow(cos_h, 30))},
        {R"({"type": "blinn_phong", "diffuse": 0.2, "specular": 0.1, "exponent": 30, "variant": "classic"})",
         irradiance * 0.2 / M_PI + 0.25 * 0.1 * std::pow(cos_h, 30)},
    };
    for (const auto& [json, expected] : cases) {
      const test::Estimate est = test::render_pixel(test::tilted_quad_scene(json, l), options);
      EXPECT_EQ(est.stderr_, 0.0) << json;
      EXPECT_NEAR(est.mean, expected, 1e-5 * expected) << json;
    }
  }
}

}  // namespace
}  // namespace radiant
