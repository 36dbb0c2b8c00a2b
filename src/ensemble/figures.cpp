#include "fbsched/ensemble/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::ensemble {
namespace {

nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json estimate_json(const Estimate& e) {
  return {{"n", e.n},
          {"mean", num(e.mean)},
          {"std", num(e.std)},
          {"ci95", {num(e.lo), num(e.hi)}},
          {"method", ci_method_name(e.method)}};
}

// Figures by name, each a vector over seeds (in the order of `seeds`), for one configuration.
std::map<std::string, std::vector<double>> by_figure(const std::vector<Realisation>& rs,
                                                     const std::string& label,
                                                     const std::vector<std::uint64_t>& seeds) {
  std::map<std::uint64_t, const Realisation*> of_seed;
  for (const auto& r : rs)
    if (r.label == label) {
      if (!of_seed.emplace(r.seed, &r).second)
        throw Error(fmt::format("configuration {} has two realisations for seed {}", label, r.seed));
    }
  std::set<std::string> names;
  for (const auto& [seed, r] : of_seed)
    for (const auto& [name, v] : r->figures) names.insert(name);
  std::map<std::string, std::vector<double>> out;
  for (const auto& name : names) {
    std::vector<double>& v = out[name];
    for (std::uint64_t s : seeds) {
      auto it = of_seed.find(s);
      if (it == of_seed.end())
        throw Error(fmt::format("configuration {} has no realisation for seed {}", label, s));
      auto f = it->second->figures.find(name);
      v.push_back(f == it->second->figures.end() ? std::nan("") : f->second);
    }
  }
  return out;
}

std::string csv_number(double v) {
  return std::isfinite(v) ? fmt::format("{:.10g}", v) : "";
}

}  // namespace

nlohmann::json summarize(const std::vector<Configuration>& configurations,
                         const std::vector<std::uint64_t>& seeds,
                         const std::vector<Realisation>& realisations, const StatsOptions& stats,
                         const nlohmann::json& extra) {
  if (configurations.empty()) throw Error("an ensemble needs a configuration");
  nlohmann::json s = extra;
  s["realisations"] = seeds.size();
  s["seeds"] = seeds;
  s["method"] = ci_method_name(stats.method);
  s["confidence"] = stats.confidence;
  if (stats.method == CiMethod::bootstrap) s["bootstrap_resamples"] = stats.resamples;
  nlohmann::json cj = nlohmann::json::object();
  for (const auto& c : configurations)
    cj[c.label] = {{"config", c.path.empty() ? "(defaults)" : c.path}, {"hash", c.hash}};
  s["configurations"] = cj;
  const auto a = by_figure(realisations, configurations[0].label, seeds);
  nlohmann::json fa = nlohmann::json::object();
  for (const auto& [name, v] : a) fa[name] = estimate_json(estimate(v, stats));
  s["figures"] = fa;
  if (configurations.size() > 1) {
    const auto b = by_figure(realisations, configurations[1].label, seeds);
    nlohmann::json fb = nlohmann::json::object(), cmp = nlohmann::json::object();
    for (const auto& [name, v] : b) fb[name] = estimate_json(estimate(v, stats));
    std::vector<std::string> names;
    std::vector<PairedEstimate> diffs;
    std::vector<double> ps;
    for (const auto& [name, va] : a) {
      auto it = b.find(name);
      if (it == b.end()) continue;
      names.push_back(name);
      diffs.push_back(paired(va, it->second, stats));
      ps.push_back(diffs.back().p_value);
    }
    // "significant" after the false-discovery-rate correction over every figure compared (issue 28).
    const std::vector<double> q = bh_q_values(ps);
    const double alpha = 1.0 - stats.confidence;
    int tests = 0;
    for (double p : ps) tests += std::isfinite(p);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const PairedEstimate& p = diffs[k];
      cmp[names[k]] = {{"n", p.diff.n},
                       {"diff_mean", num(p.diff.mean)},
                       {"diff_std", num(p.diff.std)},
                       {"ci95", {num(p.diff.lo), num(p.diff.hi)}},
                       {"method", ci_method_name(p.diff.method)},
                       {"p_value", num(p.p_value)},
                       {"q_value", num(q[k])},
                       {"significant_uncorrected", p.significant},
                       {"significant", std::isfinite(q[k]) && q[k] <= alpha}};
    }
    s["comparison_correction"] = {
        {"method", "benjamini_hochberg"}, {"false_discovery_rate", alpha}, {"figures_tested", tests}};
    s["figures_compare"] = fb;
    s["compare"] = cmp;
  }
  return s;
}

