#include "fbsched/train/objective.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <mutex>

#include "fbsched/io/model_config.hpp"
#include "fbsched/metrics/metrics.hpp"
#include "fbsched/sim/summary.hpp"
#include "fbsched/sky/bands.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"
#include "fbsched/util/registry.hpp"

namespace fbsched::train {
namespace {

util::Registry<ObjectiveFactory>& objectives();

// U1 = -sum over visits of (slew seconds + w airmass).
class U1 final : public Objective {
 public:
  explicit U1(const ObjectiveContext& c) : w_(c.params.u1_airmass_weight) {}
  std::string name() const override { return "U1"; }
  double score(const EpisodeResult& e) const override {
    double s = 0.0;
    for (const sim::VisitRow& v : e.visits) s -= v.slew_s + w_ * v.airmass;
    return s;
  }

 private:
  double w_;
};

// U2 = number of visits.
class U2 final : public Objective {
 public:
  explicit U2(const ObjectiveContext&) {}
  std::string name() const override { return "U2"; }
  double score(const EpisodeResult& e) const override { return static_cast<double>(e.visits.size()); }
};

// The mean over visits of 10^(0.6 (m5 - m5_ref)): the volume a visit surveys for sources of one luminosity
// (distance ~ 10^(0.2 m5), volume ~ distance^3), relative to a reference visit of its band (zenith, dark sky,
// median seeing), so 1 for a reference visit. The per-visit part of ZTF's scheduling metric, its volumetric
// survey speed (Bellm et al. 2019, PASP 131:068003); a visit without a depth counts 0.
class VolumePerVisit final : public Objective {
 public:
  explicit VolumePerVisit(const ObjectiveContext& c)
      : m5_ref_(c.model->m5_ref), names_(c.model->observatory.params().band_names) {}
  std::string name() const override { return "volume_per_visit"; }
  double score(const EpisodeResult& e) const override {
    if (e.visits.empty()) return 0.0;
    double s = 0.0;
    for (const sim::VisitRow& v : e.visits) {
      const int b = names_.find(v.band);
      if (b >= 0 && std::isfinite(v.m5)) s += std::pow(10.0, 0.6 * (v.m5 - m5_ref_[b]));
    }
    return s / static_cast<double>(e.visits.size());
  }

 private:
  std::array<double, sky::kNumBands> m5_ref_;
  sky::BandNames names_;
};

// sum_i gamma^i R_i with the TD experiment's instant reward.
class DiscountedReward final : public Objective {
 public:
  explicit DiscountedReward(const ObjectiveContext& c)
      : gamma_(c.params.discount), reward_(c.params.reward) {}
  std::string name() const override { return "discounted_reward"; }
  double score(const EpisodeResult& e) const override {
    double s = 0.0, g = 1.0;
    for (const sim::VisitRow& v : e.visits) {
      s += g * reward_.reward(v);
      g *= gamma_;
    }
    return s;
  }

 private:
  double gamma_;
  RewardParams reward_;
};

metrics::VisitTable table_of(const EpisodeResult& e, const sky::BandNames& names) {
  metrics::VisitTable t;
  for (const sim::VisitRow& v : e.visits) {
    t.ra_deg.push_back(v.ra_deg);
    t.dec_deg.push_back(v.dec_deg);
    t.mjd.push_back(v.mjd);
    t.exposure_s.push_back(v.exposure_s);
    t.airmass.push_back(v.airmass);
    t.m5.push_back(v.m5);
    t.fwhm_eff.push_back(v.fwhm_eff);
    t.alt_deg.push_back(v.alt_deg);
    t.az_deg.push_back(v.az_deg);
    t.slew_s.push_back(v.slew_s);
    t.visit_s.push_back(v.visit_s);
    t.band.push_back(static_cast<std::int8_t>(names.index(v.band)));
    t.night.push_back(v.night);
    t.solar_elong_deg.push_back(v.solar_elong);
    t.rot_sky_deg.push_back(v.rot_sky_deg);
    t.twilight.push_back(v.reason == "twilight_near_sun" ? 1 : 0);
    t.dd.push_back(v.reason == "deep_drilling" ? 1 : 0);
  }
  return t;
}

// An objective computed by the metrics module on the episode's visits.
class MetricObjective final : public Objective {
 public:
  using Fn = std::function<double(const metrics::SurveyMetrics&)>;
  MetricObjective(const ObjectiveContext& c, std::string name, Fn fn)
      : name_(std::move(name)),
        params_(io::metrics_params_from(c.model->config, c.params.metrics_nside)),
        fn_(std::move(fn)) {}
  std::string name() const override { return name_; }
  double score(const EpisodeResult& e) const override {
    if (e.visits.empty()) return 0.0;
    return fn_(metrics::compute_metrics(table_of(e, params_.band_names), params_));
  }

