#include "fbsched/scheduler/scheduler.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "fbsched/astro/angles.hpp"
#include "fbsched/sky/depth.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/fastmath.hpp"
#include "fbsched/util/random.hpp"

namespace fbsched::scheduler {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Sidereal hours per solar hour: the rate at which hour angles advance.
constexpr double kSiderealPerSolar = 1.00273790935;

}  // namespace

const char* kind_name(DecisionKind kind) {
  switch (kind) {
    case DecisionKind::none:
      return "none";
    case DecisionKind::survey:
      return "survey";
    case DecisionKind::pair:
      return "pair";
    case DecisionKind::deep_drilling:
      return "deep_drilling";
    case DecisionKind::twilight_near_sun:
      return "twilight_near_sun";
    case DecisionKind::too:
      return "too";
  }
  return "";
}

std::array<double, sky::kNumBands> reference_m5(const sky::ConditionsParams& p,
                                                double median_fwhm500_arcsec) {
  std::array<double, sky::kNumBands> out{};
  for (int b = 0; b < sky::kNumBands; ++b) {
    const sky::BandParams& band = p.bands[b];
    const double fwhm = sky::fwhm_eff_arcsec(p.seeing, median_fwhm500_arcsec, band.lambda_eff_nm, 1.0);
    out[b] = sky::m5_flat_sed(band, band.m_dark, fwhm, 1.0, band.exposure_s, band.nexp);
  }
  return out;
}

std::array<float, kNumFeatures> DecisionContext::features(int p) const {
  const int c = cell_of(p), b = band_of(p);
  const double last = state->last_visit_mjd(c, b);
  const bool tonight = state->visits_tonight(c, b) > 0;
  return {slew_s(p),
          static_cast<float>(state->visits_tonight(c, b)),
          tonight ? static_cast<float>((mjd - last) * 1440.0) : 0.0f,
          time_to_set_min[c],
          state->coadd(c, b),
          cond->m5[b][c],
          static_cast<float>(astro::rad2deg(cond->ha_rad[c]) / 15.0)};
}

Scheduler::Scheduler(const sky::SkyGrid& grid, const sky::Footprint& footprint,
                     const observatory::Observatory& observatory, SchedulerParams params, double latitude_deg,
                     const std::array<double, sky::kNumBands>& m5_best, std::uint64_t seed)
    : seed_(seed) {
  params.validate();
  // The Modified scheduler's "pairs in all regions": every region takes pairs, so needs at least two visits.
  if (params.pairs_in_all_regions)
    for (RegionRules& r : params.regions) {
      r.pairs = true;
      r.nightly_cap = std::max(r.nightly_cap, 2);
    }
  model_.grid = &grid;
  model_.footprint = &footprint;
  model_.observatory = &observatory;
  model_.params = std::move(params);
  model_.latitude_rad = astro::deg2rad(latitude_deg);
  model_.m5_best = m5_best;
  const int n = grid.size();
  model_.rules_of_cell.assign(n, -1);
  std::vector<int> rules_of_region(footprint.num_regions(), -1);
  for (std::size_t i = 0; i < model_.params.regions.size(); ++i) {
    const int r = footprint.region_index(model_.params.regions[i].region);
    if (r == sky::Footprint::kNone)
      throw Error(fmt::format("scheduler: region rules for '{}', which is not a footprint region",
                              model_.params.regions[i].region));
    rules_of_region[r] = static_cast<int>(i);
  }
  const double alt_min = std::asin(1.0 / model_.params.airmass_max);
  model_.ha_set_rad.resize(n);
  for (int b = 0; b < sky::kNumBands; ++b) model_.weight[b].resize(n);
  for (int c = 0; c < n; ++c) {
    const int r = footprint.region_of(c);
    model_.rules_of_cell[c] = r == sky::Footprint::kNone ? -1 : rules_of_region[r];
    for (int b = 0; b < sky::kNumBands; ++b)
      model_.weight[b][c] = static_cast<float>(footprint.weight(c, static_cast<sky::Band>(b)));
    // Hour angle where the cell reaches the airmass horizon: cos H = (sin a - sin phi sin d) / (cos phi cos
    // d).
    const double phi = model_.latitude_rad, d = grid.dec_rad(c);
    const double cos_h = (std::sin(alt_min) - std::sin(phi) * std::sin(d)) / (std::cos(phi) * std::cos(d));
    model_.ha_set_rad[c] =
        static_cast<float>(cos_h <= -1.0 ? astro::kPi : (cos_h >= 1.0 ? -1.0 : std::acos(cos_h)));
  }
  const SchedulerParams& p = model_.params;
  for (const std::string& name : p.basis_functions) {
    bfs_.push_back(make_basis_function(name, model_));
    bf_names_.push_back(name);
  }
  fused_ = std::all_of(bfs_.begin(), bfs_.end(), [](const auto& bf) { return bf->fused(); });
  for (double t : p.theta) theta_.push_back(static_cast<float>(t));
  if (p.constraints.size() > 250) throw Error("scheduler: at most 250 constraints");
  for (const std::string& name : p.constraints) {
    constraints_.push_back(make_constraint(name, model_));
    constraint_names_.push_back(name);
  }
  while (snapshot_prefix_ < static_cast<int>(constraints_.size()) &&
         constraints_[snapshot_prefix_]->snapshot_only() && !constraints_[snapshot_prefix_]->needs_slew())
    ++snapshot_prefix_;
  const double dd_alt_min = std::asin(1.0 / model_.params.deep_drilling.airmass_max);
  for (int d = 0; d < footprint.num_dd_fields(); ++d) {
    const sky::DDField& f = footprint.dd_field(d);
    dd_cells_.push_back(grid.cell_at(astro::deg2rad(f.ra_deg), astro::deg2rad(f.dec_deg)));
    const double phi = model_.latitude_rad, dec = astro::deg2rad(f.dec_deg);
    const double cos_h =
        (std::sin(dd_alt_min) - std::sin(phi) * std::sin(dec)) / (std::cos(phi) * std::cos(dec));
    dd_ha_limit_rad_.push_back(cos_h <= -1.0 ? astro::kPi : (cos_h >= 1.0 ? 0.0 : std::acos(cos_h)));
  }
  dd_plans_ = model_.params.deep_drilling.resolved(footprint.num_dd_fields());
  init_twilight_near_sun();
  init_too();
  ctx_.model = &model_;
  ctx_.seed = seed;
  ctx_.set_num_cells(n);
}

