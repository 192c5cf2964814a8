#pragma once
// Output directories of runs, sweeps and perf measurements.
#include <string>

namespace hilbench::run_dir {

// out/NAME-YYYYmmdd-HHMMSS (UTC), the default --out of every subcommand.
std::string default_name(const std::string& name);

// True when dir already holds the outputs of an earlier run: any of
// `markers` (file names, nullptr-terminated) exists in it. Outputs are never
// overwritten.
bool holds_run(const std::string& dir, const char* const* markers);

// mkdir -p dir (and dir/sub when sub is given); false with a message.
bool create(const std::string& dir, std::string& error, const char* sub = nullptr);

}  // namespace hilbench::run_dir