 private:
  std::string name_;
  metrics::MetricsParams params_;
  Fn fn_;
};

const metrics::RegionSummary* wfd(const metrics::SurveyMetrics& m) {
  auto it = m.regions.find("WFD");
  return it == m.regions.end() ? nullptr : &it->second;
}

// Median over WFD cells of the fraction of g/r/i visits paired 15-90 min apart (0 without any).
double wfd_pair_fraction(const metrics::SurveyMetrics& m) {
  const metrics::RegionSummary* r = wfd(m);
  return r && std::isfinite(r->pair_fraction_median) ? r->pair_fraction_median : 0.0;
}

// Fraction of WFD cells with at least one visit (in any band).
double wfd_coverage(const metrics::SurveyMetrics& m) {
  int cells = 0, covered = 0;
  for (std::size_t c = 0; c < m.region_of_cell.size(); ++c) {
    if (m.region_of_cell[c] < 0 || m.region_names[m.region_of_cell[c]] != "WFD") continue;
    ++cells;
    bool any = false;
    for (int b = 0; b < sky::kNumBands; ++b) any = any || std::isfinite(m.coadd_map[b][c]);
    covered += any;
  }
  return cells > 0 ? static_cast<double>(covered) / cells : 0.0;
}

// Uniformity of the WFD co-added depth: minus the mean, over bands with visits, of its standard deviation
// over the WFD cells visited in that band (0 is perfectly uniform).
double wfd_depth_uniformity(const metrics::SurveyMetrics& m) {
  const metrics::RegionSummary* r = wfd(m);
  if (!r) return 0.0;
  double sum = 0.0;
  int bands = 0;
  for (const metrics::RegionBand& b : r->bands)
    if (b.coadd.count >= 2 && std::isfinite(b.coadd.variance)) {
      sum += std::sqrt(b.coadd.variance);
      ++bands;
    }
  return bands > 0 ? -sum / bands : 0.0;
}

// Objectives from the run summary (sim::summarize) of the episode's visits: the footprint balance (1 when
// every region and band has its target share of the survey visits) and the WFD pair success (the summary's
// "WFD pairs": first visits of a WFD cell paired inside [W1, W2]).
class SummaryObjective final : public Objective {
 public:
  using Fn = double (sim::Summary::*)() const;
  SummaryObjective(const ObjectiveContext& c, std::string name, Fn fn)
      : model_(c.model), name_(std::move(name)), fn_(fn) {}
  std::string name() const override { return name_; }
  double score(const EpisodeResult& e) const override {
    return (sim::summarize(e.visits, {}, *model_).*fn_)();
  }

 private:
  const io::SurveyModel* model_;
  std::string name_;
  Fn fn_;
};

// sum_k w_k min(U_k, cap_k): a capped term counts only up to its cap (a requirement met is met: "pairs
// success 0.52 or better" is wfd_pair_success@0.52), so the other terms decide beyond it.
struct Term {
  std::unique_ptr<Objective> objective;
  double weight = 1.0;
  double cap = INFINITY;
};

class WeightedSum final : public Objective {
 public:
  WeightedSum(std::string spec, std::vector<Term> terms) : spec_(std::move(spec)), terms_(std::move(terms)) {}
  std::string name() const override { return spec_; }
  double score(const EpisodeResult& e) const override {
    double s = 0.0;
    for (const Term& t : terms_) s += t.weight * std::min(t.objective->score(e), t.cap);
    return s;
  }

