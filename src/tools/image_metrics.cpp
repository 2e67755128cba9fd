#include "tools/image_metrics.h"

#include <radiant/error.h>

#include "tools/raster.h"

#include <cmath>
#include <map>

namespace radiant {

namespace {

constexpr double kRelEpsilon = 1e-2;  // (a-b)^2 / (b^2 + 1e-2)

struct Accumulator {
  double se = 0.0, rel = 0.0, ae = 0.0, max = 0.0;
  size_t n = 0, nonfinite = 0;
  void add(double a, double b) {
    const double d = a - b;
    ++n;
    if (!std::isfinite(a)) ++nonfinite;
    se += d * d;
    rel += d * d / (b * b + kRelEpsilon);
    ae += std::abs(d);
    max = std::isnan(d) ? d : std::max(max, std::abs(d));
  }
  void merge(const Accumulator& o) {
    se += o.se, rel += o.rel, ae += o.ae, n += o.n, nonfinite += o.nonfinite;
    max = std::isnan(o.max) ? o.max : std::max(max, o.max);
  }
  ErrorMetrics metrics() const {
    ErrorMetrics m;
    m.count = n;
    m.nonfinite = nonfinite;
    if (n == 0) return m;
    m.mse = se / double(n);
    m.rmse = std::sqrt(m.mse);
    m.rel_mse = rel / double(n);
    m.mae = ae / double(n);
    m.max_error = max;
    return m;
  }
};

// Standard normal upper tail Q(z) = 1 - Phi(z).
double normal_upper_tail(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(std::to_string(v)); }

}  // namespace

std::array<const std::vector<float>*, 3> rgb_planes(const Image& image, const std::string& what) {
  std::array<const std::vector<float>*, 3> out{};
  const char* names[3] = {"R", "G", "B"};
  for (int c = 0; c < 3; ++c) {
    const int i = image.channel(names[c]);
    if (i < 0) throw InputError(what + ": has no channel " + names[c]);
    out[c] = &image.planes[i];
  }
  return out;
}

ImageErrors compare_images(const Image& a, const Image& b, const std::string& name_a, const std::string& name_b) {
  if (a.width != b.width || a.height != b.height) {
    throw InputError(name_a + " is " + std::to_string(a.width) + "x" + std::to_string(a.height) + " but " + name_b +
                     " is " + std::to_string(b.width) + "x" + std::to_string(b.height) + ": sizes must match");
  }
  const auto pa = rgb_planes(a, name_a), pb = rgb_planes(b, name_b);
  ImageErrors out;
  Accumulator all;
  for (int c = 0; c < 3; ++c) {
    Accumulator acc;
    for (size_t i = 0; i < pa[c]->size(); ++i) acc.add((*pa[c])[i], (*pb[c])[i]);
    out.channel[c] = acc.metrics();
    all.merge(acc);
  }
  out.overall = all.metrics();
  return out;
}

double student_two_sided_tail(double z, double nu) {
  if (!(nu > 0.0) || !std::isfinite(nu) || nu > 1e4) return 2.0 * normal_upper_tail(z);
  // 1 - 2 * integral_0^z of the t density, by Simpson's rule.
  const double norm = std::exp(std::lgamma(0.5 * (nu + 1.0)) - std::lgamma(0.5 * nu)) / std::sqrt(nu * M_PI);
  const auto density = [nu, norm](double t) { return norm * std::pow(1.0 + t * t / nu, -0.5 * (nu + 1.0)); };
  const int steps = 400;
  const double h = z / steps;
  double sum = density(0.0) + density(z);
  for (int k = 1; k < steps; ++k) sum += (k % 2 ? 4.0 : 2.0) * density(k * h);
  return std::max(0.0, 1.0 - 2.0 * sum * h / 3.0);
}

namespace {

// The degrees of freedom of an image's stderr AOV: R - 1 with R > 1
// replicates, else treated as known (infinite).
// The degrees of freedom of a pixel's standard error: one less than the
// replicates that hold samples, which are fewer than R when spp < R.
double stderr_dof(const Image& im) {
  const auto it = im.metadata.find("replicates");
  if (it == im.metadata.end()) return INFINITY;
  try {
    int r = std::stoi(it->second);
    const auto spp = im.metadata.find("spp");
    if (spp != im.metadata.end()) r = std::min(r, std::stoi(spp->second));
    return r > 1 ? double(r - 1) : INFINITY;
  } catch (const std::exception&) {
    return INFINITY;
  }
}

}  // namespace

ZTestResult z_test(const Image& a, const Image& b, double z, const std::string& name_b) {
  const auto has_stderr = [](const Image& im) {
    const int s = im.channel("stderr.R");
    return s >= 0 && im.channel("stderr.G") == s + 1 && im.channel("stderr.B") == s + 2;
  };
  ZTestResult r;
  r.a_has_stderr = has_stderr(a);
  r.b_has_stderr = has_stderr(b);
  if (!r.b_has_stderr && !r.a_has_stderr) {
    throw InputError(name_b + ": --z-test needs the stderr AOV (stderr.R/G/B; render it with --aov stderr)");
  }
  const int sa = a.channel("stderr.R"), sb = b.channel("stderr.R");
  const auto pa = rgb_planes(a, "first image"), pb = rgb_planes(b, name_b);
  const double nu_a = stderr_dof(a), nu_b = stderr_dof(b);
  // The expected tail for each (rounded) number of degrees of freedom.
  std::map<long, double> tails;
  const auto tail = [&](double nu) {
    const long key = std::isfinite(nu) ? std::lround(std::min(nu, 1e5)) : -1;
    const auto it = tails.find(key);
    if (it != tails.end()) return it->second;
    return tails[key] = student_two_sided_tail(z, key < 0 ? INFINITY : double(key));
  };
  r.z = z;
  double expected_sum = 0.0;
  for (int c = 0; c < 3; ++c) {
    for (size_t i = 0; i < pa[c]->size(); ++i) {
      const double va = (*pa[c])[i], vb = (*pb[c])[i];
      const double ea = r.a_has_stderr ? a.planes[sa + c][i] : 0.0, eb = r.b_has_stderr ? b.planes[sb + c][i] : 0.0;
      if (ea < 0.0 || eb < 0.0) {
        ++r.unknown;
        continue;
      }
      const double var = ea * ea + eb * eb;
      const double d = std::abs(va - vb);
      if (var > 0.0) {
        ++r.tested;
        if (!(d <= z * std::sqrt(var))) ++r.beyond;
        // Welch-Satterthwaite: nu = var^2 / sum (var_k^2 / nu_k).
        const double denom = (std::isfinite(nu_a) ? ea * ea * ea * ea / nu_a : 0.0) +
                             (std::isfinite(nu_b) ? eb * eb * eb * eb / nu_b : 0.0);
        expected_sum += tail(denom > 0.0 ? var * var / denom : INFINITY);
      } else if (!(d <= 1e-5 * std::max(std::abs(vb), 1e-6))) {
        ++r.zero_sigma_differ;
      }
    }
  }
  r.fraction = r.tested ? double(r.beyond) / double(r.tested) : 0.0;
  r.expected = r.tested ? expected_sum / double(r.tested) : 2.0 * normal_upper_tail(z);
  return r;
}

Image error_heatmap(const Image& a, const Image& b, HeatmapMetric metric, float max_value) {
  compare_images(a, b, "first image", "second image");  // checks sizes and channels
  const auto pa = rgb_planes(a, "first image"), pb = rgb_planes(b, "second image");
  const int w = a.width, h = a.height;
  std::vector<float> err(size_t(w) * h, 0.0f);
  float largest = 0.0f;
  for (size_t i = 0; i < err.size(); ++i) {
    double e = 0.0;
    for (int c = 0; c < 3; ++c) {
      const double d = double((*pa[c])[i]) - (*pb[c])[i], ref = (*pb[c])[i];
      e += metric == HeatmapMetric::Absolute ? std::abs(d) : d * d / (ref * ref + kRelEpsilon);
    }
    err[i] = float(e / 3.0);
    if (std::isfinite(err[i])) largest = std::max(largest, err[i]);
  }
  const float top = max_value > 0.0f ? max_value : (largest > 0.0f ? largest : 1.0f);

  // Layout: the map, a gap, the bar, tick labels; at least 96 px tall so
  // the labels fit.
  const int scale = 2, glyph_h = 5 * scale;
  const std::string labels[3] = {short_number(top), short_number(top / 2), "0"};
  const std::string title = metric == HeatmapMetric::Absolute ? "abs" : "rel";
  int label_w = Canvas::text_width(title, scale);
  for (const auto& l : labels) label_w = std::max(label_w, Canvas::text_width(l, scale));
  const int gap = 8, bar_w = 14, pad = 6;
  const int canvas_h = std::max(h, 96), canvas_w = w + gap + bar_w + pad + label_w + pad;
  Canvas canvas(canvas_w, canvas_h, Rgb(0.12f));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) canvas.set(x, y, heat_colour(err[size_t(y) * w + x] / top));

