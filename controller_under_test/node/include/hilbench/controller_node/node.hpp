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

#include "hilbench/can_protocol/transport.hpp"
#include "hilbench/controller_binding/binding.hpp"
#include "hilbench/controller_binding/dronecan_binding.hpp"
#include "hilbench/controller_node/gains.hpp"

namespace hilbench::node {

struct NodeStats {
    std::uint64_t steps = 0;          // replies sent
    std::uint64_t frames_rx = 0;      // protocol frames accepted
    std::uint64_t frames_tx = 0;
    std::uint64_t foreign = 0;        // "not our frame"
    std::uint64_t errors[binding::kCodecStatusCount] = {};  // per CodecStatus code
    std::uint64_t stale_steps = 0;    // steps answered without a complete, fresh sensor set
    std::uint64_t send_failures = 0;
    std::uint64_t fd_containers_rx = 0;  // CAN FD containers received (protocol: fd)
    std::uint64_t container_errors[binding::kCodecStatusCount] = {};  // containers refused, per CodecStatus code
    std::uint64_t imu_transfers = 0;  // protocol dronecan: RawIMU transfers accepted
    std::uint64_t imu_refused = 0;    // protocol dronecan: RawIMU frames or payloads refused
    std::uint64_t node_info_requests = 0, node_info_responses = 0;  // protocol dronecan: GetNodeInfo
};

// The Linux side of the binding: transport, clock and run loops. Everything
// that decides what goes on the bus is in binding::Binding, which the
// firmware uses unchanged.
class ControllerNode {
public:
    explicit ControllerNode(const GainsFile& gains);
    // Speak DroneCAN instead (dronecan_binding.hpp): each RawIMU transfer is
    // answered with RawCommand, in both run loops (a flight controller runs
    // its rate loop on each IMU sample: there is no free-running timer).
    void use_dronecan(const binding::DroneCanNodeConfig& d);
    [[nodiscard]] bool dronecan() const { return dronecan_; }
    [[nodiscard]] const binding::DroneCanBinding& dronecan_binding() const { return dc_; }

    // Runs until `stop` is set, `max_steps` replies were sent (< 0: no
    // limit) or the transport fails. Returns 0 on a clean stop, 3 on a
    // transport failure.
    int run_lockstep(can::Transport& bus, const std::atomic<bool>& stop, long max_steps = -1);
    int run_free(can::Transport& bus, const std::atomic<bool>& stop, long max_steps = -1);

    [[nodiscard]] NodeStats stats() const;
    [[nodiscard]] const char* last_error() const { return error_; }

    // Handles one received frame. Returns true when it completed a SYNC.
    bool on_frame(const can::Frame& f, std::int64_t now_ns);
    // One frame in lockstep: handled, and a SYNC answered on `bus`. False
    // only when the answer could not be encoded or sent (last_error()).
    bool step_lockstep(const can::Frame& f, std::int64_t now_ns, can::Transport& bus);
    // Computes and sends the answer for the current sensor set.
    bool answer(can::Transport& bus, bool fresh);
    // The boot-up announcement (can::kStepEchoBoot), sent once when a run
    // loop starts: a lockstep bench that sees it mid-run replays the run's
    // history to this fresh node instead of taking its stateless answer.
    bool announce_boot(can::Transport& bus);
    // Lockstep runs must be reproducible to the byte, so the measured compute
    // time is reported only in free-running mode (0 in lockstep).
    void report_compute_time(bool on) { report_compute_time_ = on; }
    // Fault injection for the node program (--raise-after): right after its
    // Nth reply, run_lockstep and run_free raise `signo` on this process
    // (SIGSTOP: it stops until continued; SIGKILL: it dies), so a test
    // stops or kills the controller at a step that does not depend on the
    // machine's speed. 0: never (the default, and the in-process node's).
    void raise_after(std::uint64_t replies, int signo) {
        raise_after_ = replies;
        raise_signal_ = signo;
    }

private:
    bool send_all(can::Transport& bus, const can::Frame* f, int n);
    bool answer_dronecan(can::Transport& bus);
    void maybe_raise();
    bool on_pdu(const can::Frame& f, std::int64_t now_ns);

    GainsFile g_;
    binding::Binding b_;
    binding::DroneCanBinding dc_;
    bool dronecan_ = false;
    std::int64_t last_sync_ns_ = 0;
    std::uint64_t replies_ = 0;
    std::uint64_t frames_tx_ = 0;
    std::uint64_t send_failures_ = 0;
    const char* error_ = "";
    bool report_compute_time_ = false;
    std::uint64_t raise_after_ = 0;
    int raise_signal_ = 0;
    // protocol: fd. The node answers in the form it is asked: once a CAN FD
    // container has arrived, each reply goes out as one container too.
    bool fd_ = false;
    std::uint64_t fd_rx_ = 0;
    std::uint64_t container_errors_[binding::kCodecStatusCount] = {};
};

}  // namespace hilbench::node