 private:
  std::string spec_;
  std::vector<Term> terms_;
};

template <typename T>
ObjectiveFactory factory() {
  return [](const ObjectiveContext& c) { return std::make_unique<T>(c); };
}
ObjectiveFactory metric(const std::string& name, MetricObjective::Fn fn) {
  return [name, fn](const ObjectiveContext& c) { return std::make_unique<MetricObjective>(c, name, fn); };
}

util::Registry<ObjectiveFactory>& objectives() {
  static util::Registry<ObjectiveFactory> r("objective", [] {
    register_objective("U1", factory<U1>());
    register_objective("U2", factory<U2>());
    register_objective("discounted_reward", factory<DiscountedReward>());
    register_objective("volume_per_visit", factory<VolumePerVisit>());
    register_objective("footprint_balance", [](const ObjectiveContext& c) {
      return std::make_unique<SummaryObjective>(c, "footprint_balance", &sim::Summary::footprint_balance);
    });
    register_objective("wfd_pair_success", [](const ObjectiveContext& c) {
      return std::make_unique<SummaryObjective>(c, "wfd_pair_success", &sim::Summary::wfd_pair_success);
    });
    register_objective("wfd_pair_fraction", metric("wfd_pair_fraction", wfd_pair_fraction));
    register_objective("wfd_coverage", metric("wfd_coverage", wfd_coverage));
    register_objective("wfd_depth_uniformity", metric("wfd_depth_uniformity", wfd_depth_uniformity));
    register_objective("open_shutter_fraction",
                       metric("open_shutter_fraction", [](const metrics::SurveyMetrics& s) {
                         return std::isfinite(s.open_shutter_fraction) ? s.open_shutter_fraction : 0.0;
                       }));
  });
  return r;
}

}  // namespace

ObjectiveParams objective_params_from(const io::Config& c) {
  const io::ConfigView t = c["train"]["objectives"];
  ObjectiveParams p;
  p.u1_airmass_weight = t.number("u1_airmass_weight", 0.0, 1e6);
  p.discount = t.number("discount", 0.0, 1.0);
  p.reward.slew_per_min = t.number("reward_slew_per_min", 0.0, 1e6);
  p.reward.airmass = t.number("reward_airmass", 0.0, 1e6);
  p.metrics_nside = t.integer("metrics_nside", 1, 512);
  return p;
}

void register_objective(const std::string& name, ObjectiveFactory factory, bool replace) {
  objectives().add(name, std::move(factory), replace);
}

std::vector<std::string> objective_names() {
  return objectives().names();
}

std::unique_ptr<Objective> make_objective(const std::string& spec, const ObjectiveContext& ctx) {
  if (ctx.model == nullptr) throw Error("objective: no survey model");
  std::vector<Term> terms;
  std::size_t pos = 0;
  using util::trim;
  const std::string s = trim(spec);
  if (s.empty()) throw Error("objective: empty objective");
  while (pos <= s.size()) {
    const std::size_t comma = std::min(s.find(',', pos), s.size());
    const std::string term = trim(s.substr(pos, comma - pos));
    const std::size_t colon = term.find(':');
    const std::string head = trim(term.substr(0, colon));
    const std::size_t at = head.find('@');
    const std::string name = trim(head.substr(0, at));
    auto number = [&](const std::string& text, const char* what) {
      const std::string t = trim(text);
      std::size_t used = 0;
      double v = NAN;
      try {
        v = std::stod(t, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != t.size() || !std::isfinite(v))
        throw Error(fmt::format("objective '{}': bad {} '{}'", spec, what, t));
      return v;
    };
    const double w = colon == std::string::npos ? 1.0 : number(term.substr(colon + 1), "weight");
    const double cap = at == std::string::npos ? INFINITY : number(head.substr(at + 1), "cap");
    const ObjectiveFactory f = objectives().get(name);
    terms.push_back({f(ctx), w, cap});
    pos = comma + 1;
  }
  if (terms.size() == 1 && terms[0].weight == 1.0 && !std::isfinite(terms[0].cap))
    return std::move(terms[0].objective);
  return std::make_unique<WeightedSum>(s, std::move(terms));
}

}  // namespace fbsched::train
