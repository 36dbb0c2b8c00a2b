#include "fbsched/ensemble/stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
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
  if (o.method == CiMethod::student_t || e.n < kBootstrapMinN) {
    e.method = CiMethod::student_t;
    const double half = student_t_quantile(1.0 - alpha / 2.0, e.n - 1) * e.std / std::sqrt(e.n);
    e.lo = e.mean - half;
    e.hi = e.mean + half;
    return e;
  }
  e.method = CiMethod::bootstrap;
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
  // Hesterberg's expanded percentile interval (The American Statistician 69:371, 2015, section 4.2): the
  // quantiles at alpha' / 2 = Phi(-sqrt(n / (n - 1)) t(1 - alpha / 2, n - 1)), which puts back the n - 1
  // the plain percentile interval lacks (it covered 92.8 percent at n = 40 here).
  const double z =
      std::sqrt(static_cast<double>(e.n) / (e.n - 1)) * student_t_quantile(1.0 - alpha / 2.0, e.n - 1);
  const double tail = boost::math::cdf(boost::math::normal_distribution<double>(), -z);
  e.lo = q(tail);
  e.hi = q(1.0 - tail);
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
  if (p.diff.n < 2) {
    p.p_value = NAN;
  } else if (p.diff.std == 0.0) {
    p.p_value = p.diff.mean == 0.0 ? 1.0 : 0.0;
  } else {
    const double t = std::fabs(p.diff.mean) / (p.diff.std / std::sqrt(p.diff.n));
    p.p_value = 2.0 * boost::math::cdf(boost::math::complement(
                          boost::math::students_t_distribution<double>(p.diff.n - 1), t));
  }
  return p;
}

std::vector<double> bh_q_values(const std::vector<double>& p) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::isfinite(p[i])) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> q(p.size(), NAN);
  const double m = static_cast<double>(idx.size());
  double running = 1.0;
  for (std::size_t r = idx.size(); r-- > 0;) {  // from the largest p down: q_i = min over j >= i of m p_j / j
    running = std::min(running, m * p[idx[r]] / static_cast<double>(r + 1));
    q[idx[r]] = running;
  }
  return q;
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
