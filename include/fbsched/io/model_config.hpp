#pragma once
// Builds the read-only models from a Config, with range checks that name the key and file line.
#include "fbsched/astro/almanac.hpp"
#include "fbsched/astro/site.hpp"
#include "fbsched/io/config.hpp"
#include "fbsched/metrics/metrics.hpp"
#include "fbsched/observatory/params.hpp"
#include "fbsched/scheduler/params.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sky/conditions.hpp"
#include "fbsched/sky/depth.hpp"
#include "fbsched/sky/field_of_view.hpp"
#include "fbsched/sky/footprint.hpp"
#include "fbsched/sky/grid.hpp"
#include "fbsched/weather/weather.hpp"

namespace fbsched::io {

astro::Site site_from(const Config& c);
astro::AlmanacOptions almanac_options_from(const Config& c);
double survey_start_from(const Config& c);
// The telescope's bands (band_names) and their slots.
sky::BandNames band_names_from(const Config& c);
// A band of the telescope by name, or a one-line error naming the key.
int band_of(const ConfigView& v, const std::string& key, const std::string& name);
sky::BandTable bands_from(const Config& c);
sky::SeeingParams seeing_params_from(const Config& c);
sky::SkyBrightnessParams sky_brightness_from(const Config& c);
sky::ConditionsParams conditions_params_from(const Config& c);
sky::SkyGrid grid_from(const Config& c);
sky::FootprintSpec footprint_from(const Config& c);
// The field of view (camera section, with sky_grid.fov_radius_deg for a circle) and the radius of its
// equal-area circle.
sky::FieldOfView field_of_view_from(const Config& c);
double fov_radius_deg_from(const Config& c);
// The camera's detector noise, for bands given by their zero point.
sky::DetectorNoise detector_noise_from(const Config& c);
weather::WeatherParams weather_params_from(const Config& c);
// The observatory section, with the field of view from sky_grid and the exposures from bands.
observatory::ObservatoryParams observatory_params_from(const Config& c);
// The scheduler and deep_drilling sections; plug-in names are checked against the registry.
scheduler::SchedulerParams scheduler_params_from(const Config& c);
// Section sim: the night loop's steps and first filter.
sim::SimParams sim_params_from(const Config& c);
// Metrics on a HEALPix evaluation grid of the given nside (a power of two, 1-1024) with the configuration's
// field of view, footprint and reference depths.
metrics::MetricsParams metrics_params_from(const Config& c, int nside);

}  // namespace fbsched::io