void Scheduler::set_theta(const std::vector<double>& theta) {
  if (theta.size() != bfs_.size())
    throw Error(
        fmt::format("scheduler: theta has {} values for {} basis functions", theta.size(), bfs_.size()));
  for (std::size_t k = 0; k < theta.size(); ++k) {
    if (!std::isfinite(theta[k])) throw Error("scheduler: theta must be finite");
    theta_[k] = static_cast<float>(theta[k]);
    model_.params.theta[k] = theta[k];
  }
}

namespace {

// What a decision's context takes from its input (a decision, or a snapshot prepared ahead).
void set_input(DecisionContext& ctx, const DecisionInput& in) {
  ctx.cond = in.conditions;
  ctx.snapshot_id = in.snapshot_id;
  ctx.state = in.state;
  ctx.telescope = in.telescope;
  ctx.mjd = in.mjd;
  ctx.night_end_mjd = in.night_end_mjd;
  ctx.dome_open = in.dome_open;
}

}  // namespace

void Scheduler::prepare(const DecisionInput& in) {
  if (in.conditions == nullptr || in.state == nullptr)
    throw Error("scheduler: decision without conditions or state");
  const int n = model_.grid->size();
  if (in.conditions->size() != n || in.state->num_cells() != n)
    throw Error("scheduler: conditions or feature state do not match the grid");
  set_input(ctx_, in);
  ctx_.time_to_set_min.resize(n);
  ctx_.since_last_tonight_min.resize(n);
  // Written by compute_slews() for the cells that reach the slew stage, and read only for those: no reset.
  ctx_.cell_slew_s.resize(n, NAN);
  ctx_.cell_slew_reason.resize(n, 0);
}

void Scheduler::cell_features(const DecisionInput& in, std::span<const int> cells) {
  const sky::Conditions& cond = *in.conditions;
  const float night_left_min = static_cast<float>(std::max(0.0, (in.night_end_mjd - in.mjd) * 1440.0));
  const bool moon_up = cond.sun_moon.moon.alt_rad > 0.0;
  const float moon_min = static_cast<float>(astro::deg2rad(model_.params.moon_avoidance_deg));
  const float x_max = static_cast<float>(model_.params.airmass_max);
  // Minutes per radian of hour angle.
  const float min_per_rad = static_cast<float>(12.0 / astro::kPi * 60.0 / kSiderealPerSolar);
  const double* last = in.state->cell_last_tonight_mjd().data();
  float* __restrict to_set_out = ctx_.time_to_set_min.data();
  float* __restrict since_out = ctx_.since_last_tonight_min.data();
  for (int c : cells) {
    // f4: until the cell sets below the airmass horizon or the night ends; 0 when invisible or masked now.
    const float ha = cond.ha_rad[c], hs = model_.ha_set_rad[c];
    const bool visible = cond.airmass[c] <= x_max && !(moon_up && cond.moon_sep_rad[c] < moon_min);
    const float to_set = hs >= static_cast<float>(astro::kPi) ? night_left_min : (hs - ha) * min_per_rad;
    to_set_out[c] = visible ? std::max(0.0f, std::min(to_set, night_left_min)) : 0.0f;
    since_out[c] = last[c] == FeatureState::kNever ? kInf : static_cast<float>((in.mjd - last[c]) * 1440.0);
  }
}

