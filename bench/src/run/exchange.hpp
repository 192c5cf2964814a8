#pragma once
// One step's wait for the controller's answer (MOTORS_A, MOTORS_B, STATUS,
// and DOB / AUTOTUNE when the controller sends them), under one of three
// policies:
//   lockstep (wait, the default)  the plant never advances without this
//             step's answer: wait until every expected frame is in or known
//             lost (the bench's own fault injector destroyed it, so it
//             cannot come). Wall time only decides when to give up:
//             after silence_timeout_s the run ends as "controller silent".
//   lockstep (hold)  on_missing_answer: hold, for modelling a lossy
//             free-running link: wait at most answer_timeout_s of wall time,
//             then hold the last commands and advance.
//   realtime  read until the period's CLOCK_MONOTONIC deadline, whatever
//             arrives, and apply the latest motor commands even when they
//             answer an earlier step (zero-order hold).
// Frames are decoded once, into can::Message, and read by field name.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "hilbench/can_protocol/codec.hpp"
#include "hilbench/can_protocol/transport.hpp"
#include "hilbench/common/clock.hpp"
#include "run/faults.hpp"
#include "hilbench/plant_model/multirotor.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

using SteadyClock = std::chrono::steady_clock;

// A frame's receive time: the kernel's timestamp, or now (a transport
// without timestamps). Read only for motor frames, which the latency needs.
inline std::int64_t rx_time_ns(const can::RxMeta& m) { return m.timestamp_ns > 0 ? m.timestamp_ns : clock::realtime_ns(); }

class ExchangePolicy {
public:
    virtual ~ExchangePolicy() = default;
    // When to stop waiting for this step's answer.
    [[nodiscard]] virtual SteadyClock::time_point deadline(SteadyClock::time_point period_end) const = 0;
    // Whether the wait ends as soon as every expected frame is in.
    [[nodiscard]] virtual bool ends_when_answered() const = 0;
    // Whether late motor frames (answers to an earlier step) are applied.
    [[nodiscard]] virtual bool applies_late_commands() const = 0;
    // Whether frames the fault injector destroyed count as accounted for
    // (the step does not wait for them), and reaching the deadline means the
    // controller went silent.
    [[nodiscard]] virtual bool pure_lockstep() const { return false; }
};

class LockstepWaitPolicy final : public ExchangePolicy {
public:
    explicit LockstepWaitPolicy(double silence_timeout_s)
        : timeout_(std::chrono::microseconds(static_cast<long>(silence_timeout_s * 1e6))) {}
    [[nodiscard]] SteadyClock::time_point deadline(SteadyClock::time_point) const override {
        return SteadyClock::now() + timeout_;
    }
    [[nodiscard]] bool ends_when_answered() const override { return true; }
    [[nodiscard]] bool applies_late_commands() const override { return false; }
    [[nodiscard]] bool pure_lockstep() const override { return true; }

private:
    std::chrono::microseconds timeout_;
};

class LockstepPolicy final : public ExchangePolicy {
public:
    explicit LockstepPolicy(double answer_timeout_s)
        : timeout_(std::chrono::microseconds(static_cast<long>(answer_timeout_s * 1e6))) {}
    [[nodiscard]] SteadyClock::time_point deadline(SteadyClock::time_point) const override {
        return SteadyClock::now() + timeout_;
    }
    [[nodiscard]] bool ends_when_answered() const override { return true; }
    [[nodiscard]] bool applies_late_commands() const override { return false; }

private:
    std::chrono::microseconds timeout_;
};

class RealtimePolicy final : public ExchangePolicy {
public:
    [[nodiscard]] SteadyClock::time_point deadline(SteadyClock::time_point period_end) const override { return period_end; }
    [[nodiscard]] bool ends_when_answered() const override { return false; }
    [[nodiscard]] bool applies_late_commands() const override { return true; }
};

