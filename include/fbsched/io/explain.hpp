#pragma once
// A visit's explanation as `fbsched explain --json` prints it (issue 5) and the service's
// GET /v1/explain/{visit} returns it (issue 15): kind, theta and basis functions in force on its night, the
// chosen pair's Phi, cost and features, the next best candidates, and the pairs each constraint excluded.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "fbsched/io/opsim_db.hpp"

namespace fbsched::io {

// Throws Error naming the database when the visit does not exist or its explanation is corrupt.
nlohmann::json explain_visit(const OpsimDb& db, std::int64_t visit);

}  // namespace fbsched::io
