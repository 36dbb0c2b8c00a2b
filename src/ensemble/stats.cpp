#include "fbsched/ensemble/stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "fbsched/util/error.hpp"

namespace fbsched::ensemble {
namespace {

std::vector<double> finite(const std::vector<double>& v) {
  std::vector<double> out;
  out.reserve(v.size());
  for (double x : v)
    if (std::isfinite(x)) out.push_back(x);
  return out;
}

double mean_of(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

}  // namespace

double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0) || !(dof > 0.0))
    throw Error(fmt::format("Student t quantile({}, {}) is undefined", p, dof));
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

Estimate estimate(const std::vector<double>& values, const StatsOptions& o) {
  if (!(o.confidence > 0.0 && o.confidence < 1.0))
    throw Error(fmt::format("confidence {} is out of range (0, 1)", o.confidence));
  const std::vector<double> x = finite(values);
  Estimate e;
  e.n = static_cast<int>(x.size());
  const double nan = std::nan("");
  if (e.n == 0) {
    e.mean = e.std = e.lo = e.hi = nan;
    return e;
  }
  e.mean = mean_of(x);
  if (e.n == 1) {
    e.std = e.lo = e.hi = nan;
    return e;
  }
  double ss = 0.0;
  for (double v : x) ss += (v - e.mean) * (v - e.mean);
  e.std = std::sqrt(ss / (e.n - 1));
  const double alpha = 1.0 - o.confidence;
  if (e.std == 0.0) {  // every realisation agrees (e.g. a strategy compared with itself)
    e.lo = e.hi = e.mean;
    return e;
  }
  if (o.method == CiMethod::student_t) {
    const double half = student_t_quantile(1.0 - alpha / 2.0, e.n - 1) * e.std / std::sqrt(e.n);
    e.lo = e.mean - half;
    e.hi = e.mean + half;
    return e;
  }
  if (o.resamples < 100) throw Error(fmt::format("bootstrap resamples {} is below 100", o.resamples));
  // The seeded stream makes the interval a function of the data alone.
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, x.size() - 1);
  std::vector<double> means(static_cast<std::size_t>(o.resamples));
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) s += x[pick(rng)];
    m = s / static_cast<double>(x.size());
  }
  std::sort(means.begin(), means.end());
  // Quantiles by linear interpolation between order statistics (type 7, numpy's default).
  auto q = [&](double p) {
    const double h = p * static_cast<double>(means.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(h));
    const std::size_t j = std::min(i + 1, means.size() - 1);
    return means[i] + (h - static_cast<double>(i)) * (means[j] - means[i]);
  };
  e.lo = q(alpha / 2.0);
  e.hi = q(1.0 - alpha / 2.0);
  return e;
}

PairedEstimate paired(const std::vector<double>& a, const std::vector<double>& b, const StatsOptions& o) {
  if (a.size() != b.size())
    throw Error(fmt::format("paired samples of {} and {} values", a.size(), b.size()));
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) d.push_back(b[i] - a[i]);
  PairedEstimate p;
  p.diff = estimate(d, o);
  p.significant = p.diff.n >= 2 && std::isfinite(p.diff.lo) && (p.diff.lo > 0.0 || p.diff.hi < 0.0);
  return p;
}

CiMethod ci_method_from(const std::string& name) {
  if (name == "t" || name == "student_t") return CiMethod::student_t;
  if (name == "bootstrap") return CiMethod::bootstrap;
  throw Error(fmt::format("unknown interval method '{}' (student_t or bootstrap)", name));
}

const char* ci_method_name(CiMethod m) {
  return m == CiMethod::student_t ? "student_t" : "bootstrap";
}

}  // namespace fbsched::ensemble
