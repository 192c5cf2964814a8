#pragma once
// Rebuilding a restarted controller's state, so that pure lockstep stays
// pure when the controller is killed and started again mid-run.
//
// A fresh controller announces its boot (can::kStepEchoBoot). It has lost
// what its predecessor learnt from the run: the observer's and integrators'
// state, the E2E counters, the autotuner's progress. The controller is a
// deterministic function of the frames it received, and bus.log holds those
// frames (it logs the wire, below the fault injector, so corrupted,
// duplicated and delayed frames are logged as the controller saw them). So
// the bench sends every bench frame of the log again, in the logged order,
// and between them waits for each answer the log holds, as its predecessor
// gave it. The new controller then holds the same state, and the pending
// step is answered as it would have been.
//
// The replay goes to the raw transport: it is not logged again and it passes
// no fault injector (the log already holds the faults' effect). Each answer
// is compared with the logged one at the same position; one that differs
// means the controller is not deterministic, and the run says so.
#include <chrono>
#include <cstdint>
#include <string>

#include "hilbench/can_protocol/transport.hpp"

namespace hilbench::bench {

struct ReplayResult {
    std::uint64_t frames_sent = 0;       // bench frames sent again
    std::uint64_t answers_matched = 0;   // answers identical to the logged ones
    std::uint64_t answers_differed = 0;  // answers at a logged answer's place, but not equal to it
    bool silent = false;    // an awaited answer did not come within the timeout
    bool rebooted = false;  // the controller announced another boot during the replay: start again
    std::string error;      // the log could not be read, or the transport failed
};

// Replays the first `lines` lines of `log_path` (candump -L, as the run
// writes it) to `raw`: the writer's committed lines (CandumpWriter::lines()
// after a flush). A mapped log's file runs on past them, sized ahead and
// zero-filled (mapped_log.hpp), until it is closed. Waits at most
// `answer_timeout` of wall time for each logged answer.
ReplayResult replay_history(const std::string& log_path, std::uint64_t lines, can::Transport& raw,
                            std::chrono::microseconds answer_timeout);

}  // namespace hilbench::bench
