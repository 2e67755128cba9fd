#include "support/stats.h"

#include <radiant/hash.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace radiant::test {

double regularized_gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    // Power series: P = x^a e^-x / Gamma(a+1) * sum x^n / ((a+1)...(a+n)).
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return std::exp(log_prefix) * sum;
  }
  // Continued fraction for Q (modified Lentz), P = 1 - Q.
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

double chi2_survival(double statistic, double dof) { return 1.0 - regularized_gamma_p(0.5 * dof, 0.5 * statistic); }

// Regularised incomplete beta I_x(a, b) by its continued fraction.
static double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incomplete_beta(b, a, 1.0 - x);
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double tiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    d = 1.0 + aa * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-15) break;
  }
  return std::exp(log_front) * h / a;
}

double student_t_two_sided_p(double t, double nu) {
  return incomplete_beta(0.5 * nu, 0.5, nu / (nu + t * t));
}

Chi2Result chi2_from_counts(const std::vector<double>& observed, const std::vector<double>& expected, int sample_count,
                            double alpha, int tests) {
  // Pool small cells, then the statistic.
  const int cells = static_cast<int>(expected.size());
  std::vector<int> order(cells);
  for (int i = 0; i < cells; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
  double pooled_obs = 0.0, pooled_exp = 0.0, stat = 0.0;
  int bins = 0;
  for (int i : order) {
    if (expected[i] == 0.0) {
      if (observed[i] > sample_count * 1e-5) {
        Chi2Result r;
        std::ostringstream os;
        os << "cell " << i << " has " << observed[i] << " samples where the pdf expects none";
        r.report = os.str();
        return r;
      }
      continue;
    }
    if (expected[i] < 5.0 || pooled_exp > 0.0 && pooled_exp < 5.0) {
      pooled_obs += observed[i];
      pooled_exp += expected[i];
      if (pooled_exp < 5.0) continue;
      stat += sqr(float(pooled_obs - pooled_exp)) / pooled_exp;
      pooled_obs = pooled_exp = 0.0;
      ++bins;
      continue;
    }
    stat += (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i];
    ++bins;
  }
  if (pooled_exp > 0.0) {
    stat += (pooled_obs - pooled_exp) * (pooled_obs - pooled_exp) / pooled_exp;
    ++bins;
  }
  Chi2Result r;
  r.statistic = stat;
  r.dof = std::max(1, bins - 1);
  r.p_value = chi2_survival(stat, r.dof);
  r.significance = 1.0 - std::pow(1.0 - alpha, 1.0 / std::max(1, tests));
  r.passed = r.p_value > r.significance;
  std::ostringstream os;
  os << "chi2 = " << stat << ", dof = " << r.dof << ", p = " << r.p_value << " (significance " << r.significance << ")";
  r.report = os.str();
  return r;
}

Chi2Result chi2_test(const std::function<std::optional<Vec3>(Vec2 u, float u_extra)>& sample,
                     const std::function<double(Vec3 w)>& pdf, const Chi2Options& o) {
  const int nt = o.theta_bins, np = o.phi_bins, cells = nt * np;
  // Cells are equal in cos(theta) = z from +1 down to -1 and in phi.
  const auto cell_of = [&](Vec3 w) {
    const float z = std::clamp(w.z, -1.0f, 1.0f);
    int it = static_cast<int>((1.0f - z) * 0.5f * nt);
    float phi = std::atan2(w.y, w.x);
    if (phi < 0.0f) phi += kTwoPi;
    int ip = static_cast<int>(phi / kTwoPi * np);
    it = std::clamp(it, 0, nt - 1);
    ip = std::clamp(ip, 0, np - 1);
    return it * np + ip;
  };

  // Observed counts.
  std::vector<double> observed(cells + 1, 0.0);
  for (int i = 0; i < o.sample_count; ++i) {
    const uint64_t h = hash_values(uint64_t(i), o.seed);
    const Vec2 u(bits_to_unit_float(uint32_t(h)), bits_to_unit_float(uint32_t(h >> 32)));
    const float ue = bits_to_unit_float(uint32_t(hash_values(uint64_t(i), o.seed, 99u)));
    const auto w = sample(u, ue);
    if (!w || !is_finite(*w)) {
      observed[cells] += 1.0;
    } else {
      observed[cell_of(glm::normalize(*w))] += 1.0;
    }
  }

  // Expected counts: Simpson's rule over (z, phi) in each cell (dw = dz dphi).
  std::vector<double> expected(cells + 1, 0.0);
  const int s = o.sub % 2 == 0 ? o.sub : o.sub + 1;
  double total = 0.0;
  for (int it = 0; it < nt; ++it) {
    const double z1 = 1.0 - 2.0 * it / nt, z0 = 1.0 - 2.0 * (it + 1) / nt;
    for (int ip = 0; ip < np; ++ip) {
      const double p0 = 2.0 * M_PI * ip / np, p1 = 2.0 * M_PI * (ip + 1) / np;
      const double hz = (z1 - z0) / s, hp = (p1 - p0) / s;
      double sum = 0.0;
      for (int a = 0; a <= s; ++a) {
        const double wa = (a == 0 || a == s) ? 1.0 : (a % 2 ? 4.0 : 2.0);
        const double z = z0 + a * hz, r = std::sqrt(std::max(0.0, 1.0 - z * z));
        for (int b = 0; b <= s; ++b) {
          const double wb = (b == 0 || b == s) ? 1.0 : (b % 2 ? 4.0 : 2.0);
          const double phi = p0 + b * hp;
          sum += wa * wb * pdf(Vec3(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z)));
        }
      }
      const double integral = sum * hz * hp / 9.0;
      expected[it * np + ip] = integral * o.sample_count;
      total += integral;
    }
  }
  expected[cells] = std::max(0.0, 1.0 - total) * o.sample_count;

  Chi2Result r = chi2_from_counts(observed, expected, o.sample_count, o.alpha, o.tests);
  if (r.dof == 0.0) return r;  // samples where the pdf expects none
  std::ostringstream os;
  os << r.report << ", pdf integral = " << total << ", failed samples = " << observed[cells];
  if (!r.passed) {
    os << "\nrow: observed/expected per phi cell\n";
    for (int it = 0; it < nt; ++it) {
      for (int ip = 0; ip < np; ++ip) os << observed[it * np + ip] << "/" << std::lround(expected[it * np + ip]) << " ";
      os << "\n";
    }
  }
  r.report = os.str();
  return r;
}