void Scheduler::compute_slews(const std::vector<int>& cells) {
  const int m = static_cast<int>(cells.size());
  alt_.resize(m);
  az_.resize(m);
  if (model_.params.dither && model_.params.dither_mode == SchedulerParams::DitherMode::spin) {
    // The slew to where the cell is observed tonight, up to spin_reach_deg from its centre: costed to the
    // centre, a run of neighbours on the turned grid was not the run of shortest moves. Each cell's alt/az is
    // computed once per conditions snapshot, as the conditions compute the centres' (the frame's horizon
    // matrix in float, fast_atan2): per decision, a pass in double cost a year of config/baseline.yaml 60
    // percent of its time.
    const std::int64_t night = ctx_.state->night_index();
    if (!(ctx_.cond->mjd == spin_altaz_mjd_) || night != spin_altaz_night_) {
      spin_altaz_mjd_ = ctx_.cond->mjd;
      spin_altaz_night_ = night;
      ++spin_altaz_snapshot_;
      const std::size_t n = static_cast<std::size_t>(model_.grid->size());
      if (spin_altaz_stamp_.size() != n) {
        spin_altaz_stamp_.assign(n, 0);
        spin_alt_.resize(n);
        spin_az_.resize(n);
      }
    }
    const astro::Mat3& hd = ctx_.cond->frame.icrs_to_horizon;
    float h[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) h[r][k] = static_cast<float>(hd[r][k]);
    for (int i = 0; i < m; ++i) {
      const int c = cells[i];
      if (spin_altaz_stamp_[c] != spin_altaz_snapshot_) {
        const astro::Vec3& u = spin_pointing(c);
        const float x = static_cast<float>(u[0]), y = static_cast<float>(u[1]), z = static_cast<float>(u[2]);
        const float north = h[0][0] * x + h[0][1] * y + h[0][2] * z;
        const float east = h[1][0] * x + h[1][1] * y + h[1][2] * z;
        const float up = util::clamp_f(h[2][0] * x + h[2][1] * y + h[2][2] * z, -1.0f, 1.0f);
        const float horiz = std::sqrt(util::max_f(north * north + east * east, 1e-30f));
        const float az = util::fast_atan2(east, north);
        spin_alt_[c] = util::fast_atan2(up, horiz);
        spin_az_[c] = az < 0.0f ? az + static_cast<float>(astro::kTwoPi) : az;
        spin_altaz_stamp_[c] = spin_altaz_snapshot_;
      }
      alt_[i] = spin_alt_[c];
      az_[i] = spin_az_[c];
    }
  } else {
    for (int i = 0; i < m; ++i) {
      alt_[i] = ctx_.cond->alt_rad[cells[i]];
      az_[i] = ctx_.cond->az_rad[cells[i]];
    }
  }
  const observatory::Observatory& obs = *model_.observatory;
  obs.cell_moves(ctx_.telescope, alt_.data(), az_.data(), m, slew_map_);
  for (int b = 0; b < sky::kNumBands; ++b) ctx_.band_slew_add_s[b] = obs.band_add_s(ctx_.telescope, b);
  const float* t = slew_map_.base_s.data();
  const std::uint8_t* cr = slew_map_.cell_reason.data();
  float* out_t = ctx_.cell_slew_s.data();
  std::uint8_t* out_r = ctx_.cell_slew_reason.data();
  for (int i = 0; i < m; ++i) {
    out_t[cells[i]] = t[i];
    out_r[cells[i]] = cr[i];
  }
}

Candidate Scheduler::candidate(int p) {
  Candidate c;
  c.cell = ctx_.cell_of(p);
  c.band = ctx_.band_of(p);
  c.features = ctx_.features(p);
  const int one[1] = {p};
  c.phi.resize(bfs_.size());
  for (std::size_t k = 0; k < bfs_.size(); ++k) bfs_[k]->evaluate(ctx_, one, &c.phi[k]);
  c.cost = 0.0;
  for (std::size_t k = 0; k < bfs_.size(); ++k) c.cost += static_cast<double>(theta_[k]) * c.phi[k];
  return c;
}

const astro::Vec3& Scheduler::spin_pointing(int cell) {
  const std::int64_t night = ctx_.state->night_index();
  if (night != spin_night_) {
    const auto uniform = [&](int k) {
      return util::key_uniform(util::stream_key(seed_, util::Stream::kDither, -3 * (night + 1) - k));
    };
    spin_rotation_ = astro::uniform_rotation(uniform(0), uniform(1), uniform(2));
    spin_night_ = night;
    spin_pointing_.resize(model_.grid->size());
    spin_stamp_.assign(model_.grid->size(), std::numeric_limits<std::int64_t>::min());
  }
  if (spin_stamp_[cell] != night) {
    const astro::Vec3 p = model_.grid->turned_centre(cell, spin_rotation_);
    const bool near =
        astro::separation(p, model_.grid->unit(cell)) <= astro::deg2rad(model_.params.spin_reach_deg);
    spin_pointing_[cell] = near ? p : model_.grid->unit(cell);
    spin_stamp_[cell] = night;
  }
  return spin_pointing_[cell];
}

void Scheduler::dither(int cell, Decision& d) {
  d.ra_rad = model_.grid->ra_rad(cell);
  d.dec_rad = model_.grid->dec_rad(cell);
  if (!model_.params.dither) return;
  if (model_.params.dither_mode == SchedulerParams::DitherMode::spin) {
    // The night's grid is this one turned by a uniformly random rotation R; the cell is observed at the
    // turned centre nearest to it, R u(c') with c' the cell holding R^-1 u(c). Within a night the pointings
    // keep the grid's spacing and a pair's two visits share one; over the nights a cell's pointing falls
    // anywhere in a cell around it, so the coverage is even between the centres. A disc
    // of 0.7 deg around fixed centres 1.8 deg apart (nside 32) is not: the centres, which only their own
    // pointing reaches, got 754 visits in ten years of config/baseline.yaml against 838 for the median
    // nside-64 cell the SRD metric counts, a spread no footprint weight could see.
    const astro::Vec3& p = spin_pointing(cell);
    if (p != model_.grid->unit(cell)) astro::to_spherical(p, &d.ra_rad, &d.dec_rad);
    return;
  }
  // Uniform over a disc of the dither radius, keyed by (night, cell): reproducible and memoryless, and the
  // same offset for every visit of a cell in one night (as rubin's per-night translational dithers), so the
  // second visit of a pair covers exactly the cells of the first.
  const std::int64_t index = (static_cast<std::int64_t>(ctx_.state->night_index()) + 1) *
                                 static_cast<std::int64_t>(model_.grid->size()) +
                             cell;
  const double u = util::key_uniform(util::stream_key(seed_, util::Stream::kDither, 2 * index));
  const double v = util::key_uniform(util::stream_key(seed_, util::Stream::kDither, 2 * index + 1));
  const double r = astro::deg2rad(model_.params.dither_radius_deg) * std::sqrt(u);
  const double pa = 2.0 * astro::kPi * v;
  const double sd = std::sin(d.dec_rad), cd = std::cos(d.dec_rad);
  const double dec2 = std::asin(std::clamp(sd * std::cos(r) + cd * std::sin(r) * std::cos(pa), -1.0, 1.0));
  const double ra2 =
      d.ra_rad + std::atan2(std::sin(pa) * std::sin(r) * cd, std::cos(r) - sd * std::sin(dec2));
  d.ra_rad = astro::wrap_2pi(ra2);
  d.dec_rad = dec2;
}