  // The colour bar from 0 (bottom) to top, with three labels.
  const int bar_x = w + gap, bar_top = glyph_h + 4, bar_bottom = canvas_h - glyph_h / 2 - 2;
  for (int y = bar_top; y < bar_bottom; ++y) {
    const float t = 1.0f - float(y - bar_top) / float(std::max(1, bar_bottom - bar_top - 1));
    canvas.fill_rect(bar_x, y, bar_x + bar_w, y + 1, heat_colour(t));
  }
  const int lx = bar_x + bar_w + pad;
  canvas.text(bar_x, 1, title, Rgb(0.9f), scale);
  const int ys[3] = {bar_top, (bar_top + bar_bottom) / 2, bar_bottom - 1};
  for (int k = 0; k < 3; ++k) {
    canvas.fill_rect(bar_x + bar_w, ys[k], lx - 1, ys[k] + 1, Rgb(0.9f));
    canvas.text(lx, std::clamp(ys[k] - glyph_h / 2, 0, canvas_h - glyph_h), labels[k], Rgb(0.9f), scale);
  }
  return canvas.to_image();
}

BiasResult image_bias(const Image& a, const Image& b) {
  const auto pa = rgb_planes(a, "first image"), pb = rgb_planes(b, "second image");
  double sa = 0.0, sb = 0.0, var = 0.0;
  size_t n = 0;
  const char* se[3] = {"stderr.R", "stderr.G", "stderr.B"};
  for (int c = 0; c < 3; ++c) {
    const int ia = a.channel(se[c]), ib = b.channel(se[c]);
    for (size_t i = 0; i < pa[c]->size(); ++i) {
      sa += (*pa[c])[i];
      sb += (*pb[c])[i];
      // An unknown stderr (negative) adds nothing it could claim.
      if (ia >= 0 && a.planes[ia][i] > 0.0f) var += sqr(a.planes[ia][i]);
      if (ib >= 0 && b.planes[ib][i] > 0.0f) var += sqr(b.planes[ib][i]);
      ++n;
    }
  }
  BiasResult r;
  if (n == 0) return r;
  r.mean_a = sa / double(n);
  r.mean_b = sb / double(n);
  r.relative = r.mean_b != 0.0 ? (r.mean_a - r.mean_b) / std::abs(r.mean_b) : 0.0;
  r.stderr_ = std::sqrt(var) / double(n);
  r.z = r.stderr_ > 0.0 ? (r.mean_a - r.mean_b) / r.stderr_ : 0.0;
  return r;
}