Estimate estimate_of(const std::function<double(size_t i)>& sample, size_t n) {
  double mean = 0.0, m2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double x = sample(i), d = x - mean;
    mean += d / double(i + 1);
    m2 += d * (x - mean);
  }
  Estimate e;
  e.n = n;
  e.mean = mean;
  e.stderr_ = n > 1 ? std::sqrt(m2 / (double(n) * double(n - 1))) : 0.0;
  return e;
}

TTestResult t_test(const Estimate& e, double reference, double alpha) {
  TTestResult r;
  std::ostringstream os;
  if (e.stderr_ == 0.0) {
    const double rel = std::abs(e.mean - reference) / std::max(std::abs(reference), 1e-30);
    r.passed = rel < 1e-5 || std::abs(e.mean - reference) < 1e-12;
    os << "zero variance: mean " << e.mean << " vs " << reference << " (relative error " << rel << ")";
  } else {
    r.t = (e.mean - reference) / e.stderr_;
    r.p_value = student_t_two_sided_p(r.t, double(e.n > 1 ? e.n - 1 : 1));
    r.passed = r.p_value > alpha;
    os << "mean " << e.mean << " +- " << e.stderr_ << " vs " << reference << ": t = " << r.t << ", p = " << r.p_value
       << " (alpha " << alpha << ")";
  }
  r.report = os.str();
  return r;
}

}  // namespace radiant::test
