#pragma once
// The whole configuration, checked at once (issue 13): every model, the simulator, the scheduler's basis
// functions and constraints, the metrics and the training set-up are built from it, so `fbsched config`
// rejects exactly what any command would reject, and a run never fails later on a value it read at start.
#include "fbsched/io/config.hpp"

namespace fbsched::train {

// Throws Error with the one-line message of the first problem.
void validate_config(const io::Config& config);

// Loads the defaults, or path over them, and validates the result.
io::Config load_validated_config(const std::string& path);

}  // namespace fbsched::train
