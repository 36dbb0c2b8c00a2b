#include "fbsched/ensemble/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "fbsched/io/model_config.hpp"
#include "fbsched/io/survey_model.hpp"
#include "fbsched/io/survey_output.hpp"
#include "fbsched/io/visit_table_reader.hpp"
#include "fbsched/metrics/metrics.hpp"
#include "fbsched/metrics/metrics_json.hpp"
#include "fbsched/sim/conditions_cache.hpp"
#include "fbsched/sim/simulator.hpp"
#include "fbsched/sim/survey_run.hpp"
#include "fbsched/util/error.hpp"
#include "fbsched/util/files.hpp"
#include "fbsched/util/parallel.hpp"

namespace fbsched::ensemble {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("cannot read {}", path));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not an ensemble file ({})", path, e.what()));
  }
}

// A realisation in progress: its simulator and the database it writes.
struct Live {
  std::size_t strategy = 0;
  std::uint64_t seed = 0;
  std::string db, record;
  std::unique_ptr<sim::SurveyRun> run;  // the simulator and its database (sim/survey_run.hpp)
  long visits = 0;
};

}  // namespace

Runner::Runner(std::vector<Strategy> strategies, RunOptions options, bool primary)
    : strategies_(std::move(strategies)), o_(std::move(options)) {
  if (strategies_.empty()) throw Error("an ensemble needs a configuration");
  if (o_.seeds.empty()) throw Error("an ensemble needs at least one seed");
  if (o_.out_dir.empty()) throw Error("--out is required");
  if (o_.threads < 1) throw Error(fmt::format("--threads {} is below 1", o_.threads));
  for (const auto& s : strategies_)
    configurations_.push_back({s.label, s.config_path, util::fnv1a_hex(s.config.dump())});
  start_mjd_ = o_.start_mjd ? *o_.start_mjd : io::survey_start_from(strategies_[0].config);
  if (!primary) return;  // the first rank checks and writes the directory; the others wait for it
  const std::string manifest_path = (fs::path(o_.out_dir) / "ensemble.json").string();
  std::error_code ec;
  if (fs::exists(o_.out_dir, ec) && !fs::is_directory(o_.out_dir, ec))
    throw Error(fmt::format("--out {} exists and is not a directory", o_.out_dir));
  if (fs::exists(manifest_path, ec)) {
    if (!o_.resume)
      throw Error(fmt::format("{} already holds an ensemble: give --resume to continue it, or another --out",
                              o_.out_dir));
    const nlohmann::json old = read_json(manifest_path), now = manifest();
    for (const char* key : {"configurations", "nights", "start_mjd", "metrics_nside"})
      if (old.value(key, nlohmann::json()) != now[key])
        throw Error(fmt::format("cannot resume the ensemble in {}: its {} was {}, this command's is {}",
                                o_.out_dir, key, old.value(key, nlohmann::json()).dump(), now[key].dump()));
  } else if (fs::exists(o_.out_dir, ec) && !fs::is_empty(o_.out_dir, ec)) {
    throw Error(fmt::format("--out {} is not empty and holds no ensemble (ensemble.json)", o_.out_dir));
  }
  fs::create_directories(fs::path(o_.out_dir) / "realisations", ec);
  fs::create_directories(fs::path(o_.out_dir) / "db", ec);
  if (ec) throw Error(fmt::format("cannot create {}: {}", o_.out_dir, ec.message()));
  util::write_file_atomically(manifest_path, manifest().dump(2) + "\n");
}

nlohmann::json Runner::manifest() const {
  nlohmann::json c = nlohmann::json::array();
  for (const auto& x : configurations_)
    c.push_back({{"label", x.label}, {"config", x.path.empty() ? "(defaults)" : x.path}, {"hash", x.hash}});
  return {{"configurations", c},
          {"nights", o_.nights},
          {"start_mjd", start_mjd_},
          {"metrics_nside", o_.metrics_nside}};
}

std::string Runner::fingerprint() const {
  return util::fnv1a_hex(manifest().dump());
}

std::string Runner::record_path(const Strategy& s, std::uint64_t seed) const {
  return (fs::path(o_.out_dir) / "realisations" / fmt::format("{}_seed{}.json", s.label, seed)).string();
}

