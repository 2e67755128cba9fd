#include "lights/quad.h"

#include <radiant/error.h>
#include <radiant/hash.h>
#include <radiant/spherical.h>

#include "lights/light_test_support.h"
#include "support/scene_support.h"

#include <gtest/gtest.h>

namespace radiant {
namespace {

struct Case {
  const char* name;
  Vec3 corner, eu, ev;
  ShadingPoint sp;
};

const ShadingPoint kUp{Vec3(0.0f), Vec3(0, 1, 0), Vec3(0, 1, 0)};

// A unit square facing down at height h, centred above the origin.
Case square_above(const char* name, float h) {
  return {name, Vec3(-0.5f, h, -0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), kUp};
}

std::vector<Case> cases() {
  return {
      square_above("near", 0.5f),
      square_above("far", 20.0f),
      // Standing at x = 2 across the receiver's horizon.
      {"grazing", Vec3(2, -0.5f, -0.5f), Vec3(0, 0, 1), Vec3(0, 1, 0), kUp},
      // The receiver 1e-3 below the quad's plane, 3 away: a thin sliver.
      {"edge-on", Vec3(-0.5f, 0.1f, -0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), {Vec3(0, 0.099f, 3), Vec3(0, 1, 0), Vec3(0, 1, 0)}},
      // Not a rectangle: two spherical triangles.
      {"parallelogram", Vec3(-0.5f, 0.7f, -0.5f), Vec3(1, 0, 0), Vec3(0.5f, 0, 1), kUp},
      // 1e-3 across at distance 10: below the warp's accurate range, area sampled.
      {"tiny", Vec3(-5e-4f, 10, -5e-4f), Vec3(1e-3f, 0, 0), Vec3(0, 0, 1e-3f), kUp},
  };
}

double solid_angle(const Case& c) {
  const Vec3 far = c.corner + c.eu + c.ev;
  return triangle_solid_angle(c.sp.p, c.corner, c.corner + c.eu, far) +
         triangle_solid_angle(c.sp.p, c.corner, far, c.corner + c.ev);
}

test::HitFunction hit_of(const Case& c) {
  const auto tris = test::quad_triangles(c.corner, c.eu, c.ev);
  return [tris](Vec3 o, Vec3 d) { return test::hit_triangles(tris, o, d); };
}

TEST(QuadLight, Chi2EveryStrategyAndReceiver) {
  test::Chi2Options options;
  options.tests = 2 * int(cases().size());
  options.sub = 32;
  for (const Case& c : cases()) {
    const QuadLight light(c.corner, c.eu, c.ev, Rgb(1.0f));
    const auto map = test::parallelogram_map(c.corner, c.eu, c.ev, c.sp.p);
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const auto r = test::light_chi2(light, c.sp, strategy, hit_of(c), map, options);
      EXPECT_TRUE(r.passed) << c.name << " strategy " << int(strategy) << "\n" << r.report;
    }
  }
}

TEST(QuadLight, Chi2RejectsAWrongPdf) {
  // Area samples judged by the solid-angle pdf must fail.
  const Case c = cases()[0];
  const QuadLight light(c.corner, c.eu, c.ev, Rgb(1.0f));
  const test::AreaSamplesBestPdf mixed(light);
  const auto map = test::parallelogram_map(c.corner, c.eu, c.ev, c.sp.p);
  EXPECT_FALSE(test::light_chi2(mixed, c.sp, LightStrategy::Best, hit_of(c), map, {}).passed);
}

TEST(QuadLight, SamplePdfMatchesPdfLi) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const QuadLight light(c.corner, c.eu, c.ev, Rgb(1.0f));
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      EXPECT_EQ(test::check_sample_pdf_consistency(light, c.sp, strategy, hit_of(c), 2000), 2000);
    }
  }
}

TEST(QuadLight, InversePdfIsTheSolidAngle) {
  for (const Case& c : cases()) {
    const QuadLight light(c.corner, c.eu, c.ev, Rgb(1.0f));
    const double omega = solid_angle(c);
    EXPECT_NEAR(light.solid_angle(c.sp.p), omega, 1e-5 * omega) << c.name;
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const auto e = test::inverse_pdf_estimate(light, c.sp, strategy, 50000);
      const auto t = test::t_test(e, omega);
      EXPECT_TRUE(t.passed) << c.name << " strategy " << int(strategy) << ": " << t.report;
    }
  }
}

TEST(QuadLight, BestIsUniformInSolidAngleWhereAccurate) {
  // Zero variance of 1/pdf where the warp is used; area sampling (varying
  // 1/pdf) for the tiny quad.
  for (const Case& c : cases()) {
    const QuadLight light(c.corner, c.eu, c.ev, Rgb(1.0f));
    const auto e = test::inverse_pdf_estimate(light, c.sp, LightStrategy::Best, 1000);
    if (solid_angle(c) >= kMinSphericalSolidAngle) {
      EXPECT_LT(e.stderr_, 1e-6 * e.mean) << c.name;
    } else {
      const auto best = light.sample_li(c.sp, Vec2(0.3f, 0.8f), LightStrategy::Best);
      const auto area = light.sample_li(c.sp, Vec2(0.3f, 0.8f), LightStrategy::Area);
      ASSERT_TRUE(best && area);
      EXPECT_EQ(best->wi, area->wi) << c.name;
      EXPECT_EQ(best->pdf, area->pdf) << c.name;
    }
  }
}