std::string realisations_csv(const std::vector<Realisation>& rs) {
  std::set<std::string> names;
  for (const auto& r : rs)
    for (const auto& [k, v] : r.figures) names.insert(k);
  std::vector<const Realisation*> sorted;
  for (const auto& r : rs) sorted.push_back(&r);
  std::sort(sorted.begin(), sorted.end(), [](const Realisation* x, const Realisation* y) {
    return std::tie(x->label, x->seed) < std::tie(y->label, y->seed);
  });
  std::string out = "configuration,seed";
  for (const auto& n : names) {
    out += ',';
    out += n;
  }
  out += "\n";
  for (const Realisation* r : sorted) {
    out += fmt::format("{},{}", r->label, r->seed);
    for (const auto& n : names) {
      auto it = r->figures.find(n);
      out += ',';
      if (it != r->figures.end()) out += csv_number(it->second);
    }
    out += "\n";
  }
  return out;
}

std::string format_summary_table(const nlohmann::json& s) {
  const bool two = s.contains("compare");
  auto fmt_value = [](const nlohmann::json& v, const std::string& name) {
    if (v.is_null()) return std::string("-");
    const double x = v.get<double>();
    return name.find("visits") != std::string::npos && name.find("coadd") == std::string::npos
               ? fmt::format("{:.0f}", x)
               : fmt::format("{:.4f}", x);
  };
  const int all = s["realisations"].get<int>();
  auto mean_pm = [&](const nlohmann::json& e, const std::string& name) {
    // A figure some realisations lack says over how many it is.
    const std::string n = e.contains("n") && e["n"].get<int>() < all
                              ? fmt::format(" (n={})", e["n"].get<int>())
                              : std::string();
    const auto& ci = e["ci95"];
    if (ci[0].is_null()) return fmt_value(e["mean"], name) + n;
    const double half = 0.5 * (ci[1].get<double>() - ci[0].get<double>());
    return fmt_value(e["mean"], name) + " +- " + fmt_value(nlohmann::json(half), name) + n;
  };
  std::string out =
      fmt::format("{} realisations (seeds {}), {} 95 percent intervals\n", s["realisations"].get<int>(),
                  s["seeds"].size() <= 8 ? s["seeds"].dump()
                                         : fmt::format("{}..{}", s["seeds"].front().get<std::uint64_t>(),
                                                       s["seeds"].back().get<std::uint64_t>()),
                  s["method"].get<std::string>());
  out += fmt::format("  {:<40} {:>24} {:>10}", "figure", "A mean +- half interval", "A std");
  if (two) out += fmt::format(" {:>24} {:>34}", "B mean +- half interval", "B - A [95 percent interval]");
  out += "\n";
  for (const auto& name : headline_figures(s["figures"])) {
    const auto& e = s["figures"][name];
    out += fmt::format("  {:<40} {:>24} {:>10}", name, mean_pm(e, name), fmt_value(e["std"], name));
    if (two && s["figures_compare"].contains(name) && s["compare"].contains(name)) {
      const auto& c = s["compare"][name];
      out += fmt::format(" {:>24}", mean_pm(s["figures_compare"][name], name));
      const std::string ci = c["ci95"][0].is_null() ? "-"
                                                    : fmt::format("[{}, {}]", fmt_value(c["ci95"][0], name),
                                                                  fmt_value(c["ci95"][1], name));
      out += fmt::format(" {:>10} {:>21}{}", fmt_value(c["diff_mean"], name), ci,
                         c["significant"].get<bool>() ? " *" : "");
    }
    out += "\n";
  }
  if (two)
    out += fmt::format(
        "  * B - A significant (paired by seed) after the Benjamini-Hochberg false-discovery-rate correction "
        "over the {} figures compared\n",
        s.contains("comparison_correction") ? s["comparison_correction"]["figures_tested"].get<int>() : 0);
  if (s["method"] == "bootstrap")
    out += fmt::format(
        "  intervals from fewer than {} realisations are Student t (the percentile bootstrap "
        "under-covers there)\n",
        kBootstrapMinN);
  return out;
}

}  // namespace fbsched::ensemble