bool Scheduler::deep_drilling(const DecisionInput& in, Decision& out) {
  const DeepDrillingParams& dd = model_.params.deep_drilling;
  if (!dd.enabled || !in.dome_open || dd_cells_.empty()) return false;
  const sky::Conditions& cond = *in.conditions;
  const FeatureState& st = *in.state;
  const bool moon_up = cond.sun_moon.moon.alt_rad > 0.0;
  const double moon_min = astro::deg2rad(dd.moon_avoidance_deg);
  const double night_left_s = (in.night_end_mjd - in.mjd) * 86400.0;
  const double filter_change_s = model_.observatory->params().filter_change_s;
  const int beam = in.telescope.band;
  int best = -1, best_band = -1;
  bool best_in_progress = false;
  float best_airmass = kInf;
  for (int d = 0; d < static_cast<int>(dd_cells_.size()); ++d) {
    const int c = dd_cells_[d];
    if (c == st.last_cell() && st.dd_total_tonight(d) == 0) continue;
    if (!(cond.airmass[c] <= dd.airmass_max)) continue;
    if (moon_up && cond.moon_sep_rad[c] < moon_min) continue;
    const int with = dd_plans_[d].with;
    // Each sequence of the field: the next step with its filter loaded (the one in the beam first when
    // waiting for a band), the time the rest of it takes, whether it is under way and whether it is due.
    struct Next {
      int band = -1;
      double rest_s = 0.0;
      bool in_progress = false, due = false;
    };
    std::array<Next, sky::kNumBands> next{};
    const std::vector<DDSequence>& seqs = dd_plans_[d].sequences;
    double due_rest_s = 0.0;
    for (std::size_t q = 0; q < seqs.size() && q < next.size(); ++q) {
      Next& n = next[q];
      int last_night = std::numeric_limits<int>::min();
      bool leader_tonight = false;
      for (const DDStep& s : seqs[q].steps) {
        last_night = std::max(last_night, st.dd_last_night(d, s.band));
        n.in_progress = n.in_progress || st.dd_visits_tonight(d, s.band) > 0;
        leader_tonight = leader_tonight || (with >= 0 && st.dd_visits_tonight(with, s.band) > 0);
        if (!observatory::has_band(in.telescope.loaded, s.band)) continue;
        const int left = s.visits - st.dd_visits_tonight(d, s.band);
        if (left <= 0) continue;
        if (n.band < 0 || (dd.wait_for_band && s.band == beam)) n.band = s.band;
        n.rest_s += left * model_.observatory->visit_time_s(s.band) + filter_change_s;
      }
      if (n.band < 0) continue;  // done tonight
      // A field observed with another is due once that one has been observed tonight; the others by cadence.
      // A sequence with a night parity waits for a night of that parity (rubin's even_odd).
      n.due = with >= 0 ? leader_tonight
                        : (seqs[q].night_parity < 0 || st.night_index() % 2 == seqs[q].night_parity) &&
                              (last_night == std::numeric_limits<int>::min() ||
                               st.night_index() - last_night >= seqs[q].cadence_nights);
      if (n.due || n.in_progress) due_rest_s += n.rest_s;
    }
    // How long the field stays well placed tonight: until its hour angle reaches airmass_max's.
    double placed_left_s = night_left_s;
    if (dd.wait_for_band) {
      const double ha_left_rad = dd_ha_limit_rad_[d] - static_cast<double>(cond.ha_rad[c]);
      placed_left_s = std::min(placed_left_s, ha_left_rad / (2.0 * astro::kPi) * astro::kSiderealDay_s);
    }
    for (std::size_t q = 0; q < seqs.size() && q < next.size(); ++q) {
      const Next& n = next[q];
      if (n.band < 0) continue;
      if (!n.in_progress && (!n.due || n.rest_s > night_left_s)) continue;
      // Waiting for the band: the policy goes on while the field has time for its sequences to spare
      // (a follower goes with its leader, never waits).
      if (!n.in_progress && dd.wait_for_band && with < 0 && n.band != beam &&
          placed_left_s > due_rest_s + dd.wait_margin_min * 60.0)
        continue;
      const observatory::Slew s =
          model_.observatory->slew(in.telescope, cond.alt_rad[c], cond.az_rad[c], n.band);
      if (!s.reachable()) continue;
      // A sequence under way is finished first; then one in the beam's band; otherwise the best placed field.
      const bool better =
          best < 0 || (n.in_progress && !best_in_progress) ||
          (n.in_progress == best_in_progress &&
           (dd.wait_for_band && (n.band == beam) != (best_band == beam) ? n.band == beam
                                                                        : cond.airmass[c] < best_airmass));
      if (better) {
        best = d;
        best_band = n.band;
        best_in_progress = n.in_progress;
        best_airmass = cond.airmass[c];
      }
    }
  }
  if (best < 0) return false;
  interrupt(in, DecisionKind::deep_drilling, dd_cells_[best], best_band, out);
  out.dd_field = best;
  const sky::DDField& f = model_.footprint->dd_field(best);
  out.ra_rad = astro::deg2rad(f.ra_deg);
  out.dec_rad = astro::deg2rad(f.dec_deg);
  out.note = "DD:" + f.name;
  return true;
}

void Scheduler::interrupt(const DecisionInput& in, DecisionKind kind, int cell, int band, Decision& out) {
  compute_slews({cell});
  const int one[1] = {cell};
  cell_features(in, one);
  out.kind = kind;
  out.cell = cell;
  out.band = band;
  out.explanation.chosen = candidate(band * model_.grid->size() + cell);
  out.explanation.excluded.assign(constraints_.size(), 0);
}