TEST(QuadLight, IrradianceMatchesLambertsFormula) {
  // E = integral of L cos(theta) over the quad (CLOSED_FORMS.md, unit square
  // centred at height h): h 0.5 -> 1.740840 L, h 1 -> 0.752275 L.
  for (const auto& [h, expected] : {std::pair{0.5f, 1.740840}, std::pair{1.0f, 0.752275}}) {
    const Case c = square_above("", h);
    const QuadLight light(c.corner, c.eu, c.ev, Rgb(2.0f));
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      const auto e = test::estimate_of(
          [&](size_t i) {
            const uint64_t k = hash_values(uint64_t(i), 77u);
            const auto s = light.sample_li(c.sp, Vec2(bits_to_unit_float(uint32_t(k)), bits_to_unit_float(uint32_t(k >> 32))), strategy);
            return s ? double(s->li.x) * std::max(0.0f, s->wi.y) / s->pdf : 0.0;
          },
          100000);
      const auto t = test::t_test(e, 2.0 * expected);
      EXPECT_TRUE(t.passed) << "h " << h << " strategy " << int(strategy) << ": " << t.report;
    }
  }
}

TEST(QuadLight, EmitsOnTheNormalSideOnly) {
  const Case c = square_above("", 1.0f);
  const QuadLight light(c.corner, c.eu, c.ev, Rgb(3.0f));
  EXPECT_EQ(light.normal(), Vec3(0, -1, 0));
  const auto below = test::hit_triangles(test::quad_triangles(c.corner, c.eu, c.ev), Vec3(0.0f), Vec3(0, 1, 0));
  ASSERT_TRUE(below);
  EXPECT_EQ(light.le(Vec3(0, 1, 0), *below), Rgb(3.0f));
  const ShadingPoint above{Vec3(0, 2, 0), Vec3(0, -1, 0), Vec3(0, -1, 0)};
  const auto from_above = test::hit_triangles(test::quad_triangles(c.corner, c.eu, c.ev), above.p, Vec3(0, -1, 0));
  ASSERT_TRUE(from_above);
  EXPECT_EQ(light.le(Vec3(0, -1, 0), *from_above), Rgb(0.0f));
  for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
    EXPECT_FALSE(light.sample_li(above, Vec2(0.5f), strategy));
    EXPECT_EQ(light.pdf_li(above, Vec3(0, -1, 0), *from_above, strategy), 0.0f);
  }
  EXPECT_NEAR(light.power(), M_PI * luminance(Rgb(3.0f)), 1e-4);
}

TEST(QuadLight, FromSceneSeenFromTheFrontOnly) {
  const auto scene_looking = [](const char* position) {
    return test::scene_from_json(std::string(R"({
      "camera": {"position": )") + position + R"(, "look_at": [0, 0, 0], "fov_y": 2, "resolution": [1, 1]},
      "lights": [{"type": "quad", "corner": [-1, -1, 0], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0], "radiance": 5}]})");
  };
  RenderOptions options;
  options.spp = 4;
  options.quiet = true;
  options.threads = 1;
  const Scene front = scene_looking("[0, 0, 3]");  // edge_u x edge_v = +z
  ASSERT_NE(dynamic_cast<const QuadLight*>(front.lights.at(0).get()), nullptr);
  EXPECT_NEAR(test::render_pixel(front, options).mean, 5.0, 1e-5);
  EXPECT_NEAR(test::render_pixel(scene_looking("[0, 0, -3]"), options).mean, 0.0, 1e-6);
}

TEST(QuadLight, SampleLiNIsSampleLiValueForValue) {
  // Every case of sample_li_n (the warp set up once per receiver): float and
  // double spherical rectangles, the two triangles, the fallback to area,
  // a receiver behind the light; value for value against sample_li.
  std::vector<Case> all = cases();
  all.push_back(square_above("double map", 60.0f));  // Omega ~ 3e-4 < kMinFloatRectangleSolidAngle
  all.push_back({"behind", Vec3(-0.5f, -1, -0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), kUp});
  constexpr size_t kCount = 37;  // more than one chunk of points
  std::vector<Vec2> u(kCount);
  for (size_t i = 0; i < kCount; ++i) {
    const uint64_t k = hash_values(uint64_t(i), 91u);
    u[i] = Vec2(float(k & 0xffffff) * 0x1p-24f, float((k >> 24) & 0xffffff) * 0x1p-24f);
  }
  u[0] = Vec2(0.0f);
  u[1] = Vec2(kOneMinusEpsilon);
  for (const Case& c : all) {
    const QuadLight light(c.corner, c.eu, c.ev, Rgb(2.0f));
    for (LightStrategy strategy : {LightStrategy::Best, LightStrategy::Area}) {
      std::vector<std::optional<LightSample>> batch(kCount);
      light.sample_li_n(c.sp, u, strategy, batch);
      for (size_t i = 0; i < kCount; ++i) {
        SCOPED_TRACE(std::string(c.name) + " strategy " + std::to_string(int(strategy)) + " u " + std::to_string(i));
        const auto one = light.sample_li(c.sp, u[i], strategy);
        ASSERT_EQ(one.has_value(), batch[i].has_value());
        if (!one) continue;
        EXPECT_EQ(one->wi, batch[i]->wi);
        EXPECT_EQ(one->pdf, batch[i]->pdf);
        EXPECT_EQ(one->dist, batch[i]->dist);
        EXPECT_EQ(one->li, batch[i]->li);
      }
    }
  }
}

TEST(QuadLight, BadInput) {
  try {
    test::scene_from_json(R"({"camera": {}, "lights": [{"type": "quad", "corner": [0, 0, 0],
        "edge_u": [1, 0, 0], "edge_v": [2, 0, 0], "radiance": 1}]})");
    ADD_FAILURE() << "no error for a zero-area quad";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lights[0].edge_v"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace radiant
