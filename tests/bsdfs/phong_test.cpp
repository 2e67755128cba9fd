// Phong in its three variants: sampling against its pdf (wide and sharp
// lobes, grazing views), reciprocity (and classic Phong's lack of it),
// energy conservation and the energy rule, the normalized lobe's directional
// albedo against its closed form, and point-light renders against the
// formula.
#include "bsdfs/phong.h"

#include "bsdf_check.h"
#include "support/scene_support.h"

#include <radiant/error.h>
#include <radiant/hash.h>
#include <radiant/scene_file.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace radiant {
namespace {

using test::direction_deg;

constexpr PhongVariant kVariants[] = {PhongVariant::Classic, PhongVariant::Modified, PhongVariant::Normalized};

// The normalized Phong lobe's directional albedo for integer p >= 1 at view
// angle theta (CLOSED_FORMS.md, "Environments").
double phong_albedo_closed_form(int p, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  std::vector<double> w(p + 2), m(p + 1);
  w[0] = M_PI;
  w[1] = 2.0;
  for (int k = 2; k <= p + 1; ++k) w[k] = (k - 1.0) / k * w[k - 2];
  m[0] = 2.0 * (M_PI - theta);
  if (p >= 1) m[1] = M_PI * (1.0 + c) / 2.0;
  for (int k = 2; k <= p; ++k) m[k] = ((k - 1.0) * m[k - 2] + c * std::pow(s, k - 1) * w[k - 1]) / (k + 1.0);
  return (p * c * m[p - 1] + std::pow(s, p) * w[p]) / (2.0 * M_PI);
}

// Draws from one BSDF but reports another's pdf: the chi-square tests must
// reject it (they are not blind).
class MismatchedPdf final : public Bsdf {
 public:
  MismatchedPdf(const Bsdf& sampled, const Bsdf& claimed) : m_sampled(sampled), m_claimed(claimed) {}
  Rgb eval(Vec3 wo, Vec3 wi) const override { return m_sampled.eval(wo, wi); }
  std::optional<BsdfSample> sample(Vec3 wo, float u_lobe, Vec2 u) const override {
    return m_sampled.sample(wo, u_lobe, u);
  }
  float pdf(Vec3 wo, Vec3 wi) const override { return m_claimed.pdf(wo, wi); }
  Rgb diffuse_albedo() const override { return Rgb(0.0f); }
  std::string name() const override { return "mismatched"; }

