#pragma once
// The controller's protocol binding, portable (no heap, exceptions, RTTI, OS
// or clock): frame handling with the E2E receivers, the bench modes, the
// failsafe, and the replies (MOTORS_A/B, STATUS, DOB, AUTOTUNE). The Linux
// node (controller_under_test/node) and the firmware
// (controller_under_test/firmware) both wrap this one class; they do the
// transport, the timing and the start-up, nothing else.
//
// Use per received frame: on_frame(); when it returns true (a SYNC closed a
// sensor set), step(fresh) computes the command, and encode_reply() fills the
// frames to send, in order. The caller times step() with its own clock.
#include <cstdint>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/e2e.hpp"
#include "hilbench/controller/autotune.hpp"
#include "hilbench/controller/cascade.hpp"
#include "hilbench/controller/failsafe.hpp"

namespace hilbench::binding {

enum class ControllerKind : std::uint8_t { kSmcDobPid = 0, kCascadePid = 1 };
const char* kind_name(ControllerKind k) noexcept;

// Everything the binding needs, in SI; loaded from a gains file on Linux, or
// from the parameter image (params.hpp) on the firmware.
struct BindingConfig {
    ControllerKind kind = ControllerKind::kSmcDobPid;
    controller::SmcDobPidConfig smc;   // used when kind == kSmcDobPid
    controller::CascadePidConfig pid;  // used when kind == kCascadePid
    controller::FailsafeConfig failsafe;
    int stale_periods = 3;  // periods without a complete sensor set before "stale"
    [[nodiscard]] const controller::CommonConfig& common() const {
        return kind == ControllerKind::kSmcDobPid ? smc.common : pid.common;
    }
};

inline constexpr int kCodecStatusCount = 11;  // entries of can::CodecStatus

struct BindingStats {
    std::uint64_t steps = 0;        // commands computed (step() calls)
    std::uint64_t frames_rx = 0;    // protocol frames accepted
    std::uint64_t foreign = 0;      // "not our frame"
    std::uint64_t errors[kCodecStatusCount] = {};  // per CodecStatus code
    std::uint64_t stale_steps = 0;  // steps answered without a complete, fresh sensor set
};

// At most MOTORS_A to MOTORS_D, STATUS, DOB and AUTOTUNE.
struct Reply {
    static constexpr int kMaxFrames = can::kMaxMotorFrames + 3;
    can::Frame frames[kMaxFrames];
    int count = 0;
};

class Binding {
public:
    void configure(const BindingConfig& c);
    [[nodiscard]] const BindingConfig& config() const { return c_; }
    // The airframe's rotor count, from the mixer model in the parameters.
    [[nodiscard]] int motor_count() const { return c_.common().model.mixer.rotor_count; }

    // One received frame. Returns true when it was a SYNC (a sensor set
    // closed: the caller answers it in lockstep). now_ns only feeds the E2E
    // receivers' timeout bookkeeping.
    bool on_frame(const can::Frame& f, std::int64_t now_ns);
    // A complete sensor set for the last SYNC's step: every part carries its
    // counter; the setpoint part is RATE_SETPOINT in rate mode.
    [[nodiscard]] bool set_complete() const;
    // True once any SYNC has been accepted.
    [[nodiscard]] bool has_sync() const { return counters_[0] >= 0; }
    // The last on_frame() was a SYNC with step 0 in a new mode: a run
    // starts, and every bench stream re-synchronises on it.
    [[nodiscard]] bool run_started() const { return run_started_; }

    // Computes the command for the current sensor set (the part to time).
    void step(bool fresh);
    // The answer to the last step(), in sending order. compute_time_us goes
    // into STATUS (0 where it must be reproducible and the caller has no
    // deterministic clock). False only on an internal encoding failure.
    bool encode_reply(std::uint16_t compute_time_us, Reply& out);
    // The boot-up announcement (can::kStepEchoBoot), sent once at start.
    static bool encode_boot(can::Frame& out);

    [[nodiscard]] const BindingStats& stats() const { return stats_; }
    [[nodiscard]] const controller::Command& last_command() const { return cmd_; }
    // The measurement from another source than the ATTITUDE and RATES
    // frames (DroneCanBinding's estimate from RawIMU).
    void set_measurement(const can::Attitude& a, const can::Rates& r) {
        att_ = a;
        rates_ = r;
    }
    [[nodiscard]] can::Mode mode() const { return mode_; }
    // The failsafe's flags of the last step(), with the E2E fault bit.
    [[nodiscard]] std::uint8_t flags() const { return static_cast<std::uint8_t>(flags_ | (e2e_fault_ ? can::kFaultE2E : 0)); }

private:
    enum class Slot : std::uint8_t { kSync, kAttitude, kRates, kSetpoint, kRateSetpoint, kNone };
    static Slot slot_of(can::Msg m);
    controller::Command compute(bool fresh, std::uint8_t& flags);

    BindingConfig c_;
    controller::SmcDobPidController smc_;
    controller::CascadePidController pid_;
    controller::Failsafe<controller::SmcDobPidController> fs_smc_;
    controller::Failsafe<controller::CascadePidController> fs_pid_;
    controller::RelayAutotuner tuner_;
    can::E2EReceiver rx_[5];  // indexed by Slot

    // The latest accepted bench frames and their counters.
    can::BenchSync sync_;
    can::Attitude att_;
    can::Rates rates_;
    can::Setpoint sp_;
    can::RateSetpoint rate_sp_;
    int counters_[5] = {-1, -1, -1, -1, -1};  // indexed by Slot
    bool e2e_fault_ = false;
    bool run_started_ = false;
    can::Mode mode_ = can::Mode::kIdle;
    controller::Command cmd_;
    std::uint8_t flags_ = 0;
    BindingStats stats_;
};

}  // namespace hilbench::binding