// The paper's pipeline (sections 2-4): interruptions, then features and feasibility, the basis functions of
// the feasible pairs and the argmin of the linear policy, with the explanation of the choice.
Decision Scheduler::decide(const DecisionInput& in) {
  prepare(in);
  evaluated_ = false;
  Decision out;
  // A target of opportunity's follow-up comes first: it cannot wait (issue 26).
  if (too(in, out)) return out;
  // A deep drilling sequence that is due pre-empts the policy (paper section 4.2).
  if (deep_drilling(in, out)) return out;
  // So does the twilight near-Sun survey in the bright end of twilight (issue 26).
  if (twilight_near_sun(in, out)) return out;
  // Feasibility (paper Table 4 and the masks): what each constraint excluded goes into the explanation.
  apply_constraints(in, out.explanation);
  collect_feasible(out.explanation);
  // The separate pair-tracking process of the Modified scheduler may narrow the choice to one due pair.
  if (track_pair(in)) {
    out.kind = DecisionKind::pair;
    out.note = "pair";
  }
  out.explanation.feasible = static_cast<int>(pairs_.size());
  if (pairs_.empty()) {
    out.kind = DecisionKind::none;
    out.why_none = why_none(out.explanation);
    return out;
  }
  // The linear policy: argmin over the feasible pairs of sum_k theta_k Phi_k (paper eq. 9).
  const std::size_t best = evaluate_policy();
  evaluated_ = true;
  const int p = pairs_[best];
  if (out.kind == DecisionKind::none) out.kind = DecisionKind::survey;
  out.cell = ctx_.cell_of(p);
  out.band = ctx_.band_of(p);
  dither(out.cell, out);
  explain(best, out.explanation);
  return out;
}

void Scheduler::apply_constraints(const DecisionInput& in, Explanation& ex) {
  const int n = model_.grid->size();
  const std::size_t np = static_cast<std::size_t>(n) * sky::kNumBands;
  ex.excluded.assign(constraints_.size(), 0);
  int counted = 0;  // codes up to this one are counted
  // Drops dead cells and counts the codes in (counted, code]. A stale alive list is harmless (constraints
  // test each pair), so this is only done where it pays: after the first constraint (by default the airmass
  // horizon, which cuts most of the sky), before the slew map, and at the end.
  auto refresh = [&](int code) {
    alive_.refresh(excluded_, n, sky::kNumBands, ctx_.alive_cells, counted, code, ex.excluded);
    counted = code;
  };
  auto start_fresh = [&] {
    excluded_.assign(np, 0);
    ctx_.alive_cells.resize(n);
    std::iota(ctx_.alive_cells.begin(), ctx_.alive_cells.end(), 0);
  };
  // The leading constraints that depend only on the conditions snapshot run once per snapshot; the other
  // decisions of the snapshot start from their exclusions, alive cells and counts.
  int k0 = 0;
  const bool reuse = in.snapshot_id != 0 && snapshot_prefix_ > 0;
  if (reuse && snapshot_.id == in.snapshot_id && snapshot_.loaded == in.telescope.loaded &&
      snapshot_.dome_open == in.dome_open) {
    excluded_ = snapshot_.excluded;
    ctx_.alive_cells = snapshot_.alive_cells;
    std::copy(snapshot_.counts.begin(), snapshot_.counts.end(), ex.excluded.begin());
    k0 = counted = snapshot_prefix_;
  } else if (reuse) {
    snapshot_constraints(ctx_, alive_, excluded_, ex.excluded);
    counted = snapshot_prefix_;
    snapshot_.id = in.snapshot_id;
    snapshot_.loaded = in.telescope.loaded;
    snapshot_.dome_open = in.dome_open;
    snapshot_.excluded = excluded_;
    snapshot_.alive_cells = ctx_.alive_cells;
    snapshot_.counts.assign(ex.excluded.begin(), ex.excluded.begin() + snapshot_prefix_);
    k0 = snapshot_prefix_;
  } else {
    start_fresh();
  }
  // f4 and the time since the last visit, for the cells the constraints still look at; f1 (the slew map)
  // only for the cells the cheaper constraints leave, before the first constraint that reads it.
  cell_features(in, ctx_.alive_cells);
  slews_done_ = false;
  const int nc = static_cast<int>(constraints_.size());
  for (int k = k0; k < nc; ++k) {
    if (constraints_[k]->needs_slew() && !slews_done_) {
      // From a snapshot's alive cells, the constraints since touch few cells (those visited tonight, the
      // last field, those short of time): the slew map of the few they killed costs less than a pass to
      // drop them, which collect_feasible makes anyway.
      if (k0 == 0) refresh(k);
      compute_slews(ctx_.alive_cells);
      slews_done_ = true;
    }
    constraints_[k]->apply(ctx_, static_cast<std::uint8_t>(k + 1), excluded_);
    // The last constraint's count is taken by collect_feasible, in the pass that gathers the pairs.
    if (k == 0 && k != nc - 1) refresh(k + 1);
  }
  counted_ = counted;
}

void Scheduler::snapshot_constraints(DecisionContext& ctx, AliveCells& alive,
                                     std::vector<std::uint8_t>& excluded, std::span<int> counts) const {
  const int n = model_.grid->size();
  excluded.assign(static_cast<std::size_t>(n) * sky::kNumBands, 0);
  ctx.alive_cells.resize(n);
  std::iota(ctx.alive_cells.begin(), ctx.alive_cells.end(), 0);
  int counted = 0;
  for (int k = 0; k < snapshot_prefix_; ++k) {
    constraints_[k]->apply(ctx, static_cast<std::uint8_t>(k + 1), excluded);
    // After the first (by default the airmass horizon, which cuts most of the sky) and at the end.
    if (k == 0 || k == snapshot_prefix_ - 1) {
      alive.refresh(excluded, n, sky::kNumBands, ctx.alive_cells, counted, k + 1, counts);
      counted = k + 1;
    }
  }
}

