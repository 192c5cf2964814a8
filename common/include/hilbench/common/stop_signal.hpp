#pragma once
// SIGINT and SIGTERM ask a run, sweep or perf measurement to stop cleanly:
// the handler only sets a flag, which the loops poll once per period.
#include <atomic>

namespace hilbench::stop_signal {

// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& install();

}  // namespace hilbench::stop_signal
