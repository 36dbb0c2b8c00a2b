#pragma once
// The whole configuration, checked at once (issue 13): every model, the simulator, the scheduler's basis
// functions and constraints, the metrics and the training set-up are built from it, so `fbsched config`
// rejects exactly what any command would reject, and a run never fails later on a value it read at start.
// A layer above every module it checks (DESIGN.md, Layers), so that a command needing none of training
// (`fbsched slew`) depends on the trainer only through this check.
#include "fbsched/io/config.hpp"

namespace fbsched::setup {

// Throws Error with the one-line message of the first problem.
void validate_config(const io::Config& config);

// Loads the defaults, or path over them, and validates the result.
io::Config load_validated_config(const std::string& path);

// The configuration to judge a survey database by (issue 27): path when given; else the configuration the
// database's run recorded (info row config_yaml, written by fbsched since issue 27), so that a ZTF survey is
// judged as ZTF's without --config; else the defaults (a database of another scheduler).
io::Config load_config_for_database(const std::string& path, const std::string& db_path);

}  // namespace fbsched::setup
