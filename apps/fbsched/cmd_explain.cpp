// `fbsched explain RUN.db --visit ID [--json]`: why a visit was chosen (issue 5).
#include <fmt/format.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "fbsched/io/opsim_db.hpp"
#include "fbsched/util/error.hpp"

namespace fbsched::app {
namespace {

struct ExplainArgs {
  std::string db;
  std::int64_t visit = -1;
  bool json = false;
};

void run_explain(const ExplainArgs& a) {
  const io::OpsimDb db = io::OpsimDb::open(a.db, false);
  const auto e = db.explanation(a.visit);
  if (!e) throw Error(fmt::format("{}: no visit {}", a.db, a.visit));
  auto parse = [&](const std::string& s, const char* what) {
    try {
      return nlohmann::json::parse(s.empty() ? "[]" : s);
    } catch (const std::exception&) {
      throw Error(fmt::format("{}: corrupt {} for visit {}", a.db, what, a.visit));
    }
  };
  std::string band = "?";
  int night = 0;
  for (const auto& v : db.visits())
    if (v.id == a.visit) {
      band = std::string(1, v.band);
      night = v.night;
    }
  // The policy in force on the visit's night (a run continued with --adjust has several).
  std::string theta_text = db.info("theta").value_or("[]"),
              bf_text = db.info("basis_functions").value_or("[]"),
              names_text = db.info("constraints").value_or("[]");
  for (const auto& [k, v] : db.read_info()) {
    const std::string prefix = "policy.from_night.";
    if (k.rfind(prefix, 0) != 0) continue;
    const int from = std::atoi(k.c_str() + prefix.size());
    if (from > night) continue;
    const std::string what = k.substr(k.rfind('.') + 1);
    if (what == "theta") theta_text = v;
    if (what == "basis_functions") bf_text = v;
    if (what == "constraints") names_text = v;
  }
  const nlohmann::json theta = parse(theta_text, "theta");
  const nlohmann::json bfs = parse(bf_text, "basis functions");
  const nlohmann::json names = parse(names_text, "constraint names");
  const nlohmann::json excluded = parse(e->excluded, "exclusions");
  const nlohmann::json phi = parse(e->phi, "phi");
  const nlohmann::json features = parse(e->features, "features");
  const nlohmann::json candidates = parse(e->candidates, "candidates");
  nlohmann::json j;
  j["visit"] = a.visit;
  j["kind"] = e->kind;
  j["theta"] = theta;
  j["basis_functions"] = bfs;
  j["chosen"] = {{"cell", e->cell}, {"band", band}, {"phi", phi}, {"cost", e->cost}, {"features", features}};
  j["candidates"] = candidates;
  j["excluded"] = nlohmann::json::object();
  for (std::size_t k = 0; k < excluded.size() && k < names.size(); ++k)
    j["excluded"][names[k].get<std::string>()] = excluded[k];
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return;
  }
  fmt::print("visit {} ({}): cell {} band {}  cost {:.4f}\n", a.visit, e->kind, e->cell, band, e->cost);
  for (std::size_t k = 0; k < phi.size(); ++k)
    fmt::print("  {:<10} theta {:>7.3f}  phi {:>8.4f}\n", k < bfs.size() ? bfs[k].get<std::string>() : "?",
               k < theta.size() ? theta[k].get<double>() : NAN,
               phi[k].is_number() ? phi[k].get<double>() : NAN);
  fmt::print("  features f1..f7: {}\n", features.dump());
  if (!candidates.empty()) {
    fmt::print("next best:\n");
    for (const auto& c : candidates)
      fmt::print("  cell {:>6} {}  cost {:.4f}  phi {}\n", c["cell"].get<int>(), c["band"].get<std::string>(),
                 c["cost"].get<double>(), c["phi"].dump());
  }
  fmt::print("excluded pairs by constraint:\n");
  for (auto it = j["excluded"].begin(); it != j["excluded"].end(); ++it)
    fmt::print("  {:<20} {}\n", it.key(), it.value().get<int>());
}

}  // namespace

void add_explain_command(CLI::App& app, const GlobalOptions&) {
  auto args = std::make_shared<ExplainArgs>();
  CLI::App* cmd = app.add_subcommand("explain", "Why a visit of a simulated survey was chosen");
  cmd->add_option("db", args->db, "Survey database")->required();
  cmd->add_option("--visit", args->visit, "observationId")->required();
  cmd->add_flag("--json", args->json, "JSON output");
  cmd->callback([args] { run_explain(*args); });
}

}  // namespace fbsched::app