 private:
  const Bsdf& m_sampled;
  const Bsdf& m_claimed;
};

TEST(Phong, Chi2SamplingMatchesPdf) {
  test::expect_phong_lobe_chi2([](PhongVariant v, float p) {
    return std::make_unique<Phong>(Rgb(0.3f, 0.2f, 0.1f), Rgb(0.15f), p, v);
  });
}

TEST(Phong, Chi2SharpLobeZoomedOnMirror) {
  // Exponent 1000: the lobe (width ~0.03 rad) is zoomed onto the whole grid.
  const double angles[] = {30.0, 80.0, 88.0};
  test::Chi2Options o;
  o.tests = 2 * 3;
  o.sub = 64;
  o.theta_bins = 21;
  o.phi_bins = 21;
  for (PhongVariant v : {PhongVariant::Classic, PhongVariant::Normalized}) {
    const Phong bsdf(Rgb(0.2f), Rgb(0.8f), 1000.0f, v);
    for (double a : angles) {
      const Vec3 wo = direction_deg(a, 40.0);
      const Vec3 mirror(-wo.x, -wo.y, wo.z);
      const auto r = test::chi2_bsdf_zoomed(bsdf, wo, mirror, std::acos(1.0 - 6.0 / 1000.0), o);
      EXPECT_TRUE(r.passed) << bsdf.name() << " at " << a << " deg: " << r.report;
    }
  }
}

TEST(Phong, Chi2RejectsAWrongPdf) {
  // 5% off in the exponent, or a lobe choice that is not the one sampled:
  // both must fail, in the plain and the zoomed test.
  const Phong sampled(Rgb(0.2f), Rgb(0.8f), 1000.0f, PhongVariant::Normalized);
  const Phong off(Rgb(0.2f), Rgb(0.8f), 1050.0f, PhongVariant::Normalized);
  const Vec3 wo = direction_deg(30.0, 40.0);
  const MismatchedPdf wrong(sampled, off);
  test::Chi2Options o;
  o.theta_bins = o.phi_bins = 21;
  o.sub = 24;
  EXPECT_FALSE(test::chi2_bsdf_zoomed(wrong, wo, Vec3(-wo.x, -wo.y, wo.z), std::acos(1.0 - 6.0 / 1000.0), o).passed);
  const Phong wide(Rgb(0.3f), Rgb(0.2f), 10.0f, PhongVariant::Normalized);
  const Phong other_mix(Rgb(0.35f), Rgb(0.2f), 10.0f, PhongVariant::Normalized);
  const MismatchedPdf wrong_mix(wide, other_mix);
  EXPECT_FALSE(test::chi2_bsdf(wrong_mix, wo, {}).passed);
}

TEST(Phong, SamplePdfAndValueMatchQueries) {
  for (PhongVariant v : kVariants) {
    for (float p : {0.0f, 3.0f, 1000.0f}) {
      const Phong bsdf(Rgb(0.3f), Rgb(0.1f, 0.2f, 0.3f), p, v);
      for (double a : {0.0, 45.0, 80.0, 89.0}) test::expect_sample_consistent(bsdf, direction_deg(a, 10.0), 5000);
    }
  }
  // Nothing below the horizon, in either argument.
  const Phong bsdf(Rgb(0.5f), Rgb(0.5f), 5.0f, PhongVariant::Normalized);
  EXPECT_EQ(bsdf.eval(direction_deg(30), direction_deg(100)), Rgb(0.0f));
  EXPECT_EQ(bsdf.eval(direction_deg(100), direction_deg(30)), Rgb(0.0f));
  EXPECT_EQ(bsdf.pdf(direction_deg(30), direction_deg(100)), 0.0f);
  EXPECT_FALSE(bsdf.sample(direction_deg(100), 0.5f, Vec2(0.5f)));
}

TEST(Phong, ModifiedAndNormalizedAreReciprocalClassicIsNot) {
  for (int i = 0; i < 500; ++i) {
    const uint64_t h = hash_values(uint64_t(i), 21u);
    const Vec3 wo = direction_deg(89.0 * bits_to_unit_float(uint32_t(h)), 360.0 * bits_to_unit_float(uint32_t(h >> 32)));
    const uint64_t g = hash_values(uint64_t(i), 22u);
    const Vec3 wi = direction_deg(89.0 * bits_to_unit_float(uint32_t(g)), 360.0 * bits_to_unit_float(uint32_t(g >> 32)));
    for (PhongVariant v : {PhongVariant::Modified, PhongVariant::Normalized}) {
      const Phong bsdf(Rgb(0.2f), Rgb(0.5f), 4.0f, v);
      const Rgb a = bsdf.eval(wo, wi), b = bsdf.eval(wi, wo);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(a[c], b[c], 1e-5f * a[c]) << bsdf.name();
    }
    // Classic: f(wo, wi) / f(wi, wo) = cos(theta_o) / cos(theta_i) for the lobe.
    const Phong classic(Rgb(0.0f), Rgb(0.5f), 4.0f, PhongVariant::Classic);
    const float a = classic.eval(wo, wi).x, b = classic.eval(wi, wo).x;
    if (a > 1e-6f) ASSERT_NEAR(a / b, wo.z / wi.z, 1e-3f * wo.z / wi.z);
  }
  const Phong classic(Rgb(0.0f), Rgb(0.5f), 4.0f, PhongVariant::Classic);
  const Vec3 wo = direction_deg(10.0, 0.0), wi = direction_deg(70.0, 180.0);
  EXPECT_GT(classic.eval(wo, wi).x, 2.0f * classic.eval(wi, wo).x) << "classic Phong is not reciprocal";
}

TEST(Phong, DirectionalAlbedoAtMostOneUpTo89Degrees) {
  // At the energy rule's limit kd + ks * max_lobe_albedo = 1 (ks <= 1).
  for (PhongVariant v : kVariants) {
    for (float p : {0.0f, 1.0f, 10.0f, 1000.0f}) {
      for (float kd : {0.0f, 0.4f}) {
        const float ks = std::min(1.0f, (1.0f - kd) / Phong::max_lobe_albedo(p, v));
        const Phong bsdf(Rgb(kd), Rgb(ks), p, v);
        double worst = 0.0;
        for (double a : {0.0, 30.0, 60.0, 80.0, 89.0}) {
          const Vec3 wo = direction_deg(a);
          const Vec3d albedo = test::directional_albedo(bsdf, wo, Vec3(-wo.x, -wo.y, wo.z), 512, 128);
          worst = std::max(worst, albedo.x);
        }
        EXPECT_LE(worst, 1.0 + 2e-3) << bsdf.name() << " p " << p << " kd " << kd << " ks " << ks;
      }
    }
  }
  // The same integration sees a material outside the rule: modified Phong
  // with ks 1 and p 1 reflects 2 pi / 3 at normal incidence.
  const Phong bright(Rgb(0.0f), Rgb(1.0f), 1.0f, PhongVariant::Modified);
  EXPECT_NEAR(test::directional_albedo(bright, direction_deg(0), Vec3(0, 0, 1), 512, 128).x, 2.0 * M_PI / 3.0, 2e-3);
}

TEST(Phong, ClassicReflectsUnboundedlyForGrazingLight) {
  // Classic Phong's albedo for the viewer (what a white furnace measures)
  // obeys the rule, but the fraction of a grazing light's power it reflects,
  // int f(wo, wi) cos(theta_o) dwo, grows like 1 / cos(theta_i).
  const Phong classic(Rgb(0.0f), Rgb(1.0f), 10.0f, PhongVariant::Classic);
  const auto reflected = [&](double theta_i) {
    const Vec3 wi = direction_deg(theta_i);
    return test::integrate_sphere([&](Vec3 wo) { return wo.z > 0.0f ? double(classic.eval(wo, wi).x) * wo.z : 0.0; },
                                  Vec3(-wi.x, -wi.y, wi.z), 512, 128);
  };
  EXPECT_LT(reflected(30.0), 1.0);
  EXPECT_GT(reflected(89.5), 1.0);
  EXPECT_GT(reflected(89.9), 3.0 * reflected(89.5));
}

TEST(Phong, NormalizedAlbedoMatchesClosedForm) {
  // The formula against CLOSED_FORMS.md's worked values ...
  EXPECT_NEAR(phong_albedo_closed_form(1, M_PI / 6), 0.880843, 1e-6);
  EXPECT_NEAR(phong_albedo_closed_form(1, M_PI / 3), 0.608998, 1e-6);
  EXPECT_NEAR(phong_albedo_closed_form(10, M_PI / 6), 0.866029, 1e-6);
  EXPECT_NEAR(phong_albedo_closed_form(10, M_PI / 3), 0.504736, 1e-6);
  EXPECT_NEAR(phong_albedo_closed_form(10, 85.0 * M_PI / 180.0), 0.171275, 1e-6);
  // ... then the BRDF against the formula, by quadrature and by its own
  // importance sampling (t-test).
  for (int p : {1, 10}) {
    const Phong bsdf(Rgb(0.0f), Rgb(1.0f), float(p), PhongVariant::Normalized);
    for (double a : {30.0, 60.0, 85.0}) {
      const double expected = phong_albedo_closed_form(p, a * M_PI / 180.0);
      const Vec3 wo = direction_deg(a);
      const double quad = test::directional_albedo(bsdf, wo, Vec3(-wo.x, -wo.y, wo.z), 2048, 512).x;
      EXPECT_NEAR(quad, expected, 5e-4 * expected) << "p " << p << " at " << a;
      const auto t = test::t_test(test::sampled_albedo(bsdf, wo, 200000), expected);
      EXPECT_TRUE(t.passed) << "p " << p << " at " << a << ": " << t.report;
    }
  }
  // The (p+1)/(2 pi) normalization (CLOSED_FORMS.md's pitfall) is rejected
  // by the same comparison.
  const Phong off(Rgb(0.0f), Rgb(11.0f / 12.0f), 10.0f, PhongVariant::Normalized);
  EXPECT_FALSE(test::t_test(test::sampled_albedo(off, direction_deg(60), 200000),
                            phong_albedo_closed_form(10, M_PI / 3)).passed);
}

TEST(Phong, PointLightRenderMatchesFormulaExactly) {
  const Vec3d n = test::tilted_quad_normal(), e(0.0, 0.0, 1.0);
  // Light 30 degrees off n on the far side of e (alpha 5 degrees), and the
  // same light turned 25 degrees about n out of the plane of incidence.
  const Vec3d l0 = test::rotate(n, Vec3d(0, 1, 0), 30.0 * M_PI / 180.0);
  const Vec3d lights[] = {l0, test::rotate(l0, n, 25.0 * M_PI / 180.0)};
  RenderOptions options;
  options.spp = 4;
  options.threads = 1;
  for (const Vec3d& l : lights) {
    const double cos_l = glm::dot(n, l), cos_a = glm::dot(2.0 * cos_l * n - l, e);
    ASSERT_GT(cos_a, 0.9);
    ASSERT_LT(cos_a, 0.99999);  // near the mirror, not at it
    const double irradiance = 0.25 * cos_l;  // I / d^2 cos(theta_l)
    struct Case {
      std::string json;
      double expected;
    };
    const Case cases[] = {
        {R"({"type": "phong", "diffuse": 0, "specular": 1, "exponent": 10})",
         irradiance * 12.0 / (2.0 * M_PI) * std::pow(cos_a, 10)},
        {R"({"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 10, "variant": "modified"})",
         irradiance * (0.2 / M_PI + 0.5 * std::pow(cos_a, 10))},
        // Classic: the specular radiance carries no cosine.
        {R"({"type": "phong", "diffuse": 0.2, "specular": 0.5, "exponent": 10, "variant": "classic"})",
         irradiance * 0.2 / M_PI + 0.25 * 0.5 * std::pow(cos_a, 10)},
        {R"({"type": "phong", "diffuse": 0.3, "specular": 0.7, "exponent": 40, "variant": "normalized"})",
         irradiance * (0.3 / M_PI + 0.7 * 42.0 / (2.0 * M_PI) * std::pow(cos_a, 40))},
    };
    for (const Case& c : cases) {
      const Scene scene = test::tilted_quad_scene(c.json, l);
      for (SamplerType sampler : {SamplerType::Independent, SamplerType::Stratified, SamplerType::Sobol}) {
        options.sampler = sampler;
        const test::Estimate est = test::render_pixel(scene, options);
        EXPECT_EQ(est.stderr_, 0.0) << c.json;
        EXPECT_NEAR(est.mean, c.expected, 1e-5 * c.expected) << c.json;
      }
    }
  }
  // CLOSED_FORMS.md's worked value for the in-plane light.
  const Scene scene = test::tilted_quad_scene(R"({"type": "phong", "diffuse": 0, "specular": 1, "exponent": 10})", l0);
  EXPECT_NEAR(test::render_pixel(scene, options).mean, 0.398029, 1e-6);
}

