// The service's writes (issue 23): a run of reports built from the input's bytes (times, pointings, bands,
// measured columns, ids that repeat, decision ids from the service's own answers or forged), sent through
// POST /v1/next and /v1/observed against one live service. After every report the service accepts, the
// database must open in every reader (OpsimDb's visits, nights and explanations; the metrics' reader;
// explain of the new visit): a stored visit a reader refuses is a failure (abort), as is any answer that
// is not a 2xx or a 4xx RequestError.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "fbsched/io/config.hpp"
#include "fbsched/io/explain.hpp"
#include "fbsched/io/model_config.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/ops/request.hpp"
#include "fbsched/ops/service.hpp"
#include "fbsched/sim/simulator.hpp"

namespace {

using nlohmann::json;

struct Fixture {
  std::string db;
  std::unique_ptr<fbsched::ops::Service> service;
  std::unique_ptr<fbsched::sim::Simulator> clock;  // the survey's night times
  long stored = 0, checked = 0;
};

Fixture& fixture() {
  static Fixture f = [] {
    Fixture x;
    const auto d = std::filesystem::temp_directory_path() /
                   ("fbsched_fuzz_service_writes_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    x.db = (d / "fuzz.db").string();
    static const fbsched::io::Config config = fbsched::io::Config::from_text("sky_grid:\n  nside: 16\n", "f");
    x.service = std::make_unique<fbsched::ops::Service>(config, 1, x.db, NAN);
    x.clock = std::make_unique<fbsched::sim::Simulator>(x.service->model(), 1,
                                                        fbsched::io::sim_params_from(config));
    std::atexit([] {
      std::fprintf(stderr, "fuzz_service_writes: %ld visits stored, %ld reader checks, 0 unreadable\n",
                   fixture().stored, fixture().checked);
    });
    return x;
  }();
  return f;
}

// Bytes as a stream of small numbers.
struct Bytes {
  const std::uint8_t* p;
  std::size_t n, i = 0;
  unsigned u8() { return i < n ? p[i++] : 0u; }
  double unit() { return (u8() * 256.0 + u8()) / 65535.0; }
};

void check_readers(Fixture& f, std::int64_t id) {
  try {
    const fbsched::io::OpsimDb d = fbsched::io::OpsimDb::open(f.db, false);
    (void)d.visits();
    (void)d.nights();
    (void)d.explanations();
    (void)fbsched::io::explain_visit(d, id);
    (void)fbsched::io::read_visit_table(f.db);
    ++f.checked;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unreadable after storing visit %lld: %s\n", static_cast<long long>(id), e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Fixture& f = fixture();
  Bytes b{data, size};
  static const char* kColumns[] = {"fiveSigmaDepth", "airmass",   "seeingFwhmEff",     "seeingFwhm500",
                                   "skyBrightness",  "cloud",     "visitExposureTime", "visitTime",
                                   "rotSkyPos",      "rotTelPos", "altitude",          "azimuth",
                                   "moonPhase",      "slewTime",  "cummTelAz",         "paraAngle"};
  static double clock_s = 0.0;  // the reports' time runs on over the run, mostly forward
  static std::string last_decision;
  static double last_ra = 0.0, last_dec = -30.0;
  for (int step = 0; step < 8 && b.i < b.n; ++step) {
    const unsigned op = b.u8();
    // The reports' time runs on through the survey's nights (20,000 s of the clock a night, a few hundred
    // nights an hour), now and then a little back, or anywhere in the night and its twilights.
    clock_s += 10.0 * b.unit() - (op & 0x80 ? 3.0 : 0.0);
    const int night = static_cast<int>(std::max(clock_s, 0.0) / 20000.0);
    const auto nt = f.clock->night_times(night);
    const double evening = nt.evening_night_mjd, morning = nt.morning_night_mjd;
    if (!(morning > evening)) continue;
    const double mjd = (op & 0x70) == 0x70 ? evening - 0.1 + (morning - evening + 0.2) * b.unit()
                                           : evening + std::fmod(std::max(clock_s, 0.0), 20000.0) / 20000.0 *
                                                           (morning - evening);
    json body;
    try {
      if ((op & 3) == 0) {
        body = {{"mjd", mjd},
                {"telescope", {{"alt_deg", 20.0 + 66.0 * b.unit()}, {"az_deg", 359.0 * b.unit()}}}};
        const json a = f.service->next(body);
        if (a.contains("visit") && a["visit"].is_object()) {
          last_decision = a["visit"]["decision_id"];
          last_ra = a["visit"]["fieldRA"];
          last_dec = a["visit"]["fieldDec"];
        }
        continue;
      }
      // The last decision's pointing (nudged), or anywhere on the sky.
      const bool near = b.u8() % 4 != 0;
      json v = {{"observationStartMJD", mjd},
                {"fieldRA", near ? std::fmod(last_ra + 2.0 * b.unit(), 360.0) : 359.999 * b.unit()},
                {"fieldDec",
                 near ? std::clamp(last_dec - 1.0 + 2.0 * b.unit(), -90.0, 90.0) : -90.0 + 180.0 * b.unit()},
                {"band", std::string(1, "ugrizyq"[b.u8() % 7])}};
      // Measured columns: mostly plausible values, now and then wild ones.
      for (unsigned k = b.u8() % 4; k > 0; --k) {
        const unsigned sel = b.u8();
        v[kColumns[sel % 16]] = (sel & 0x80) ? -500.0 + 1000.0 * b.unit() : 40.0 * b.unit();
      }
      if (b.u8() % 8 == 0) v["scheduler_note"] = std::string(b.u8() % 4, static_cast<char>(b.u8()));
      // Mostly a fresh id; one in eight repeats a recent one (a retry, or another visit under a used id).
      static long next_id = 0;
      const unsigned pick = b.u8();
      const long id = (pick & 7) == 0 && next_id > 0
                          ? next_id - 1 - static_cast<long>(pick >> 3) % std::min(next_id, 16L)
                          : next_id++;
      body = {{"id", "c" + std::to_string(id)}, {"visit", v}};
      if (op & 4)
        body["decision_id"] = last_decision.empty() ? std::string("0:1:2:r:survey:-1:abcd") : last_decision;
      // Through the text form, as the server gets it.
      const json a = f.service->observed(
          fbsched::ops::parse_body(body.dump(-1, ' ', false, json::error_handler_t::replace)));
      if (a.value("stored", false)) {
        ++f.stored;
        check_readers(f, a["observationId"].get<std::int64_t>());
      }
    } catch (const fbsched::ops::RequestError& e) {
      if (e.status() < 400 || e.status() > 499) std::abort();
    }
  }
  return 0;
}
