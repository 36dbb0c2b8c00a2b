#pragma once
// The service's request bodies (issue 15), checked field by field: every problem is a RequestError (400)
// whose one-line message names the field by its path ("field 'telescope.alt_deg': ..."). Unknown fields are
// errors too, so a misspelt one is never silently ignored.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fbsched/io/opsim_db.hpp"
#include "fbsched/observatory/observatory.hpp"
#include "fbsched/sim/operations.hpp"

namespace fbsched::ops {

// A visit as the telescope reports it: time, pointing and band, and whichever OpSim columns it measured.
struct ReportedVisit {
  double mjd = 0.0, ra_deg = 0.0, dec_deg = 0.0;
  char band = 'r';
  std::vector<std::pair<double sim::VisitRow::*, double>> numbers;  // given columns
  std::optional<int> nexp;
  std::vector<std::pair<std::string sim::VisitRow::*, std::string>> texts;
  // The given columns over the models' row.
  void apply(sim::VisitRow& row) const;
};

// A request body as JSON: anything that is not (bad syntax, a number out of double's range such as 1e400,
// invalid UTF-8) is a RequestError 400 "malformed JSON: ...".
nlohmann::json parse_body(const std::string& text);

class Object {
 public:
  // path: the object's place in the body ("" for the body itself); it must be a JSON object.
  // names: the telescope's bands, which band fields are read against.
  Object(const nlohmann::json& j, std::string path, sky::BandNames names = {});
  // A sub-object (required or absent: an empty object).
  Object object(const std::string& key, bool required) const;
  // "mjd" (a number) or "time" (an ISO date or MJD text), exactly one.
  double time() const;
  observatory::TelescopeState telescope(observatory::BandMask default_loaded) const;
  // "conditions": fwhm500, cloud, dome_open, each optional.
  sim::Measured measured() const;
  std::string client_id() const;  // "id": a non-empty string or an integer
  std::optional<std::string> optional_text(const std::string& key, std::size_t max_length) const;
  ReportedVisit reported_visit() const;
  // Fails on any key not in allowed.
  void only(const std::vector<std::string>& allowed) const;

 private:
  std::string field(const std::string& key) const;
  std::optional<double> number(const std::string& key, double lo, double hi, bool lo_open = false,
                               bool hi_open = false) const;
  const nlohmann::json& j_;
  std::string path_;
  sky::BandNames names_;
};

}  // namespace fbsched::ops
