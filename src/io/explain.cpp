#include "fbsched/io/explain.hpp"

#include <fmt/format.h>

#include <cstdlib>

#include "fbsched/util/error.hpp"

namespace fbsched::io {

nlohmann::json explain_visit(const OpsimDb& db, std::int64_t visit) {
  const auto e = db.explanation(visit);
  if (!e) throw Error(fmt::format("{}: no visit {}", db.path(), visit));
  auto parse = [&](const std::string& s, const char* what) {
    try {
      return nlohmann::json::parse(s.empty() ? "[]" : s);
    } catch (const std::exception&) {
      throw Error(fmt::format("{}: corrupt {} for visit {}", db.path(), what, visit));
    }
  };
  std::string band = "?";
  int night = 0;
  for (const auto& v : db.visits())
    if (v.id == visit) {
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
  j["visit"] = visit;
  j["kind"] = e->kind;
  j["theta"] = theta;
  j["basis_functions"] = bfs;
  j["chosen"] = {{"cell", e->cell}, {"band", band}, {"phi", phi}, {"cost", e->cost}, {"features", features}};
  j["candidates"] = candidates;
  j["excluded"] = nlohmann::json::object();
  for (std::size_t k = 0; k < excluded.size() && k < names.size(); ++k)
    j["excluded"][names[k].get<std::string>()] = excluded[k];
  return j;
}

}  // namespace fbsched::io