TEST(Phong, WhiteFurnaceRenderMatchesClosedFormAlbedo) {
  for (int p : {1, 10}) {
    char m[128];
    std::snprintf(m, sizeof m, R"({"type": "phong", "diffuse": 0, "specular": 1, "exponent": %d})", p);
    for (double a : {30.0, 60.0, 85.0}) {
      const double expected = phong_albedo_closed_form(p, a * M_PI / 180.0);
      for (Estimator e : {Estimator::Bsdf, Estimator::Mis}) {
        const auto r = test::t_test(test::white_furnace(m, a, 2048, e), expected);
        EXPECT_TRUE(r.passed) << "p " << p << " at " << a << " " << to_string(e) << ": " << r.report;
      }
    }
  }
  // With a diffuse part the albedo adds kd: 0.3 + 0.7 a_10(60).
  const auto r = test::t_test(
      test::white_furnace(R"({"type": "phong", "diffuse": 0.3, "specular": 0.7, "exponent": 10})", 60.0, 4096),
      0.3 + 0.7 * phong_albedo_closed_form(10, M_PI / 3));
  EXPECT_TRUE(r.passed) << r.report;
  // The (p+1)/(2 pi) normalization would be told apart.
  EXPECT_FALSE(test::t_test(test::white_furnace(R"({"type": "phong", "diffuse": 0, "specular": 1, "exponent": 10})",
                                                60.0, 4096),
                            phong_albedo_closed_form(10, M_PI / 3) * 11.0 / 12.0)
                   .passed);
}

