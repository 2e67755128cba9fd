// Micro-benchmarks of every BSDF of src/bsdfs/: eval(), pdf() and sample()
// for a handful of fixed viewing directions wo (normal incidence, 60 degrees
// and grazing 85 degrees from the normal, at azimuth 0.3 rad so that the
// anisotropic models are off their axes). The materials:
//   lambert                     albedo 0.6
//   phong/{classic,modified,normalized}        kd 0.3, ks 0.5, exponent 40
//   blinn_phong/{classic,modified,normalized}  kd 0.3, ks 0.5, exponent 40
//   ashikhmin_shirley           Rd 0.5, Rs 0.05, nu = nv = 100
//   ashikhmin_shirley/aniso     Rd 0.5, Rs 0.05, nu 10, nv 1000
//   ggx                         diffuse 0.5, F0 0.04, alpha 0.2
//   ggx/aniso                   diffuse 0.5, F0 0.04, alpha_u 0.1, alpha_v 0.4
//   ggx/metal                   no base, F0 0.9, alpha 0.3 (the lobe only)
// Each is called through a Bsdf pointer, as the integrators do (a virtual
// call). eval() and pdf() take wi from a precomputed array of 1024
// directions for that wo: every other one is the BSDF's own sample (so the
// specular lobe is exercised) and the rest are cosine-weighted over the
// hemisphere (as light samples arrive). sample() takes (u_lobe, u) from a
// precomputed array of 1024 uniform triples, so the random number generator
// is not what is measured. Items = calls; the label names the routine.
//
// Run:
//   build/radiant_bench --benchmark_filter='^BM_MicroBsdf'
//   build/radiant_bench --benchmark_filter='^BM_Micro' --benchmark_out=micro.json --benchmark_out_format=json
//   /usr/bin/python3 bench/micro/micro_table.py micro.json
#include <radiant/bsdf.h>
#include <radiant/sampling.h>

#include "bsdfs/ashikhmin_shirley.h"
#include "bsdfs/blinn_phong.h"
#include "bsdfs/ggx.h"
#include "bsdfs/lambert.h"
#include "bsdfs/phong.h"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace radiant {
namespace {

constexpr size_t kCount = 1024;  // inputs per case (a power of two)
constexpr size_t kMask = kCount - 1;
constexpr double kMinTime = 0.05;  // seconds per case
constexpr std::array<int, 3> kThetaDegrees = {0, 60, 85};

struct Material {
  std::string label;  // the BSDF's name plus a variant tag where two share one
  std::unique_ptr<Bsdf> bsdf;
};

// Built once, on first use.
const std::vector<Material>& materials() {
  static const std::vector<Material> list = [] {
    std::vector<Material> m;
    const auto add = [&](std::unique_ptr<Bsdf> b, const std::string& tag = "") {
      std::string label = b->name() + tag;
      m.push_back({label, std::move(b)});
    };
    add(std::make_unique<Lambert>(Rgb(0.6f)));
    for (PhongVariant v : {PhongVariant::Classic, PhongVariant::Modified, PhongVariant::Normalized}) {
      add(std::make_unique<Phong>(Rgb(0.3f), Rgb(0.5f), 40.0f, v));
    }
    for (PhongVariant v : {PhongVariant::Classic, PhongVariant::Modified, PhongVariant::Normalized}) {
      add(std::make_unique<BlinnPhong>(Rgb(0.3f), Rgb(0.5f), 40.0f, v));
    }
    add(std::make_unique<AshikhminShirley>(Rgb(0.5f), Rgb(0.05f), 100.0f, 100.0f));
    add(std::make_unique<AshikhminShirley>(Rgb(0.5f), Rgb(0.05f), 10.0f, 1000.0f), "/aniso");
    add(std::make_unique<Ggx>(Rgb(0.5f), Rgb(0.04f), 0.2f, 0.2f));
    add(std::make_unique<Ggx>(Rgb(0.5f), Rgb(0.04f), 0.1f, 0.4f), "/aniso");
    add(std::make_unique<Ggx>(Rgb(0.0f), Rgb(0.9f), 0.3f, 0.3f), "/metal");
    return m;
  }();
  return list;
}

Vec3 view_direction(int theta_degrees) {
  const float theta = radians(float(theta_degrees)), phi = 0.3f;
  return glm::normalize(Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)));
}

// (u_lobe, u.x, u.y) triples.
const std::vector<Vec3>& uniform_triples() {
  static const std::vector<Vec3> u = [] {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    std::vector<Vec3> out(kCount);
    for (Vec3& t : out) {
      t = Vec3(uni(rng), uni(rng), uni(rng));
      t = glm::min(t, Vec3(kOneMinusEpsilon));
    }
    return out;
  }();
  return u;
}

// The wi array for (bsdf, wo): own samples interleaved with cosine-weighted
// directions (an own sample that fails is replaced by a cosine one).
std::vector<Vec3> incident_directions(const Bsdf& bsdf, Vec3 wo) {
  const auto& u = uniform_triples();
  std::vector<Vec3> wi(kCount);
  for (size_t i = 0; i < kCount; ++i) {
    const Vec3 cosine = square_to_cosine_hemisphere(Vec2(u[i].y, u[i].z));
    wi[i] = cosine;
    if (i % 2 == 0) {
      if (const auto s = bsdf.sample(wo, u[i].x, Vec2(u[i].z, u[i].y))) wi[i] = s->wi;
    }
  }
  return wi;
}

enum class Op { Eval, Pdf, Sample };

void bench_bsdf(benchmark::State& state, int material, int theta_degrees, Op op) {
  const Material& m = materials()[material];
  const Bsdf* bsdf = m.bsdf.get();
  const Vec3 wo = view_direction(theta_degrees);
  const std::vector<Vec3> wi = incident_directions(*bsdf, wo);
  const std::vector<Vec3>& u = uniform_triples();
  size_t i = 0;
  switch (op) {
    case Op::Eval:
      for (auto _ : state) {
        benchmark::DoNotOptimize(bsdf->eval(wo, wi[i]));
        i = (i + 1) & kMask;
      }
      break;
    case Op::Pdf:
      for (auto _ : state) {
        benchmark::DoNotOptimize(bsdf->pdf(wo, wi[i]));
        i = (i + 1) & kMask;
      }
      break;
    case Op::Sample:
      for (auto _ : state) {
        benchmark::DoNotOptimize(bsdf->sample(wo, u[i].x, Vec2(u[i].y, u[i].z)));
        i = (i + 1) & kMask;
      }
      break;
  }
  static const char* const kOpNames[] = {"eval", "pdf", "sample"};
  state.SetItemsProcessed(int64_t(state.iterations()));
  state.SetLabel("bsdf " + m.label + " " + kOpNames[int(op)] + " wo=" + std::to_string(theta_degrees) + "deg");
}

const bool kRegistered = [] {
  // The names need the materials' labels; building the few BSDFs at start-up
  // costs microseconds.
  static const char* const kOpNames[] = {"eval", "pdf", "sample"};
  for (int k = 0; k < int(materials().size()); ++k) {
    for (Op op : {Op::Eval, Op::Pdf, Op::Sample}) {
      for (int theta : kThetaDegrees) {
        const std::string name = "BM_MicroBsdf/" + materials()[k].label + "/" + kOpNames[int(op)] +
                                 "/wo=" + std::to_string(theta) + "deg";
        benchmark::RegisterBenchmark(name.c_str(), bench_bsdf, k, theta, op)->MinTime(kMinTime);
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace radiant
