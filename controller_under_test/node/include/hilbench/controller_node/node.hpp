#pragma once
// The controller node: binds the portable core to the bench protocol over
// any Transport (SocketCAN on vcan0/can0, or the in-process virtual bus).
// It does the I/O, the timing and the input sanitising; the core does none.
//
// Lockstep mode: answers each complete sensor set (ATTITUDE, RATES,
// SETPOINT, then SYNC, all with counter = step mod 16) with MOTORS_A,
// MOTORS_B, STATUS and, for the SMC-DOB controller, DOB.
// Free-running mode: its own CLOCK_MONOTONIC absolute-deadline timer at dt,
// using the latest valid frames; a sensor set older than stale_periods is
// stale and triggers the failsafe.
#include <atomic>
#include <chrono>
#include <cstdint>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/e2e.hpp"
#include "hilbench/can_protocol/transport.hpp"
#include "hilbench/controller/autotune.hpp"
#include "hilbench/controller_node/gains.hpp"

namespace hilbench::node {

struct NodeStats {
    std::uint64_t steps = 0;          // replies sent
    std::uint64_t frames_rx = 0;      // protocol frames accepted
    std::uint64_t frames_tx = 0;
    std::uint64_t foreign = 0;        // "not our frame"
    std::uint64_t errors[11] = {};    // per CodecStatus code
    std::uint64_t stale_steps = 0;    // steps answered without a complete, fresh sensor set
    std::uint64_t send_failures = 0;
};

class ControllerNode {
public:
    explicit ControllerNode(const GainsFile& gains);

    // Runs until `stop` is set, `max_steps` replies were sent (< 0: no
    // limit) or the transport fails. Returns 0 on a clean stop, 3 on a
    // transport failure.
    int run_lockstep(can::Transport& bus, const std::atomic<bool>& stop, long max_steps = -1);
    int run_free(can::Transport& bus, const std::atomic<bool>& stop, long max_steps = -1);

    [[nodiscard]] const NodeStats& stats() const { return stats_; }
    [[nodiscard]] const char* last_error() const { return error_; }

    // Handles one received frame. Returns true when it completed a SYNC.
    bool on_frame(const can::Frame& f, std::int64_t now_ns);
    // Computes and sends the answer for the current sensor set.
    bool answer(can::Transport& bus, bool fresh);
    // The boot-up announcement (can::kStepEchoBoot), sent once when a run
    // loop starts: a lockstep bench that sees it mid-run replays the run's
    // history to this fresh node instead of taking its stateless answer.
    bool announce_boot(can::Transport& bus);
    // Lockstep runs must be reproducible to the byte, so the measured compute
    // time is reported only in free-running mode (0 in lockstep).
    void report_compute_time(bool on) { report_compute_time_ = on; }

private:
    controller::Command compute(bool fresh, std::uint8_t& flags);
    // A complete sensor set for the SYNC's step: every part carries its
    // counter; the setpoint part is RATE_SETPOINT in rate mode.
    [[nodiscard]] bool set_complete() const;

    GainsFile g_;
    controller::SmcDobPidController smc_;
    controller::CascadePidController pid_;
    controller::Failsafe<controller::SmcDobPidController> fs_smc_;
    controller::Failsafe<controller::CascadePidController> fs_pid_;
    controller::RelayAutotuner tuner_;
    // The bench streams the node receives, each with its own E2E receiver.
    enum class Slot : std::uint8_t { kSync, kAttitude, kRates, kSetpoint, kRateSetpoint, kNone };
    static Slot slot_of(can::Msg m);
    can::E2EReceiver rx_[5];  // indexed by Slot

    // The latest accepted bench frames and their counters.
    can::BenchSync sync_;
    can::Attitude att_;
    can::Rates rates_;
    can::Setpoint sp_;
    can::RateSetpoint rate_sp_;
    int counters_[5] = {-1, -1, -1, -1, -1};  // indexed by Slot
    std::int64_t last_sync_ns_ = 0;
    bool e2e_fault_ = false;
    can::Mode mode_ = can::Mode::kIdle;
    NodeStats stats_;
    const char* error_ = "";
    bool report_compute_time_ = false;
};

}  // namespace hilbench::node