// What one read of a collection came to.
enum class ReadResult {
    kFrame,    // a frame from the controller's side, to take
    kAgain,    // read again: an error frame (counted), a waiting frame a fault took, pure lockstep's slice
    kDone,     // the period's or the answer's time is up (hold, realtime)
    kExpired,  // the deadline passed and the policy reads nothing late: pure lockstep gives up
    kFailed,   // the transport failed (error set)
};

// The reads of one collection, paced by its policy. Shared by the bench
// protocol's answer collector and the DroneCAN vehicle's.
class ReadPacer {
public:
    // Pure lockstep reads in short slices so that a frame the injector holds
    // back (reorder) is released, and losses are seen, without waiting for
    // the give-up deadline.
    ReadPacer(const ExchangePolicy& p, SteadyClock::time_point deadline)
        : p_(p), deadline_(deadline), slice_(p.pure_lockstep() ? 10'000 : 1'000'000'000) {}
    // One read from bus. frame_waiting: a frame can be read now, without a
    // wait.
    ReadResult read(bool frame_waiting, FaultInjector& bus, RunRecord& rec, can::Frame& f, can::RxMeta& m,
                    std::string& error);

private:
    // Frames read without looking at the clock since it was last read: after
    // this many the deadline is looked at anyway, so that a bus that always
    // has a frame waiting cannot keep the collection from its deadline.
    static constexpr int kMaxReadsWithoutClock = 64;
    const ExchangePolicy& p_;
    SteadyClock::time_point deadline_;
    std::chrono::microseconds slice_;
    int reads_without_clock_ = 0;
};

// What this step is waiting for.
struct StepRequest {
    double t_s = 0;
    std::uint32_t step = 0;
    std::uint8_t counter = 0;
    std::int64_t t_send_ns = 0;  // CLOCK_REALTIME, comparable with receive timestamps
    int expected_frames = 3;
    bool expects_dob = false, expects_autotune = false;  // which frames expected_frames counts
    int rotors = 6;  // the airframe's: its motor commands come in can::motor_frames(rotors) frames
    SteadyClock::time_point period_end;
};

// What came back for it.
struct StepAnswer {
    // Motor frames received (bit g: CTRL_MOTORS_A + g) and the ones the
    // airframe's rotors need (StepAnswer::for_rotors).
    std::uint8_t got_motor_frames = 0;
    std::uint8_t want_motor_frames = 0x3;
    int got = 0;                  // expected frames received
    std::int64_t t_answer_ns = 0;  // the later motor frame's receive time
    double motors[can::kMaxMotorCommands] = {};
    // A motor frame of this step whose no_rotor slots disagree with the
    // airframe: the controller evidently commands this many motors (the
    // bench refuses the run), -1 while they agree.
    int controller_motors = -1;
    double dhat_Nm[3] = {0, 0, 0};
    bool dob_seen = false;
    std::uint8_t faults = 0;
    bool status_seen = false;
    bool autotune_seen = false;
    // Pure lockstep: frames of this step known lost (bit per can::Msg), the
    // step's SYNC known lost (no answer will come), and the wall-clock give-up.
    std::uint32_t lost_mask = 0;
    bool sync_lost = false;
    bool gave_up = false;
    // A controller announced its boot (can::kStepEchoBoot) while this step
    // waited: pure lockstep replays the history to it, then collects again.
    bool restarted = false;
    // Some frame from the controller (an answer to this step or a late one
    // to an earlier step, or a boot announcement) arrived while this step
    // was collected: a controller that answers late is slow, not silent.
    bool heard = false;
    // A STATUS with this step's counter echoed an older step (the 4-bit
    // counter repeats every 16 steps). The node sends MOTORS_A, MOTORS_B,
    // STATUS, then DOB and AUTOTUNE, so the DOB and AUTOTUNE frames that
    // follow it, until the next motor frame, are that older answer's too.
    bool older_answer_open = false;
    // Realtime: commands of a late answer to an earlier step, per motor.
    // They are what the plant gets if this step stays unanswered (RunLoop::
    // settle applies them; nothing else writes the plant's input).
    double late_motors[can::kMaxMotorCommands] = {};
    bool late_set[can::kMaxMotorCommands] = {};
    [[nodiscard]] bool answered() const { return (got_motor_frames & want_motor_frames) == want_motor_frames; }
    [[nodiscard]] bool got_motor_frame(int g) const { return (got_motor_frames >> g & 1u) != 0; }
    // An answer waiting for the motor frames of `rotors` rotors.
    static StepAnswer for_rotors(int rotors) {
        StepAnswer a;
        a.want_motor_frames = static_cast<std::uint8_t>((1u << can::motor_frames(rotors)) - 1u);
        return a;
    }
    // The command motor i holds now: the applied one, or a late one since.
    [[nodiscard]] double held(int i, const plant::RotorVec& applied) const {
        return late_set[i] ? late_motors[i] : applied(i);
    }
};