nlohmann::json to_json(const BiasResult& b) {
  return {{"mean_a", number(b.mean_a)}, {"mean_b", number(b.mean_b)}, {"relative", number(b.relative)},
          {"stderr", number(b.stderr_)}, {"z", number(b.z)}};
}

nlohmann::json to_json(const ErrorMetrics& m) {
  return {{"mse", number(m.mse)},         {"rmse", number(m.rmse)}, {"rel_mse", number(m.rel_mse)},
          {"mae", number(m.mae)},         {"max", number(m.max_error)}, {"count", m.count},
          {"nonfinite", m.nonfinite}};
}

nlohmann::json to_json(const ImageErrors& e) {
  return {{"R", to_json(e.channel[0])},
          {"G", to_json(e.channel[1])},
          {"B", to_json(e.channel[2])},
          {"overall", to_json(e.overall)}};
}

std::string sigma_description(const ZTestResult& z) {
  if (z.a_has_stderr && z.b_has_stderr) return "sqrt(stderr_a^2 + stderr_b^2)";
  return z.b_has_stderr ? "stderr_b" : "stderr_a";
}

nlohmann::json to_json(const ZTestResult& z) {
  return {{"z", z.z},
          {"fraction_beyond", z.fraction},
          {"expected_fraction", z.expected},
          {"tested", z.tested},
          {"beyond", z.beyond},
          {"zero_sigma_differ", z.zero_sigma_differ},
          {"unknown_sigma", z.unknown},
          {"sigma", sigma_description(z)}};
}

}  // namespace radiant
