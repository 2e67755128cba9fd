// Ashikhmin-Shirley: the half-vector density's normalization, sampling
// against the pdf (anisotropic, sharp, grazing), reciprocity, energy
// conservation, the coupled diffuse term's closed-form albedo (quadrature,
// sampling and a white-furnace render of the term alone) and the direction
// in which a brushed sphere's highlight stretches.
#include "bsdfs/ashikhmin_shirley.h"

#include "bsdf_check.h"
#include "support/scene_support.h"

#include <radiant/error.h>
#include <radiant/hash.h>
#include <radiant/render.h>
#include <radiant/sampling.h>

#include <gtest/gtest.h>

namespace radiant {
namespace {

using test::direction_deg;

TEST(AshikhminShirley, HalfVectorDensityIsNormalized) {
  for (auto [nu, nv] : {std::pair{1.0f, 1.0f}, {10.0f, 100.0f}, {1000.0f, 10.0f}}) {
    const AshikhminShirley as(Rgb(0.0f), Rgb(1.0f), nu, nv);
    const double total = test::integrate_sphere([&](Vec3 h) { return double(as.half_vector_pdf(h)); },
                                                Vec3(0, 0, 1), 2048, 512);
    EXPECT_NEAR(total, 1.0, 2e-3) << nu << " " << nv;
  }
}

TEST(AshikhminShirley, Chi2SamplingMatchesPdf) {
  struct Case {
    float nu, nv;
    double angle;
  };
  std::vector<Case> cases;
  for (double a : {0.0, 30.0, 60.0, 85.0}) {
    cases.push_back({10.0f, 10.0f, a});
    cases.push_back({100.0f, 10.0f, a});
    cases.push_back({5.0f, 200.0f, a});
  }
  test::Chi2Options o;
  o.tests = int(cases.size());
  for (const Case& c : cases) {
    const AshikhminShirley as(Rgb(0.4f, 0.3f, 0.2f), Rgb(0.2f), c.nu, c.nv);
    o.sub = c.angle >= 80.0 ? 64 : 24;
    const auto r = test::chi2_bsdf(as, direction_deg(c.angle, 20.0), o);
    EXPECT_TRUE(r.passed) << "nu " << c.nu << " nv " << c.nv << " at " << c.angle << ": " << r.report;
  }
}

TEST(AshikhminShirley, Chi2SharpLobeZoomedOnMirror) {
  test::Chi2Options o;
  o.tests = 2;
  o.sub = 64;
  o.theta_bins = o.phi_bins = 21;
  const AshikhminShirley as(Rgb(0.1f), Rgb(0.6f), 1000.0f, 3000.0f);
  for (double a : {30.0, 80.0}) {
    const Vec3 wo = direction_deg(a, 40.0);
    const auto r = test::chi2_bsdf_zoomed(as, wo, Vec3(-wo.x, -wo.y, wo.z), std::acos(1.0 - 24.0 / 1000.0), o);
    EXPECT_TRUE(r.passed) << "at " << a << ": " << r.report;
  }
}

TEST(AshikhminShirley, SamplePdfAndValueMatchQueries) {
  for (auto [nu, nv] : {std::pair{0.0f, 0.0f}, {10.0f, 10.0f}, {1000.0f, 20.0f}}) {
    const AshikhminShirley as(Rgb(0.3f), Rgb(0.05f, 0.3f, 0.9f), nu, nv);
    for (double a : {0.0, 45.0, 80.0, 89.0}) test::expect_sample_consistent(as, direction_deg(a, 10.0), 5000);
  }
}

TEST(AshikhminShirley, Reciprocal) {
  const AshikhminShirley as(Rgb(0.6f), Rgb(0.1f, 0.4f, 0.9f), 30.0f, 300.0f);
  test::expect_reciprocal(as, 51);
}

TEST(AshikhminShirley, DirectionalAlbedoAtMostOneUpTo89Degrees) {
  // Rd = 1 with the Rs that leaves the most diffuse, Rs = 1 alone.
  for (float rs : {0.0f, 0.05f, 0.5f, 1.0f}) {
    for (auto [nu, nv] : {std::pair{1.0f, 1.0f}, {10.0f, 10.0f}, {100.0f, 1000.0f}, {10000.0f, 10000.0f}}) {
      const AshikhminShirley as(Rgb(1.0f), Rgb(rs), nu, nv);
      for (double a : {0.0, 30.0, 60.0, 80.0, 89.0}) {
        const Vec3 wo = direction_deg(a, 30.0);
        const double albedo = test::directional_albedo(as, wo, Vec3(-wo.x, -wo.y, wo.z), 512, 128).x;
        EXPECT_LE(albedo, 1.0 + 2e-3) << "Rs " << rs << " nu " << nu << " nv " << nv << " at " << a;
      }
    }
  }
}

TEST(AshikhminShirley, DiffuseTermAlbedoMatchesClosedForm) {
  const Rgb rd(0.8f), rs(0.3f);
  const AshikhminShirley as(rd, rs, 50.0f, 50.0f);
  // The term alone, through the renderer: a BSDF of just eval_diffuse,
  // sampled by the cosine-weighted hemisphere.
  struct DiffuseOnly final : Bsdf {
    const AshikhminShirley& b;
    explicit DiffuseOnly(const AshikhminShirley& a) : b(a) {}
    Rgb eval(Vec3 wo, Vec3 wi) const override { return b.eval_diffuse(wo, wi); }
    std::optional<BsdfSample> sample(Vec3 wo, float, Vec2 u) const override {
      const Vec3 wi = square_to_cosine_hemisphere(u);
      if (wo.z <= 0.0f || wi.z <= 0.0f) return std::nullopt;
      return BsdfSample{eval(wo, wi), wi, cosine_hemisphere_pdf(wi)};
    }
    float pdf(Vec3 wo, Vec3 wi) const override { return same_hemisphere_above(wo, wi) ? cosine_hemisphere_pdf(wi) : 0.0f; }
    Rgb diffuse_albedo() const override { return b.diffuse(); }
    std::string name() const override { return "as-diffuse"; }
  } diffuse(as);
  for (double a : {0.0, 30.0, 60.0, 85.0}) {
    const double c = std::cos(a * M_PI / 180.0);
    const double expected = 0.8 * 0.7 * (1.0 - std::pow(1.0 - c / 2.0, 5));
    const Vec3 wo = direction_deg(a);
    const double quad = test::integrate_sphere(
        [&](Vec3 wi) { return wi.z > 0.0f ? double(as.eval_diffuse(wo, wi).x) * wi.z : 0.0; }, Vec3(0, 0, 1), 1024, 64);
    EXPECT_NEAR(quad, expected, 1e-4) << a;
    const auto r = test::t_test(test::white_furnace(diffuse, a, 4096, Estimator::Mis), expected);
    EXPECT_TRUE(r.passed) << a << ": " << r.report;
  }
  // Without the (1 - Rs) coupling the render would be rejected.
  EXPECT_FALSE(test::t_test(test::white_furnace(diffuse, 30.0, 4096), 0.8 * (1.0 - std::pow(1.0 - 0.433, 5))).passed);
}

Image brushed_sphere(float nu, float nv, const std::string& shape_extra = "") {
  // The sphere's tangent at the point facing the camera is +x (longitude
  // about y), so nu acts horizontally and nv vertically in the image.
  char buf[256];
  std::snprintf(buf, sizeof buf,
                R"({"type": "ashikhmin_shirley", "diffuse": 0, "specular": 0.5, "nu": %g, "nv": %g})", nu, nv);
  return test::highlight_image(buf, shape_extra);
}

TEST(AshikhminShirley, BrushedSphereHighlightStretchesAlongTheSmallerExponent) {
  const auto [wx, wy] = test::highlight_extent(brushed_sphere(1000.0f, 50.0f));
  EXPECT_GT(wy, 2 * wx) << "nu 1000 along the tangent, nv 50 across: " << wx << " x " << wy;
  const auto [sx, sy] = test::highlight_extent(brushed_sphere(50.0f, 1000.0f));
  EXPECT_GT(sx, 2 * sy) << "swapped: " << sx << " x " << sy;
  const auto [ix, iy] = test::highlight_extent(brushed_sphere(200.0f, 200.0f));
  EXPECT_LE(std::abs(ix - iy), 2) << "isotropic: " << ix << " x " << iy;
  EXPECT_GE(wx, 2);  // resolved, not a single pixel
  RecordProperty("extent_nu1000_nv50", std::to_string(wx) + "x" + std::to_string(wy));
  RecordProperty("extent_nu50_nv1000", std::to_string(sx) + "x" + std::to_string(sy));
  RecordProperty("extent_isotropic200", std::to_string(ix) + "x" + std::to_string(iy));
}

TEST(AshikhminShirley, SceneTangentTurnsTheBrushing) {
  // "tangent": [0, 1, 0] on the shape: the tangent at the facing point is
  // now vertical, so nu 1000 narrows the highlight vertically.
  const auto [wx, wy] = test::highlight_extent(brushed_sphere(1000.0f, 50.0f, R"(, "tangent": [0, 1, 0])"));
  EXPECT_GT(wx, 2 * wy) << wx << " x " << wy;
  // On a quad the tangent replaces edge_u (which the UVs also give).
  const auto quad = [](const std::string& extra) {
    return test::scene_from_json(R"({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov_y": 1e-7,
        "resolution": [1, 1]},
      "materials": {"m": {"type": "ashikhmin_shirley", "diffuse": 0, "specular": 0.5, "nu": 10, "nv": 400}},
      "shapes": [{"type": "quad", "corner": [-1, -1, 0], "edge_u": [2, 0, 0], "edge_v": [0, 2, 0],
                  "material": "m")" + extra + R"(}],
      "lights": [{"type": "point", "position": [1.2, 0.3, 2], "intensity": 1}]})");
  };
  RenderOptions o;
  o.spp = 1;
  o.threads = 1;
  const double along_u = test::render_pixel(quad(""), o).mean;
  const double along_x = test::render_pixel(quad(R"(, "tangent": [1, 0, 0])"), o).mean;
  const double along_y = test::render_pixel(quad(R"(, "tangent": [0, 1, 0])"), o).mean;
  EXPECT_NEAR(along_x, along_u, 1e-5 * along_u);
  EXPECT_GT(std::abs(along_y - along_x), 0.1 * along_x);
  EXPECT_THROW(quad(R"(, "tangent": [0, 0, 0])"), InputError);
}

TEST(AshikhminShirley, BadParameters) {
  const auto build = [](const std::string& m) {
    return test::scene_from_json(R"({"camera": {"resolution": [1, 1]}, "materials": {"m": )" + m + "}}");
  };
  EXPECT_NO_THROW(build(R"({"type": "ashikhmin_shirley", "diffuse": 1, "specular": 1, "nu": 10, "nv": 1000})"));
  EXPECT_THROW(build(R"({"type": "ashikhmin_shirley", "nu": -1})"), InputError);
  EXPECT_THROW(build(R"({"type": "ashikhmin_shirley", "diffuse": 1.1})"), InputError);
  EXPECT_THROW(build(R"({"type": "ashikhmin_shirley", "exponent": 10})"), InputError);
}

}  // namespace
}  // namespace radiant