TEST(Phong, EnergyRuleRejectsBrightMaterials) {
  // Under --strict-energy (the default only warns: EnergyRuleWarnsByDefault).
  const auto build = [](const std::string& material) {
    return test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "materials": {"m": )" + material + "}}",
                                 {.strict_energy = true});
  };
  EXPECT_NO_THROW(build(R"({"type": "phong", "diffuse": 0.5, "specular": 0.5, "exponent": 10})"));
  EXPECT_THROW(build(R"({"type": "phong", "diffuse": [0.2, 0.6, 0.2], "specular": 0.5, "exponent": 10})"), InputError);
  // Classic p 1: ks 2 pi / 2 per unit, so ks 0.5 already reflects pi / 2.
  EXPECT_THROW(build(R"({"type": "phong", "specular": 0.5, "diffuse": 0, "exponent": 1, "variant": "classic"})"),
               InputError);
  EXPECT_NO_THROW(build(R"({"type": "phong", "specular": 0.3, "diffuse": 0, "exponent": 1, "variant": "classic"})"));
  EXPECT_THROW(build(R"({"type": "phong", "variant": "blinn"})"), InputError);
  EXPECT_THROW(build(R"({"type": "phong", "exponent": -1})"), InputError);
  try {
    build(R"({"type": "phong", "diffuse": 0.7, "specular": 0.5})");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("materials.m.specular"), std::string::npos) << e.what();
  }
}

