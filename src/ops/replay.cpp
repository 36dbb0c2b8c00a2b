#include "fbsched/ops/replay.hpp"

#include <fmt/format.h>
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>

#include "fbsched/io/opsim_columns.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::ops {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

json visit_json(const io::VisitRow& v) {
  json j;
  io::for_each_column([&](const char* name, auto get) { j[name] = get(v); });
  return j;
}

scheduler::DecisionKind kind_from(const std::string& s) {
  if (s == "survey") return scheduler::DecisionKind::survey;
  if (s == "pair") return scheduler::DecisionKind::pair;
  if (s == "deep_drilling") return scheduler::DecisionKind::deep_drilling;
  throw Error(fmt::format("the service answered an unknown decision kind '{}'", s));
}

class Caller {
 public:
  Caller(const ReplayOptions& o, ReplayStats& st) : o_(o), st_(st), client_(o.url) {
    if (!client_.is_valid()) throw Error(fmt::format("--url {}: not an http URL", o.url));
    client_.set_connection_timeout(2, 0);
    client_.set_read_timeout(30, 0);
    client_.set_keep_alive(true);
    client_.set_tcp_nodelay(true);
    if (!o.token.empty()) client_.set_bearer_token_auth(o.token.c_str());
  }

  // POSTs body to path until it gets an answer that is not a failure of the transport or the server.
  json post(const std::string& path, const json& body) {
    const std::string text = body.dump();
    const auto t0 = Clock::now();
    for (int attempt = 0;; ++attempt) {
      ++st_.requests;
      const httplib::Result r = client_.Post(path.c_str(), text, "application/json");
      if (r && r->status < 500) {
        json answer;
        try {
          answer = json::parse(r->body);
        } catch (const json::parse_error&) {
          throw Error(
              fmt::format("{}{}: the service answered HTTP {} with no JSON", o_.url, path, r->status));
        }
        if (r->status >= 400)
          throw Error(fmt::format("{}{}: HTTP {}: {}", o_.url, path, r->status,
                                  answer.value("error", std::string("(no message)"))));
        return answer;
      }
      const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
      if (waited > o_.retry_for_s)
        throw Error(fmt::format("{}{}: no answer for {:.0f} s ({})", o_.url, path, waited,
                                r ? fmt::format("HTTP {}", r->status) : httplib::to_string(r.error())));
      ++st_.retries;
      std::this_thread::sleep_for(std::chrono::milliseconds(std::min(50 * (attempt + 1), 500)));
    }
  }

 private:
  const ReplayOptions& o_;
  ReplayStats& st_;
  httplib::Client client_;
};

}  // namespace

ReplayStats replay(const io::Config& config, const ReplayOptions& o,
                   const std::function<void(int, long)>& progress) {
  ReplayStats st;
  const auto t0 = Clock::now();
  auto model = io::SurveyModel::build(config);
  if (std::isfinite(o.start_mjd)) model->start_mjd = o.start_mjd;
  sim::SimParams sp = sim::sim_params_from(config);
  sp.explanations = false;
  sim::Simulator sim(*model, o.seed, sp);
  Caller call(o, st);
  for (int night = 0; night < o.nights; ++night) {
    if (sim.begin_night(night)) {
      while (sim.advance()) {
        const observatory::TelescopeState& t = sim.telescope();
        std::string loaded;
        for (int b = 0; b < sky::kNumBands; ++b)
          if (t.loaded & (1u << b)) loaded += sky::kBandNames[b];
        json tel = {{"alt_rad", t.alt_rad},
                    {"az_rad", t.az_rad},
                    {"cum_az_rad", t.cumaz_rad},
                    {"rot_tel_rad", t.rot_tel_rad},
                    {"loaded", loaded}};
        tel["band"] = t.band >= 0 ? json(std::string(1, sky::kBandNames[t.band])) : json(nullptr);
        const json answer = call.post("/v1/next", {{"mjd", sim.now_mjd()}, {"telescope", tel}});
        scheduler::Decision d;
        const json& v = answer.at("visit");
        if (!v.is_null()) {
          d.kind = kind_from(v.at("kind").get<std::string>());
          d.cell = v.at("cell").get<int>();
          d.band = sky::band_index(sky::band_from_name(v.at("band").get<std::string>()));
          d.ra_rad = v.at("ra_rad").get<double>();
          d.dec_rad = v.at("dec_rad").get<double>();
          d.dd_field = v.at("dd_field").get<int>();
          d.note = v.at("scheduler_note").get<std::string>();
        }
        if (!sim.execute(d)) continue;
        const io::VisitRow& row = sim.night_so_far().visits.back();
        json report = {{"id", fmt::format("replay-{}-{}", o.seed, row.id)}, {"visit", visit_json(row)}};
        if (v.contains("decision_id")) report["decision_id"] = v["decision_id"];
        const json stored = call.post("/v1/observed", report);
        ++st.visits;
        if (!stored.value("stored", true)) ++st.duplicates;
      }
    }
    sim.end_night();
    if (progress) progress(night, st.visits);
  }
  st.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return st;
}

}  // namespace fbsched::ops
