#pragma once
// summary.json's "link" block: what carried the run. The interface as the
// kernel describes it at the start and at the end (kind, driver, bit rate,
// controller state, error counters: a run on a real adapter says which
// driver it used and whether the bus went error-passive or bus-off), the
// bench socket's waits for a full driver TX queue, and, for --controller
// firmware, the emulated board and its compute time per update.
#include "run/controller_host.hpp"
#include "hilbench/bench/run_options.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

// Virtual time per emulated instruction under QEMU's -icount shift=s.
constexpr double emulated_ns_per_instruction(int icount_shift) { return static_cast<double>(1 << icount_shift); }

LinkSummary link_start(ControllerHost& host, const RunOptions& o);
// Adds to rec.link the end snapshot, the TX-queue waits and the emulated
// compute time.
void link_finish(ControllerHost& host, const RunOptions& o, RunRecord& rec);

}  // namespace hilbench::bench
