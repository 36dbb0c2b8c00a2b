#include "fbsched/report/ticks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace fbsched::report {
namespace {

// The round steps, 1, 2, 2.5 and 5 x 10^k (2.5 as in matplotlib's MaxNLocator: without it some ranges have
// no step between too many ticks and too few).
constexpr double kLadder[] = {1.0, 2.0, 2.5, 5.0};

double nice_at_least(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : kLadder)
    if (m * p >= x * (1.0 - 1e-12)) return m * p;
  return 10.0 * p;
}

double nice_below(double step) {
  const double p = std::pow(10.0, std::floor(std::log10(step) + 1e-12));
  const double m = step / p;
  for (int i = 3; i >= 0; --i)
    if (kLadder[i] < m * (1.0 - 1e-9)) return kLadder[i] * p;
  return 0.5 * p;
}

std::vector<double> ticks_for(double lo, double hi, double step) {
  std::vector<double> v;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  for (double k = first; k <= last && v.size() < 1000; k += 1.0) {
    double t = k * step;
    if (std::fabs(t) < 1e-12 * step) t = 0.0;  // no "-0"
    v.push_back(t);
  }
  return v;
}

}  // namespace

std::string Ticks::label(double v) const {
  std::string s = fmt::format("{:.{}f}", v, decimals);
  if (s.find_first_not_of("-0.") == std::string::npos)
    s = decimals > 0 ? fmt::format("{:.{}f}", 0.0, decimals) : "0";
  return s;
}

Ticks nice_ticks(double lo, double hi, int max_ticks) {
  Ticks t;
  max_ticks = std::max(2, max_ticks);
  if (!(std::isfinite(lo) && std::isfinite(hi))) return t;
  if (hi < lo) std::swap(lo, hi);
  if (!(hi > lo)) {
    t.values = {lo};
    t.step = 1.0;
    t.decimals = std::max(0, static_cast<int>(-std::floor(std::log10(std::max(std::fabs(lo), 1e-12)))) + 1);
    t.decimals = std::min(t.decimals, 6);
    return t;
  }
  // The finest round step that gives at most max_ticks ticks (the caller sets max_ticks from the room the
  // labels need), then coarser ones until it fits.
  double step = nice_at_least((hi - lo) / (2.0 * max_ticks));
  std::vector<double> v = ticks_for(lo, hi, step);
  while (static_cast<int>(v.size()) > max_ticks) {
    step = nice_at_least(step * 1.5);
    v = ticks_for(lo, hi, step);
  }
  while (v.size() < 2) {  // a range that straddles no two round values at this step
    step = nice_below(step);
    v = ticks_for(lo, hi, step);
  }
  t.step = step;
  t.values = std::move(v);
  // Just the decimals the step needs (2.5 needs one more than 2).
  t.decimals = 0;
  for (double scaled = step; std::fabs(scaled - std::round(scaled)) > 1e-6 * scaled && t.decimals < 12;
       scaled *= 10.0)
    ++t.decimals;
  return t;
}

}  // namespace fbsched::report
