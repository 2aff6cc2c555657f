#include "stats/weibull.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "stats/descriptive.h"

namespace mearm::stats {

namespace {

// Standard normal quantile (Acklam's rational approximation, |error| < 1.2e-9
// after one Newton step on erfc).
double NormalQuantile(double p) {
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01,  -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - 0.02425) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

}  // namespace

WeibullFit FitWeibull(std::span<const double> x, double confidence) {
  if (x.size() < 2) throw StatsError("weibull fit: needs at least 2 values");
  if (!(confidence > 0.0 && confidence < 1.0)) throw StatsError("weibull fit: confidence must be in (0, 1)");
  const double n = static_cast<double>(x.size());
  std::vector<double> lx(x.size());
  double mean_lx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !std::isfinite(x[i])) {
      throw StatsError("weibull fit: value " + std::to_string(i) + " (" + std::to_string(x[i]) + ") is not positive");
    }
    lx[i] = std::log(x[i]);
    mean_lx += lx[i] / n;
  }
  const auto [lo, hi] = std::minmax_element(lx.begin(), lx.end());
  if (*hi - *lo < 1e-12) throw StatsError("weibull fit: all values are equal");
  // Profile likelihood equation in k, with x scaled by its largest value so
  // that x^k cannot overflow: g(k) = 1/k + mean(ln x) − Σ x^k ln x / Σ x^k.
  // g is decreasing; Newton from the moment estimate, kept in a bracket.
  const double shift = *hi;
  auto g_and_dg = [&](double k, double* dg) {
    double s0 = 0, s1 = 0, s2 = 0;
    for (double l : lx) {
      const double w = std::exp(k * (l - shift));
      s0 += w, s1 += w * l, s2 += w * l * l;
    }
    const double m1 = s1 / s0, m2 = s2 / s0;
    *dg = -1.0 / (k * k) - (m2 - m1 * m1);
    return 1.0 / k + mean_lx - m1;
  };
  double var_lx = 0.0;
  for (double l : lx) var_lx += (l - mean_lx) * (l - mean_lx) / (n - 1);
  double k = std::numbers::pi / std::sqrt(6.0 * var_lx);  // ln x has std π/(k√6)
  double k_lo = 1e-6, k_hi = 1e6;
  WeibullFit fit;
  for (fit.iterations = 1; fit.iterations <= 100; ++fit.iterations) {
    double dg;
    const double g = g_and_dg(k, &dg);
    (g > 0 ? k_lo : k_hi) = k;
    double next = k - g / dg;
    if (!(next > k_lo && next < k_hi)) next = std::sqrt(k_lo * k_hi);
    const bool done = std::abs(next - k) < 1e-12 * k;
    k = next;
    if (done) break;
  }
  double s0 = 0;
  for (double l : lx) s0 += std::exp(k * (l - shift));
  const double scale = std::exp(shift + std::log(s0 / n) / k);
  fit.shape = k;
  fit.scale = scale;
  fit.confidence = confidence;
  // Wald intervals on the log scale; sd(log k̂) = √6/(π√n), sd(log λ̂) from var(λ̂)/λ².
  const double z = NormalQuantile(0.5 + confidence / 2);
  const double gamma = std::numbers::egamma;
  const double sd_log_k = std::sqrt(6.0 / n) / std::numbers::pi;
  const double sd_log_scale =
      std::sqrt((1.0 + 6.0 * (1 - gamma) * (1 - gamma) / (std::numbers::pi * std::numbers::pi)) / n) / k;
  fit.shape_ci = {k * std::exp(-z * sd_log_k), k * std::exp(z * sd_log_k)};
  fit.scale_ci = {scale * std::exp(-z * sd_log_scale), scale * std::exp(z * sd_log_scale)};
  return fit;
}

double WeibullPdf(double x, double k, double scale) {
  if (x < 0) return 0.0;
  const double t = x / scale;
  return k / scale * std::pow(t, k - 1) * std::exp(-std::pow(t, k));
}

double WeibullCdf(double x, double k, double scale) { return x <= 0 ? 0.0 : 1.0 - std::exp(-std::pow(x / scale, k)); }

double WeibullMean(double k, double scale) { return scale * std::tgamma(1 + 1 / k); }

double WeibullStd(double k, double scale) {
  const double g1 = std::tgamma(1 + 1 / k), g2 = std::tgamma(1 + 2 / k);
  return scale * std::sqrt(g2 - g1 * g1);
}

}  // namespace mearm::stats