TEST(Phong, EnergyRuleWarnsByDefaultAndKeepsTheMaterial) {
  const Scene scene = test::scene_from_json(
      R"({"camera": {"resolution": [1, 1]}, "materials": {"m": {"type": "phong", "diffuse": 0.7, "specular": 0.5}}})");
  ASSERT_EQ(scene.warnings.size(), 1u);
  const std::string& w = scene.warnings[0];
  EXPECT_NE(w.find("test.json: materials.m.specular: phong/normalized reflects more than it receives"),
            std::string::npos) << w;
  EXPECT_NE(w.find("reaches 1.2 > 1"), std::string::npos) << w;
  const auto* phong = dynamic_cast<const Phong*>(scene.bsdfs.at(0).get());
  ASSERT_NE(phong, nullptr);
  EXPECT_EQ(phong->specular(), Rgb(0.5f));
  EXPECT_EQ(phong->diffuse(), Rgb(0.7f));
  // Within the rule: no warning.
  EXPECT_TRUE(test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "materials": {"m": )"
                                    R"({"type": "phong", "diffuse": 0.5, "specular": 0.5}}})")
                  .warnings.empty());
}

TEST(Phong, MtlWithSpecularBecomesNormalizedPhongScaledToConserveEnergy) {
  const auto dir = std::filesystem::temp_directory_path() / "radiant_phong_mtl_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "m.mtl") << "newmtl shiny\nKd 0.8 0.8 0.8\nKs 0.5 0.5 0.5\nNs 96\n"
                                  "newmtl matte\nKd 0.5 0.25 0.1\nKs 0 0 0\n";
  std::ofstream(dir / "m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                  "usemtl shiny\nf 1 2 3\nusemtl matte\nf 2 4 3\n";
  const Scene scene = test::scene_from_json(R"({"camera": {"resolution": [1, 1]},
      "shapes": [{"type": "mesh", "file": ")" + (dir / "m.obj").string() + R"("}]})");
  const Phong* shiny = nullptr;
  bool lambert = false;
  for (const auto& b : scene.bsdfs) {
    if (auto* p = dynamic_cast<const Phong*>(b.get())) shiny = p;
    if (b->name() == "lambert") lambert = std::abs(b->diffuse_albedo().y - 0.25f) < 1e-6f;
  }
  ASSERT_NE(shiny, nullptr);
  EXPECT_TRUE(lambert);
  EXPECT_EQ(shiny->variant(), PhongVariant::Normalized);
  EXPECT_FLOAT_EQ(shiny->exponent(), 96.0f);
  EXPECT_NEAR(shiny->diffuse().x, 0.8f, 1e-6f);
  EXPECT_NEAR(shiny->specular().x, 0.2f, 1e-6f);  // scaled from 0.5 so kd + ks = 1
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace radiant