void Scheduler::prepare_snapshot(const DecisionInput& in, SnapshotCache& out) {
  out.id = 0;  // nothing to adopt unless completed
  const int n = model_.grid->size();
  if (in.snapshot_id == 0 || in.conditions == nullptr || in.state == nullptr || in.conditions->size() != n ||
      in.state->num_cells() != n)
    return;  // nothing prepared: the decisions of that snapshot compute it (and say what is wrong)
  DecisionContext ctx;
  ctx.model = &model_;
  ctx.set_num_cells(n);
  set_input(ctx, in);
  for (const auto& bf : bfs_) bf->prepare_snapshot(ctx);
  if (snapshot_prefix_ == 0) return;
  AliveCells alive;
  std::vector<int> counts(constraints_.size(), 0);
  ctx.alive_cells = std::move(out.alive_cells);
  snapshot_constraints(ctx, alive, out.excluded, counts);
  out.alive_cells = std::move(ctx.alive_cells);
  out.counts.assign(counts.begin(), counts.begin() + snapshot_prefix_);
  out.loaded = in.telescope.loaded;
  out.dome_open = in.dome_open;
  out.id = in.snapshot_id;
}

void Scheduler::collect_feasible(Explanation& ex) {
  const int n = model_.grid->size();
  const int nc = static_cast<int>(constraints_.size());
  alive_.collect(excluded_, n, sky::kNumBands, ctx_.alive_cells, counted_, nc, ex.excluded, pairs_);
  if (!slews_done_ && !pairs_.empty()) {
    compute_slews(ctx_.alive_cells);
    // Without a mount-limit constraint configured, unreachable pairs are still dropped.
    std::erase_if(pairs_, [&](int p) { return ctx_.slew_reason(p) != 0; });
  }
}

bool Scheduler::track_pair(const DecisionInput& in) {
  if (!model_.params.pair_tracking || pairs_.empty()) return false;
  // The oldest first visit of tonight that is due for its second, among the feasible pairs.
  // With colour pairs, a due pair whose second band is the filter in the beam goes first (no filter change):
  // the seconds are taken in runs of one band, as rubin's blobs take theirs.
  int due_cell = -1;
  const float gap = static_cast<float>(model_.params.pair_tracking_gap_min);
  const bool colour = model_.params.colour_pairs();
  const int beam = in.telescope.band;
  float oldest = 0.0f;
  bool oldest_in_beam = false;
  // A run of seconds under way (the last visit a second, in the beam's band) goes on through every second in
  // the beam's band inside the pair window, as the second half of rubin's blob runs through once begun: a
  // run that caught up with the gap's front would otherwise hand the telescope to a first visit elsewhere
  // and come back for each second as it falls due (a year of config/baseline.yaml: open-shutter fraction
  // 0.691 to 0.705, the median gap 38.0 to 37.7 min).
  const FeatureState& st = *in.state;
  const bool run_on = colour && st.last_cell() >= 0 && st.last_visit_band() == beam &&
                      st.cell_visits_tonight(st.last_cell()) == 2;
  const float window_start = static_cast<float>(model_.params.w1_min);
  // A second is pressed once it is half way from the tracker's gap to the window's end: then it goes now or
  // never (below, and for the order of a run).
  const float urgent_min = 0.5f * (gap + static_cast<float>(model_.params.w2_min));
  int near_cell = -1;
  float near_slew = 0.0f;
  for (int p : pairs_) {
    const int c = ctx_.cell_of(p);
    if (st.cell_visits_tonight(c) != 1) continue;  // most pairs: no look-up of the region's rules
    const RegionRules* r = model_.rules(c);
    if (r == nullptr || !r->pairs) continue;
    const float age = ctx_.since_last_tonight_min[c];
    const bool in_beam = colour && ctx_.band_of(p) == beam;
    if (age < gap && !(run_on && in_beam && age >= window_start)) continue;
    if (due_cell < 0 || (in_beam && !oldest_in_beam) || (in_beam == oldest_in_beam && age > oldest)) {
      due_cell = c;
      oldest = age;
      oldest_in_beam = in_beam;
    }
    // A run goes on to the nearest of its seconds (the shortest move, as a blob's path), the oldest only once
    // it is pressed: taken oldest first, a run followed the order its first visits were taken in, jumps
    // between blobs included (a year of config/baseline.yaml, seeds 1 and 2: open-shutter fraction 0.704
    // and 0.707 to 0.708 and 0.710, the gap's median 37.1 and 36.9 to 37.0 and 37.0 min).
    if (run_on && in_beam && age >= window_start) {
      const float slew = ctx_.slew_s(p);
      if (std::isfinite(slew) && (near_cell < 0 || slew < near_slew)) {
        near_cell = c;
        near_slew = slew;
      }
    }
  }
  if (due_cell < 0) return false;
  if (near_cell >= 0 && oldest_in_beam && oldest < urgent_min) due_cell = near_cell;
  // A filter change for the seconds is worth it once the run it starts repays it: at least as many seconds
  // due in the new band as visits fit in a filter change (120 s over a ~34 s visit: 4 for LSST), or the
  // oldest half way from the gap to the window's end (then it goes now or never).
  if (colour && !oldest_in_beam) {
    const observatory::Observatory& obs = *model_.observatory;
    int due_in_band = 0;
    const int band = [&] {
      for (int p : pairs_)
        if (ctx_.cell_of(p) == due_cell) return ctx_.band_of(p);
      return -1;
    }();
    for (int p : pairs_) {
      const int c = ctx_.cell_of(p);
      if (ctx_.band_of(p) != band || st.cell_visits_tonight(c) != 1) continue;
      const RegionRules* r = model_.rules(c);
      due_in_band += r != nullptr && r->pairs && ctx_.since_last_tonight_min[c] >= gap;
    }
    const double run_needed = std::ceil(obs.params().filter_change_s / obs.visit_time_s(band < 0 ? 0 : band));
    if (due_in_band < run_needed && oldest < urgent_min) return false;
  }
  if (oldest_in_beam)
    std::erase_if(pairs_, [&](int p) { return ctx_.cell_of(p) != due_cell || ctx_.band_of(p) != beam; });
  else
    std::erase_if(pairs_, [&](int p) { return ctx_.cell_of(p) != due_cell; });
  return true;
}

