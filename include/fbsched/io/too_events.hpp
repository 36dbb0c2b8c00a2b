#pragma once
// Target-of-opportunity events as JSON (issue 26): what `fbsched too-events` writes, `too.events` reads, the
// service's POST /v1/too and Python's Survey.add_too take. One event is an object {id, mjd (the alert),
// ra_deg, dec_deg, radius_deg | map (a HEALPix probability map: FITS, its first column, or CSV hpid,prob),
// credible (0.9), expiry_days (3), sequence (a name in too.sequences), kind ("")}; unknown keys besides
// area_deg2 (informational) are refused, so that a misspelt key never passes unnoticed.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fbsched/scheduler/params.hpp"

namespace fbsched::io {

// One event, checked against the sequences (too.sequences), the survey's start and the ids taken. Throws
// Error "event ID: what is wrong" (the id, or #index when it has none).
scheduler::TooEvent parse_too_event(const nlohmann::json& j, const scheduler::TooParams& too,
                                    double start_mjd, const std::string& fallback_name = "#0");
// The events of a JSON list (a file's content), each checked and the ids unique; messages name the file.
std::vector<scheduler::TooEvent> parse_too_events(const std::string& path, const scheduler::TooParams& too,
                                                  double start_mjd);
// An event as JSON (the keys parse_too_event reads; a map event keeps its file and level, and its credible
// region's pixels as map_nside and map_pixels, which parse_too_event takes in place of reading the file).
nlohmann::json too_event_json(const scheduler::TooEvent& e, const scheduler::TooParams& too);

// A HEALPix probability map's credible region: the pixels (RING, at the map's nside) of highest probability
// whose sum reaches `credible` of the total, most probable first. Throws Error naming the file.
struct CredibleRegion {
  int nside = 0;
  std::vector<std::int64_t> pixels;
  double area_deg2 = 0.0;
  double peak_ra_deg = 0.0, peak_dec_deg = 0.0;  // the most probable pixel's centre
};
CredibleRegion read_credible_region(const std::string& path, double credible);

}  // namespace fbsched::io