std::string Runner::db_path(const Strategy& s, std::uint64_t seed) const {
  return (fs::path(o_.out_dir) / "db" / fmt::format("{}_seed{}.db", s.label, seed)).string();
}

std::vector<Realisation> Runner::run(int rank, int ranks) {
  const auto wall0 = Clock::now();
  auto say = [&](const std::string& line) {
    if (o_.progress) o_.progress(line);
  };
  std::vector<Realisation> records;
  std::vector<std::unique_ptr<io::SurveyModel>> models(strategies_.size());
  std::vector<std::shared_ptr<sim::SkyCache>> caches(strategies_.size());
  std::vector<std::shared_ptr<sim::NightCache>> nights(strategies_.size());
  std::vector<Live> live;
  const int n_seeds = static_cast<int>(o_.seeds.size());
  for (int i = rank; i < size(); i += ranks) {
    const std::size_t k = static_cast<std::size_t>(i / n_seeds);
    const Strategy& s = strategies_[k];
    const std::uint64_t seed = o_.seeds[static_cast<std::size_t>(i % n_seeds)];
    const std::string record = record_path(s, seed);
    if (o_.resume && fs::exists(record)) {
      Realisation r = Realisation::from_json(read_json(record));
      if (r.label != s.label || r.seed != seed)
        throw Error(fmt::format("{} is not the record of {} seed {}", record, s.label, seed));
      if (r.ensemble != fingerprint())
        throw Error(
            fmt::format("{} is the record of another ensemble (another configuration, length, start or "
                        "metrics grid): remove it or give another --out",
                        record));
      say(fmt::format("{} seed {}: finished before, kept", s.label, seed));
      records.push_back(std::move(r));
      continue;
    }
    if (!models[k]) {
      models[k] = io::SurveyModel::build(s.config);
      if (o_.start_mjd) models[k]->start_mjd = *o_.start_mjd;
      caches[k] = std::make_shared<sim::SkyCache>();
      nights[k] = std::make_shared<sim::NightCache>();
    }
    Live l;
    l.strategy = k;
    l.seed = seed;
    l.db = db_path(s, seed);
    l.record = record;
    io::SurveyOutputOptions oo;
    oo.nights = o_.nights;
    oo.resume = o_.resume;  // a database left by a killed run continues from its last night
    sim::RunOptions ro;
    ro.nights = o_.nights;
    ro.seed = seed;
    l.run = std::make_unique<sim::SurveyRun>(*models[k], io::sim_params_from(s.config), ro,
                                             io::database_store(l.db, s.config, *models[k], seed, oo));
    l.run->simulator().use_sky_cache(caches[k]);
    l.run->simulator().use_night_cache(nights[k]);
    if (o_.resume && l.run->first_night() > 0)
      say(fmt::format("{} seed {}: resumed at night {}", s.label, seed, l.run->first_night()));
    live.push_back(std::move(l));
  }

  // Night by night on the threads, each realisation as far as kSlackNights ahead of the slowest: a thread
  // that finishes a night takes the live realisation furthest behind that may go on, so that the threads do
  // not wait at the end of each night for its slowest realisation (with a barrier a night, 4 realisations
  // of 60 nights kept 2 cores 159 percent busy). The sky snapshots before the slowest realisation's night
  // are dropped as it advances, so the caches hold a night or two.
  constexpr int kSlackNights = 1;
  int first = o_.nights;
  for (const Live& l : live) first = std::min(first, l.run->first_night());
  const int every = std::max(1, (o_.nights - first) / 20);
  {
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<char> busy(live.size(), 0);
    std::vector<double> done_until(live.size(), -INFINITY);  // the end of each one's last night (MJD)
    std::exception_ptr error;
    int slowest = first;  // the night the slowest live realisation is on
    auto slowest_night = [&] {
      int n = o_.nights;
      for (const Live& l : live) n = std::min(n, l.run->next_night());
      return n;
    };
    auto worker = [&] {
      std::unique_lock<std::mutex> lock(mutex);
      for (;;) {
        std::size_t pick = live.size();
        bool any_left = false;
        for (std::size_t j = 0; j < live.size(); ++j) {
          if (live[j].run->done()) continue;
          any_left = true;
          if (busy[j] || live[j].run->next_night() > slowest + kSlackNights) continue;
          if (pick == live.size() || live[j].run->next_night() < live[pick].run->next_night()) pick = j;
        }
        if (!any_left || error) return;
        if (pick == live.size()) {
          changed.wait(lock);
          continue;
        }
        busy[pick] = 1;
        Live& l = live[pick];
        lock.unlock();
        double until = -INFINITY;
        try {
          const sim::NightResult& r = l.run->step();
          l.visits += static_cast<long>(r.visits.size());
          until = r.row.end_mjd;
        } catch (...) {
          lock.lock();
          if (!error) error = std::current_exception();
          busy[pick] = 0;
          changed.notify_all();
          return;
        }
        lock.lock();
        busy[pick] = 0;
        done_until[pick] = until;
        const int now = slowest_night();
        if (now != slowest) {
          slowest = now;
          double keep_from = INFINITY;
          for (std::size_t j = 0; j < live.size(); ++j)
            if (!live[j].run->done()) keep_from = std::min(keep_from, done_until[j]);
          for (auto& c : caches)
            if (c) c->erase_before(keep_from);
          const int finished = slowest - first, total = o_.nights - first;
          if (finished > 0 && (finished % every == 0 || slowest == o_.nights)) {
            const double el = std::chrono::duration<double>(Clock::now() - wall0).count();
            long visits = 0;
            for (const Live& v : live) visits += v.visits;
            say(fmt::format(
                "night {}/{}: {} realisations running, {:.0f} visits each, {:.0f} s elapsed, ETA {:.0f} s",
                slowest, o_.nights, live.size(),
                live.empty() ? 0.0 : static_cast<double>(visits) / live.size(), el,
                el / finished * (total - finished) * 1.05));
          }
        }
        changed.notify_all();
      }
    };
    std::vector<std::thread> pool;
    const int threads = std::clamp(o_.threads, 1, std::max(1, static_cast<int>(live.size())));
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    for (auto& c : caches)
      if (c) {
        sky_computed_ += c->computed();
        sky_held_max_ = std::max(sky_held_max_, c->peak_size());
        c->erase_before(INFINITY);
      }
  }
  for (Live& l : live) {
    l.run->finish();
    l.run.reset();  // closes the database and releases its lock
  }

  // Each realisation's metrics, as `fbsched metrics` computes them, on the threads.
  std::vector<Realisation> fresh(live.size());
  util::parallel_map(static_cast<int>(live.size()), o_.threads, [&](int j) {
    const Live& l = live[static_cast<std::size_t>(j)];
    const Strategy& s = strategies_[l.strategy];
    const metrics::MetricsParams p = io::metrics_params_from(s.config, o_.metrics_nside);
    const metrics::SurveyMetrics m =
        metrics::compute_metrics(io::read_visit_table(l.db, {false, p.band_names}), p);
    Realisation& r = fresh[static_cast<std::size_t>(j)];
    r.label = s.label;
    r.seed = l.seed;
    r.ensemble = fingerprint();
    r.figures = flatten_figures(metrics::to_json(m));
    r.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
    util::write_file_atomically(l.record, r.to_json().dump(1) + "\n");
    if (!o_.keep_db) {
      std::error_code ec;
      for (const char* ext : {"", "-wal", "-shm"}) fs::remove(l.db + ext, ec);
    }
    return 0.0;
  });
  for (Realisation& r : fresh) {
    auto f = [&](const char* name) {
      auto it = r.figures.find(name);
      return it == r.figures.end() ? std::nan("") : it->second;
    };
    say(fmt::format(
        "{} seed {}: {:.0f} visits, open-shutter fraction {:.3f}, WFD pairs {:.3f}, WFD r depth {:.2f}",
        r.label, r.seed, f("visits"), f("open_shutter_fraction"), f("regions.WFD.pair_fraction_median"),
        f("regions.WFD.r.coadd_median")));
    records.push_back(std::move(r));
  }
  return records;
}

}  // namespace fbsched::ensemble