std::string Scheduler::why_none(const Explanation& ex) const {
  const std::size_t np = static_cast<std::size_t>(model_.grid->size()) * sky::kNumBands;
  std::vector<int> order(constraints_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return ex.excluded[a] > ex.excluded[b]; });
  if (!order.empty() && static_cast<std::size_t>(ex.excluded[order[0]]) == np)
    return fmt::format("no feasible pair: {}", constraints_[order[0]]->describe(ctx_));
  std::string why = "no feasible pair:";
  int shown = 0;
  for (int k : order) {
    if (ex.excluded[k] == 0 || shown == 3) break;
    why += fmt::format("{} {} ({} pairs)", shown ? ";" : "", constraints_[k]->describe(ctx_), ex.excluded[k]);
    ++shown;
  }
  return why;
}

std::size_t Scheduler::evaluate_policy() {
  const std::size_t m = pairs_.size(), nb = bfs_.size();
  if (fused_ && !keep_phi_) {
    // fused_pass sets each cost it sums (the pairs of a band skipped are set to +inf instead): no zeroing
    // pass over every pair first.
    cost_.resize(m);
    // Phi itself is recomputed for the explained candidates only.
    phi_.clear();
    for (const auto& bf : bfs_) bf->begin_cost(ctx_);
    // Bands are skipped only when no other candidate is kept and every theta is >= 0 (so that a lower
    // bound of each Phi bounds the cost).
    if (model_.params.explain_top_k == 0 &&
        std::all_of(theta_.begin(), theta_.end(), [](float t) { return t >= 0.0f; }))
      return fused_pass_by_band();
    fused_pass(0, m);
    return first_argmin(cost_.data(), m);
  }
  cost_.assign(m, 0.0f);
  phi_.resize(m * nb);
  for (std::size_t k = 0; k < nb; ++k) {
    float* phi = phi_.data() + k * m;
    bfs_[k]->evaluate(ctx_, pairs_, phi);
    const float t = theta_[k];
    for (std::size_t i = 0; i < m; ++i) cost_[i] += t * phi[i];
  }
  return first_argmin(cost_.data(), m);
}

// Block by block (L1-sized), each pair's cell and band worked out once for every term: the same sums in
// the same order as one basis function at a time, without a pass over all the pairs per basis function.
void Scheduler::fused_pass(std::size_t begin, std::size_t end) {
  constexpr std::size_t kBlock = 256;
  std::array<int, kBlock> cells, bands;
  std::array<float, kBlock> scratch;
  const int n = ctx_.num_cells();
  for (std::size_t i0 = begin; i0 < end; i0 += kBlock) {
    const std::span<const int> block(pairs_.data() + i0, std::min(kBlock, end - i0));
    std::fill_n(cost_.data() + i0, block.size(), 0.0f);  // the block's sums start from 0, as evaluate()'s
    for (std::size_t j = 0; j < block.size(); ++j) {
      bands[j] = ctx_.band_of(block[j]);
      cells[j] = block[j] - bands[j] * n;
    }
    for (std::size_t k = 0; k < bfs_.size(); ++k)
      bfs_[k]->add_cost(ctx_, block, cells.data(), bands.data(), theta_[k], cost_.data() + i0,
                        scratch.data());
  }
}

// The fused pass band by band (the pairs are band-major): the beam's band first, then each other band in
// the order of its lower bound, sum_k theta_k min Phi_k over its pairs (every theta_k >= 0), skipped when
// that bound is above the best cost found so far: none of its pairs could be chosen, and their costs are
// set to +inf. The bound is summed in the costs' order, float rounding being monotone, and compared with a
// margin far above the rounding of a fused multiply-add, so the argmin is the one of the full pass, bit for
// bit. The first pair is always costed (first_argmin keeps a NaN there).
std::size_t Scheduler::fused_pass_by_band() {
  const std::size_t m = pairs_.size();
  const int n = ctx_.num_cells();
  std::array<std::size_t, sky::kNumBands + 1> start{};
  {
    std::size_t i = 0;
    for (int b = 0; b < sky::kNumBands; ++b) {
      start[b] = i;
      while (i < m && pairs_[i] < (b + 1) * n) ++i;
    }
    start[sky::kNumBands] = i;
    if (i != m) {  // not band-major after all: the whole pass
      fused_pass(0, m);
      return first_argmin(cost_.data(), m);
    }
  }
  // Each band's lowest cost (+inf for a band skipped, or empty), for the bound test and the argmin.
  std::array<float, sky::kNumBands> low{};
  low.fill(INFINITY);
  auto range_min = [&](int b) {
    low[b] = lowest_cost(cost_.data() + start[b], start[b + 1] - start[b]);
    return low[b];
  };
  const int beam = ctx_.telescope.band;
  float best = INFINITY;
  if (beam >= 0 && beam < sky::kNumBands && start[beam + 1] > start[beam]) {
    fused_pass(start[beam], start[beam + 1]);
    best = range_min(beam);
  }
  std::array<std::pair<float, int>, sky::kNumBands> order{};
  int others = 0;
  for (int b = 0; b < sky::kNumBands; ++b) {
    if (b == beam || start[b + 1] == start[b]) continue;
    float bound = 0.0f;
    bool bounded = true;
    for (std::size_t k = 0; k < bfs_.size() && bounded; ++k) {
      float phi_min = 0.0f;
      bounded = bfs_[k]->phi_lower_bound(ctx_, b, phi_min);
      bound += theta_[k] * phi_min;
    }
    order[others++] = {bounded ? bound : -INFINITY, b};
  }
  for (int o = 1; o < others; ++o)  // insertion sort of at most five bands by bound, then band
    for (int q = o; q > 0 && order[q] < order[q - 1]; --q) std::swap(order[q], order[q - 1]);
  for (int o = 0; o < others; ++o) {
    const auto [bound, b] = order[o];
    if (bound > best + 1e-3f * (1.0f + std::fabs(best))) {
      std::fill(cost_.begin() + static_cast<std::ptrdiff_t>(start[b]),
                cost_.begin() + static_cast<std::ptrdiff_t>(start[b + 1]), INFINITY);
      if (start[b] == 0) {
        fused_pass(0, 1);
        low[b] = lowest_cost(cost_.data(), 1);
      }
      ++bands_skipped_;
      continue;
    }
    fused_pass(start[b], start[b + 1]);
    const float band_low = range_min(b);
    best = band_low < best ? band_low : best;
  }
  return first_argmin_by_range(cost_.data(), start, low);
}