class AnswerCollector {
public:
    AnswerCollector(const ExchangePolicy& policy, FaultInjector& bus, RunRecord& rec) : p_(policy), bus_(bus), rec_(rec) {}
    // Waits for req's answer. `applied` holds the commands applied now;
    // under the realtime policy late commands are kept in a.late_motors. False
    // with `error` set when the transport fails. Returns early with
    // a.restarted set when pure lockstep sees a boot announcement; a second
    // call with the same `a` resumes the wait, keeping what had arrived.
    bool collect(const StepRequest& req, const plant::RotorVec& applied, StepAnswer& a, std::string& error);

private:
    void on_message(const StepRequest& req, const can::Message& msg, const can::RxMeta& m, const plant::RotorVec& applied,
                    StepAnswer& a);
    // A motor frame (g: 0 for CTRL_MOTORS_A) of this step: its commands,
    // or the airframe mismatch its no_rotor slots show.
    void take_motors(const StepRequest& req, int g, const can::Motors& mo, const can::RxMeta& m, StepAnswer& a);
    // A frame answering an earlier step: counted, its answer's latency
    // measured once its STATUS arrives, and (realtime) its commands applied.
    void on_late(const can::Message& msg, const can::RxMeta& m, int rotors, StepAnswer& a);
    // One frame read from the bus: its PDUs decoded and taken (or counted as
    // foreign or as codec errors).
    void take_frame(const StepRequest& req, const can::Frame& f, const can::RxMeta& m, const plant::RotorVec& applied,
                    StepAnswer& a);
    // Pure lockstep: records the injector's losses of this step's frames.
    void absorb_losses(const StepRequest& req, StepAnswer& a);
    // Every expected frame of the step received or known lost.
    [[nodiscard]] static bool complete(const StepRequest& req, const StepAnswer& a);
    // The motor frames of one late answer, until its STATUS names the step
    // it answers (the 4-bit counter alone repeats every 16 steps).
    struct LateAnswer {
        std::uint8_t counter = 0xFF;
        std::uint8_t motor_frames = 0;  // bit g: CTRL_MOTORS_A + g seen
        std::int64_t t_ns = 0;          // the later motor frame's receive time
    };
    // A late answer whose STATUS echoes step_echo: its latency, if the step
    // is among the last kSentSteps sent and all its motor frames were seen.
    void measure_late(std::uint32_t step_echo, std::uint8_t counter, const LateAnswer& la, std::uint8_t want);
    struct Sent {
        std::uint32_t step = 0xFFFFFFFFu;
        std::int64_t t_send_ns = 0;
    };
    static constexpr std::size_t kSentSteps = 256;
    std::array<Sent, kSentSteps> sent_{};
    LateAnswer late_;
    const ExchangePolicy& p_;
    FaultInjector& bus_;
    RunRecord& rec_;
};

}  // namespace hilbench::bench
