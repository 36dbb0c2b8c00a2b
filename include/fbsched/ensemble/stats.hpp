#pragma once
// Statistics over an ensemble's realisations (issue 16): the mean, the sample standard deviation and a
// confidence interval for the mean of one figure, and the same for the paired difference of two strategies
// run under the same weather seeds. Two interval methods:
// - Student t (default): mean +- t(1 - a/2, n - 1) s / sqrt(n). Exact for normally distributed figures and
//   good for the near-normal ones an ensemble gives (means and medians over thousands of visits).
// - Percentile bootstrap: the a/2 and 1 - a/2 quantiles of the means of `resamples` resamples with
//   replacement, drawn from a seeded stream (the same data give the same interval). Makes no normality
//   assumption, but is too narrow for small n (it has no n - 1 correction): for normal data its 95 percent
//   interval is about mean +- 1.96 sqrt((n - 1) / n) s / sqrt(n), which covers 92.9 percent at n = 20 and
//   93.6 at n = 30. So its quantiles are Hesterberg's expanded ones (stats.cpp), and below kBootstrapMinN it
//   is not used at all: Student t is, and the estimate says so (method).
// Many figures compared at once (issue 28: about 190 in an ensemble comparison): each paired difference
// keeps its two-sided p-value (the paired t test), and "significant" is decided after the Benjamini-Hochberg
// false-discovery-rate correction over all of them (q-values), at 1 - confidence; the interval alone
// excluding 0 is kept as significant_uncorrected.
// NaN values (a figure a realisation does not have, e.g. a region it never observed) are left out; n counts
// the rest. With n = 1 the deviation and interval are NaN; with zero spread the interval is [mean, mean].
#include <cstdint>
#include <string>
#include <vector>

namespace fbsched::ensemble {

enum class CiMethod { student_t, bootstrap };
inline constexpr int kBootstrapMinN = 30;

struct StatsOptions {
  CiMethod method = CiMethod::student_t;
  double confidence = 0.95;
  int resamples = 10000;   // bootstrap
  std::uint64_t seed = 1;  // bootstrap
};

struct Estimate {
  int n = 0;
  double mean = 0.0, std = 0.0;           // NaN when undefined
  double lo = 0.0, hi = 0.0;              // the confidence interval for the mean
  CiMethod method = CiMethod::student_t;  // the interval's (Student t for a bootstrap asked below its n)
};

// The two-sided quantile of Student's t with dof degrees of freedom (boost::math).
double student_t_quantile(double p, double dof);

Estimate estimate(const std::vector<double>& values, const StatsOptions& options = {});

struct PairedEstimate {
  Estimate diff;             // of b[i] - a[i] over the pairs where both are finite
  bool significant = false;  // the interval excludes 0 (one figure alone; see fdr_significant for many)
  double p_value = 1.0;      // two-sided, the paired t test (0 for a constant non-zero difference)
};

// Benjamini-Hochberg q-values of p-values (NaN left out: q NaN).
std::vector<double> bh_q_values(const std::vector<double>& p);

// a and b hold the same seeds in the same order.
PairedEstimate paired(const std::vector<double>& a, const std::vector<double>& b,
                      const StatsOptions& options = {});

CiMethod ci_method_from(const std::string& name);  // "t" / "student_t" or "bootstrap"
const char* ci_method_name(CiMethod m);

}  // namespace fbsched::ensemble
