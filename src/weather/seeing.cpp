#include "fbsched/weather/seeing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fbsched/util/csv.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/random.hpp"
#include "fbsched/weather/clouds.hpp"

namespace fbsched::weather {

using util::make_stream;
using util::standard_normal;
using util::Stream;

void SeeingModelParams::validate() const {
  if (!(median_fwhm500_arcsec > 0.0 && median_fwhm500_arcsec < 10.0))
    throw Error(
        fmt::format("seeing.median_fwhm500_arcsec {} is out of range (0, 10)", median_fwhm500_arcsec));
  if (!(sigma_ln >= 0.0 && sigma_ln < 3.0))
    throw Error(fmt::format("seeing.sigma_ln {} is out of range [0, 3)", sigma_ln));
  if (!(correlation_time_h > 0.0)) throw Error("seeing.correlation_time_h must be positive");
  if (!(step_min > 0.0 && step_min <= 120.0)) throw Error("seeing.step_min must be in (0, 120]");
  if (!median_fwhm500_by_month_arcsec.empty()) {
    if (median_fwhm500_by_month_arcsec.size() != 12)
      throw Error(fmt::format("seeing.median_fwhm500_by_month_arcsec has {} values (12 months)",
                              median_fwhm500_by_month_arcsec.size()));
    for (double f : median_fwhm500_by_month_arcsec)
      if (!(f > 0.0 && f < 10.0))
        throw Error(fmt::format("seeing.median_fwhm500_by_month_arcsec: {} is out of range (0, 10)", f));
  }
}

LogNormalSeeing::LogNormalSeeing(const SeeingModelParams& params, std::uint64_t seed,
                                 double noon_day_fraction)
    : params_(params), seed_(seed), noon_(noon_day_fraction) {
  params_.validate();
}

void LogNormalSeeing::fill_block(long block) {
  const double step_h = params_.step_min / 60.0;
  const int samples = static_cast<int>(std::ceil(24.0 / step_h)) + 2;
  const double phi = std::exp(-step_h / params_.correlation_time_h);
  const double innovation = std::sqrt(1.0 - phi * phi);
  std::mt19937_64 g = make_stream(seed_, Stream::kSeeing, block);
  ln_fwhm_.resize(samples);
  double x = standard_normal(g);  // stationary start
  // The block's median: the month's (at the block's midnight) where the site gives one by month.
  const double ln_median = std::log(
      params_.median_fwhm500_by_month_arcsec.empty()
          ? params_.median_fwhm500_arcsec
          : monthly_value(params_.median_fwhm500_by_month_arcsec, static_cast<double>(block) + noon_ + 0.5));
  for (int k = 0; k < samples; ++k) {
    ln_fwhm_[k] = ln_median + params_.sigma_ln * x;
    x = phi * x + innovation * standard_normal(g);
  }
  block_ = block;
  have_block_ = true;
}

double LogNormalSeeing::fwhm500_arcsec(double mjd) {
  const double day = mjd - noon_;
  const long block = static_cast<long>(std::floor(day));
  if (!have_block_ || block != block_) fill_block(block);
  const double pos = (day - static_cast<double>(block)) * 1440.0 / params_.step_min;
  const int k = std::min(static_cast<int>(pos), static_cast<int>(ln_fwhm_.size()) - 2);
  const double w = pos - k;
  return std::exp((1.0 - w) * ln_fwhm_[k] + w * ln_fwhm_[k + 1]);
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
