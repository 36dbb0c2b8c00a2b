// `fbsched explain RUN.db --visit ID [--json]`: why a visit was chosen (issue 5).
#include <fmt/format.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "fbsched/io/explain.hpp"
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
  const nlohmann::json j = io::explain_visit(db, a.visit);
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return;
  }
  const nlohmann::json& ch = j["chosen"];
  fmt::print("visit {} ({}): cell {} band {}  cost {:.4f}\n", a.visit, j["kind"].get<std::string>(),
             ch["cell"].get<int>(), ch["band"].get<std::string>(), ch["cost"].get<double>());
  // An interruption is chosen by its own rule, not the policy's argmin (paper section 4.2): say so, and show
  // the policy's cost of the same pair only for reference.
  const std::string kind = j["kind"].get<std::string>();
  if (kind == "deep_drilling")
    fmt::print(
        "  a deep drilling sequence (an interruption: its field was due and well placed, the sequence's "
        "next band); the policy's cost below is for reference\n");
  else if (kind == "twilight_near_sun")
    fmt::print(
        "  the twilight near-Sun survey (an interruption in bright twilight: the oldest of tonight's "
        "fields due again, else the nearest new one); the policy's cost below is for reference\n");
  const nlohmann::json &phi = ch["phi"], &bfs = j["basis_functions"], &theta = j["theta"],
                       &features = ch["features"], &candidates = j["candidates"];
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
