#include "fbsched/weather/seeing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/random.hpp"
#include "fbsched/weather/clouds.hpp"

namespace fbsched::weather {

using util::Stream;

void SeeingModelParams::validate() const {
  if (!(median_fwhm500_arcsec > 0.0 && median_fwhm500_arcsec < 10.0))
    throw Error(
        fmt::format("seeing.median_fwhm500_arcsec {} is out of range (0, 10)", median_fwhm500_arcsec));
  if (!(sigma_ln >= 0.0 && sigma_ln < 3.0))
    throw Error(fmt::format("seeing.sigma_ln {} is out of range [0, 3)", sigma_ln));
  if (!(correlation_time_h > 0.0)) throw Error("seeing.correlation_time_h must be positive");
  if (!(step_min > 0.0 && step_min <= 120.0)) throw Error("seeing.step_min must be in (0, 120]");
  validate_monthly_table("seeing.median_fwhm500_by_month_arcsec", median_fwhm500_by_month_arcsec, 0.0, 10.0);
}

namespace {
// ln FWHM_500 = ln(median) + sigma x, the block's median the month's (at the block's midnight) where the site
// gives one by month.
DayBlockSeries::Marginal ln_fwhm_marginal(const SeeingModelParams& p, double noon) {
  return [p, noon](double x, long block) {
    const double median =
        p.median_fwhm500_by_month_arcsec.empty()
            ? p.median_fwhm500_arcsec
            : monthly_value(p.median_fwhm500_by_month_arcsec, static_cast<double>(block) + noon + 0.5);
    return std::log(median) + p.sigma_ln * x;
  };
}
const SeeingModelParams& validated(const SeeingModelParams& p) {
  p.validate();
  return p;
}
}  // namespace

LogNormalSeeing::LogNormalSeeing(const SeeingModelParams& params, std::uint64_t seed,
                                 double noon_day_fraction)
    : ln_fwhm_(seed, Stream::kSeeing, noon_day_fraction, validated(params).step_min,
               params.correlation_time_h, ln_fwhm_marginal(params, noon_day_fraction)) {}

double LogNormalSeeing::fwhm500_arcsec(double mjd) {
  return std::exp(ln_fwhm_.value(mjd));
}

ReplaySeeing::ReplaySeeing(const std::string& csv_path) : path_(csv_path) {
  const util::CsvTable t = util::read_csv(csv_path);
  const int cm = t.column("mjd"), cv = t.column("fwhm500");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double m = t.number(r, cm), v = t.number(r, cv);
    if (!mjd_.empty() && !(m > mjd_.back())) t.fail_row(r, "mjd values must increase");
    if (!(v > 0.0 && v < 10.0)) t.fail_row(r, fmt::format("fwhm500 {} is out of range (0, 10)", v));
    mjd_.push_back(m);
    value_.push_back(v);
  }
  if (mjd_.size() < 2) throw Error(fmt::format("{}: a seeing series needs at least two rows", csv_path));
}

double ReplaySeeing::fwhm500_arcsec(double mjd) {
  if (mjd < mjd_.front() || mjd > mjd_.back())
    throw Error(
        fmt::format("seeing series {} covers MJD {} to {}, not {}", path_, mjd_.front(), mjd_.back(), mjd));
  const auto it = std::upper_bound(mjd_.begin(), mjd_.end(), mjd);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - mjd_.begin()), mjd_.size() - 1);
  const std::size_t j = k - 1;
  const double w = (mjd - mjd_[j]) / (mjd_[k] - mjd_[j]);
  return (1.0 - w) * value_[j] + w * value_[k];
}

}  // namespace fbsched::weather