std::size_t first_argmin(const float* cost, std::size_t m) {
  // The first index of the lowest cost (ties to the lowest pair index, band-major: deterministic), as the
  // scan "best = i if cost[i] < cost[best]" finds it: NaN costs are never chosen unless the first one is
  // NaN, which then stays chosen. In two passes, so that the first vectorises (lowest_cost), then its first
  // index.
  if (m == 0 || std::isnan(cost[0])) return 0;
  const float low = lowest_cost(cost, m);
  // -0 and +0 are equal here as in the scan, which keeps the first of either. cost[0] is a number, so low
  // is one of the costs.
  std::size_t best = 0;
  while (!(cost[best] == low)) ++best;
  return best;
}

float lowest_cost(const float* cost, std::size_t m) {
  // 8 running minima (a select per lane, no reduction across lanes inside the loop); a NaN never wins the
  // select. Which of -0 and +0 is kept may differ from a scan's, and they compare equal.
  constexpr std::size_t kLanes = 8;
  float lane[kLanes];
  for (float& v : lane) v = INFINITY;
  std::size_t i = 0;
  for (; i + kLanes <= m; i += kLanes)
    for (std::size_t l = 0; l < kLanes; ++l) lane[l] = cost[i + l] < lane[l] ? cost[i + l] : lane[l];
  float low = lane[0];
  for (std::size_t l = 1; l < kLanes; ++l) low = lane[l] < low ? lane[l] : low;
  for (; i < m; ++i) low = cost[i] < low ? cost[i] : low;
  return low;
}

std::size_t first_argmin_by_range(const float* cost, std::span<const std::size_t> start,
                                  std::span<const float> low) {
  if (start.size() != low.size() + 1) throw Error("first_argmin_by_range: ranges and their lows differ");
  const std::size_t m = start.back();
  if (m == 0 || std::isnan(cost[0])) return 0;
  float lowest = INFINITY;
  for (float v : low) lowest = v < lowest ? v : lowest;
  // The first range holding the lowest: no cost before it equals it (each earlier range's lowest is
  // higher). When the lowest is +inf a range of NaNs may hold it by its initial value; the search then runs
  // on, and ends at the first +inf, which cost[0] (a number, at most the lowest) guarantees.
  std::size_t best = 0;
  for (std::size_t r = 0; r < low.size(); ++r)
    if (start[r + 1] > start[r] && low[r] == lowest) {
      best = start[r];
      break;
    }
  while (!(cost[best] == lowest)) ++best;
  return best;
}

void Scheduler::explain(std::size_t best, Explanation& ex) {
  const std::size_t m = pairs_.size(), nb = bfs_.size();
  auto fill = [&](std::size_t i) {
    Candidate c;
    c.cell = ctx_.cell_of(pairs_[i]);
    c.band = ctx_.band_of(pairs_[i]);
    c.features = ctx_.features(pairs_[i]);
    c.phi.resize(nb);
    double cost = 0.0;
    const int one[1] = {pairs_[i]};
    for (std::size_t k = 0; k < nb; ++k) {
      if (phi_.empty()) bfs_[k]->evaluate(ctx_, one, &phi_one_);  // the fused pass kept no Phi
      c.phi[k] = phi_.empty() ? phi_one_ : phi_[k * m + i];
      cost += static_cast<double>(theta_[k]) * c.phi[k];
    }
    c.cost = cost;
    return c;
  };
  ex.chosen = fill(best);
  const int k = std::min<int>(model_.params.explain_top_k, static_cast<int>(m) - 1);
  if (k <= 0) return;
  std::vector<std::size_t> idx(m);
  std::iota(idx.begin(), idx.end(), 0);
  auto less = [&](std::size_t a, std::size_t b) {
    return cost_[a] < cost_[b] || (cost_[a] == cost_[b] && a < b);
  };
  std::partial_sort(idx.begin(), idx.begin() + k + 1, idx.end(), less);
  for (int j = 0; j <= k; ++j)
    if (idx[j] != best) ex.candidates.push_back(fill(idx[j]));
  if (static_cast<int>(ex.candidates.size()) > k) ex.candidates.resize(k);
}

}  // namespace fbsched::scheduler
