// Error metrics between two images, the false-colour error map with its
// colour bar, and the z-test against a reference's standard-error AOV. Used
// by `radiant compare`, `radiant converge` and the stability driver.
// All quantities are in the images' own units (radiance for radiant's EXRs).
#pragma once

#include <radiant/film.h>

#include <nlohmann/json.hpp>

#include <array>
#include <string>

namespace radiant {

// Over n values: MSE = mean (a-b)^2, RMSE = sqrt(MSE), relative MSE =
// mean (a-b)^2 / (b^2 + 1e-2), MAE = mean |a-b|, max = max |a-b|. A
// non-finite value of a makes the metrics non-finite (it is counted too).
struct ErrorMetrics {
  double mse = 0.0, rmse = 0.0, rel_mse = 0.0, mae = 0.0, max_error = 0.0;
  size_t count = 0, nonfinite = 0;
};

// Per channel R, G, B and overall (all three channels of all pixels).
struct ImageErrors {
  std::array<ErrorMetrics, 3> channel;
  ErrorMetrics overall;
};

// The RGB channels of an image (planes R, G, B), or InputError naming `what`.
std::array<const std::vector<float>*, 3> rgb_planes(const Image& image, const std::string& what);

// Compares a (test) against b (reference). Throws InputError when the sizes
// differ or a channel is missing (naming the files).
ImageErrors compare_images(const Image& a, const Image& b, const std::string& name_a, const std::string& name_b);

// The z-test: the fraction of pixel channels with |a - b| > z sigma, where
// sigma is b's "stderr.R/G/B" AOV, combined in quadrature with a's when a
// has one too (a's alone when b has none, e.g. b is an analytic image).
// Under the hypothesis that a and b estimate the same image with Gaussian
// errors, the expected fraction is 2 (1 - Phi(z)) for errors known exactly.
// An image whose header says `replicates` R > 1 has its stderr from R
// replicate means, an estimate with R - 1 degrees of freedom: the expected
// fraction is then the Student-t tail 2 P(T_nu > z), nu = R - 1 (for both
// images, Welch-Satterthwaite's nu per pixel channel, averaged). Pixels whose
// stderr is negative (unknown: fewer than 2 samples) are not tested.
struct ZTestResult {
  double z = 3.0;
  double fraction = 0.0;          // of the pixel channels with sigma > 0
  double expected = 0.0;          // 2 (1 - Phi(z)), or the Student-t tail (above)
  size_t tested = 0;              // pixel channels with sigma > 0
  size_t beyond = 0;              // of those, |a - b| > z sigma
  size_t zero_sigma_differ = 0;   // sigma = 0 yet a != b (beyond 1e-5 relative)
  size_t unknown = 0;             // pixel channels with an unknown stderr, not tested
  bool a_has_stderr = false, b_has_stderr = false;
};
std::string sigma_description(const ZTestResult& z);
ZTestResult z_test(const Image& a, const Image& b, double z, const std::string& name_b);
// 2 P(T > z) for Student's t with nu degrees of freedom (nu <= 0 or
// infinite: the normal tail).
double student_two_sided_tail(double z, double nu);

// Per-pixel error for the heatmap.
enum class HeatmapMetric { Absolute, Relative };

// A false-colour RGB image (linear values, ready for write_image to a PNG) of
// the per-pixel error, mean over R, G, B of |a-b| (Absolute) or of
// (a-b)^2/(b^2+1e-2) (Relative), mapped from 0 to `max_value` (<= 0: the
// largest error in the image), with a colour bar and its labels at the right.
Image error_heatmap(const Image& a, const Image& b, HeatmapMetric metric, float max_value);

// The bias of a's image mean against b's: mean over all pixels and RGB of
// a - b, relative to b's mean, and as a z-score with the standard error of
// the mean difference from the stderr AOVs (sqrt(sum stderr^2) / n; 0 when
// neither image has one).
struct BiasResult {
  double mean_a = 0.0, mean_b = 0.0, relative = 0.0, stderr_ = 0.0, z = 0.0;
};
BiasResult image_bias(const Image& a, const Image& b);

nlohmann::json to_json(const ErrorMetrics& m);
nlohmann::json to_json(const BiasResult& b);
nlohmann::json to_json(const ImageErrors& e);
nlohmann::json to_json(const ZTestResult& z);

}  // namespace radiant
