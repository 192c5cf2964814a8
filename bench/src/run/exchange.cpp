#include "hilbench/can_protocol/container.hpp"
#include "run/exchange.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "hilbench/common/clock.hpp"

namespace hilbench::bench {

namespace {

constexpr std::uint32_t bit(can::Msg m) { return 1u << static_cast<unsigned>(m); }

// The messages a controller sends: any of them shows it is not silent.
constexpr bool from_controller(can::Msg m) {
    return can::motor_frame_of(m) >= 0 || m == can::Msg::kCtrlStatus || m == can::Msg::kCtrlDob ||
           m == can::Msg::kCtrlAutotune;
}

}  // namespace

ReadResult ReadPacer::read(bool frame_waiting, FaultInjector& bus, RunRecord& rec, can::Frame& f, can::RxMeta& m,
                           std::string& error) {
    // A frame already waiting is read at once, without the clock read that
    // sizes a wait: the deadline is looked at again once none is.
    const bool waiting = reads_without_clock_ < kMaxReadsWithoutClock && frame_waiting;
    reads_without_clock_ = waiting ? reads_without_clock_ + 1 : 0;
    std::chrono::microseconds wait{0};
    if (!waiting) {
        auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline_ - SteadyClock::now());
        if (left.count() <= 0) {
            if (!p_.applies_late_commands()) return ReadResult::kExpired;
            // Realtime and already behind this period's deadline: still read
            // what has arrived (without waiting), or a bench that fell behind
            // once would never read an answer again and end as "silent".
            left = std::chrono::microseconds(0);
        }
        wait = std::min(left, slice_);
    }
    const can::TransportStatus st = bus.receive(f, m, wait);
    if (st == can::TransportStatus::kTimeout) {
        // A waiting frame a fault took: look at the clock again. Pure
        // lockstep waits out its slices up to the deadline.
        return waiting || p_.pure_lockstep() ? ReadResult::kAgain : ReadResult::kDone;
    }
    if (st == can::TransportStatus::kErrorFrame) {
        rec.error_frames++;
        return ReadResult::kAgain;
    }
    if (st != can::TransportStatus::kOk) {
        error = "receive failed on " + bus.name() + ": " + bus.last_error();
        return ReadResult::kFailed;
    }
    return ReadResult::kFrame;
}

bool AnswerCollector::complete(const StepRequest& req, const StepAnswer& a) {
    const auto has = [&](can::Msg m, bool seen) { return seen || (a.lost_mask & bit(m)) != 0; };
    for (int g = 0; g < can::kMaxMotorFrames; ++g) {
        if ((a.want_motor_frames >> g & 1u) != 0 && !has(can::motor_message(g), a.got_motor_frame(g))) return false;
    }
    return has(can::Msg::kCtrlStatus, a.status_seen) && (!req.expects_dob || has(can::Msg::kCtrlDob, a.dob_seen)) &&
           (!req.expects_autotune || has(can::Msg::kCtrlAutotune, a.autotune_seen));
}

void AnswerCollector::absorb_losses(const StepRequest& req, StepAnswer& a) {
    for (const auto& l : bus_.take_rx_losses()) {
        if (l.counter == req.counter) a.lost_mask |= bit(l.msg);
    }
}

void AnswerCollector::measure_late(std::uint32_t step_echo, std::uint8_t counter, const LateAnswer& la,
                                   std::uint8_t want) {
    if (la.counter != counter || (la.motor_frames & want) != want) return;
    const Sent& s = sent_[step_echo % kSentSteps];
    if ((s.step & 0xFFFFFFu) != step_echo || s.t_send_ns <= 0 || la.t_ns < s.t_send_ns) return;
    rec_.add_latency(static_cast<double>(la.t_ns - s.t_send_ns) / 1e3);
    rec_.late_answers++;
}

bool AnswerCollector::collect(const StepRequest& req, const plant::RotorVec& applied, StepAnswer& a, std::string& error) {
    // 24-bit step echoes: the ring's index agrees with step_echo % kSentSteps.
    static_assert((0x1000000u % kSentSteps) == 0);
    sent_[req.step % kSentSteps] = {req.step, req.t_send_ns};
    if (a.got_motor_frames == 0) {
        for (int i = 0; i < req.rotors; ++i) a.motors[i] = a.held(i, applied);
    }
    const bool pure = p_.pure_lockstep();
    if (pure && bus_.take_sync_lost()) {
        // The injector destroyed this step's SYNC: the controller will not
        // answer, and the bench knows it at once.
        a.sync_lost = true;
        return true;
    }
    ReadPacer pacer(p_, p_.deadline(req.period_end));
    for (;;) {
        if (pure) {
            absorb_losses(req, a);
            if (complete(req, a)) break;
        } else if (p_.ends_when_answered() && a.got >= req.expected_frames) {
            break;
        }
        can::Frame f;
        can::RxMeta m;
        const ReadResult r = pacer.read(bus_.frame_waiting(), bus_, rec_, f, m, error);
        if (r == ReadResult::kExpired) {
            a.gave_up = pure;
            break;
        }
        if (r == ReadResult::kDone) break;
        if (r == ReadResult::kFailed) return false;
        if (r == ReadResult::kAgain) continue;
        take_frame(req, f, m, applied, a);
        if (a.controller_motors >= 0) {
            error = "the controller answers step " + std::to_string(req.step) + " with " +
                    std::to_string(a.controller_motors) + " motor commands, the airframe has " +
                    std::to_string(req.rotors) + " rotors: its parameters (the gains file's model) describe another "
                    "airframe than the vehicle file";
            return false;
        }
        if (a.restarted) break;
    }
    return true;
}

void AnswerCollector::take_frame(const StepRequest& req, const can::Frame& f, const can::RxMeta& m,
                                 const plant::RotorVec& applied, StepAnswer& a) {
    // protocol: fd: one CAN FD container holds the controller's whole
    // answer; its PDUs are checked one by one as classic frames are.
    const can::CodecStatus us = can::for_each_pdu(f, [&](const can::Frame& pdu) {
        if (a.restarted) return;
        can::Message msg;
        const can::CodecStatus cs = can::decode(pdu, msg);
        if (cs == can::CodecStatus::kNotOurFrame) {
            rec_.foreign_rx++;
        } else if (cs != can::CodecStatus::kOk) {
            rec_.codec_errors.count(cs);
        } else {
            on_message(req, msg, m, applied, a);
        }
    });
    if (us != can::CodecStatus::kOk) rec_.codec_errors.count(us);
}

void AnswerCollector::on_late(const can::Message& msg, const can::RxMeta& m, int rotors, StepAnswer& a) {
    rec_.late_frames++;  // an answer to an earlier step
    const int g = can::motor_frame_of(msg.msg);
    const int base = g * can::kMotorsPerFrame;
    const bool motors = g >= 0 && (a.want_motor_frames >> g & 1u) != 0;
    if (motors) {
        if (late_.counter != msg.counter) late_ = LateAnswer{msg.counter, 0, 0};
        late_.motor_frames = static_cast<std::uint8_t>(late_.motor_frames | (1u << g));
        late_.t_ns = std::max(late_.t_ns, rx_time_ns(m));
    } else if (msg.msg == can::Msg::kCtrlStatus) {
        measure_late(msg.status.step_echo, msg.counter, late_, a.want_motor_frames);
        late_ = LateAnswer{};
    }
    if (motors && p_.applies_late_commands()) {
        for (int k = 0; k < can::kMotorsPerFrame; ++k) {
            const int i = base + k;
            if (i >= rotors) break;
            a.motors[i] = msg.motors.cmd[k];
            a.late_motors[i] = msg.motors.cmd[k];
            a.late_set[i] = true;
        }
    }
}

void AnswerCollector::take_motors(const StepRequest& req, int g, const can::Motors& mo, const can::RxMeta& m,
                                  StepAnswer& a) {
    a.older_answer_open = false;  // a new answer begins
    // The no_rotor slots (NaN) say how many motors the controller commands:
    // they must end where the airframe's rotors do.
    const int base = g * can::kMotorsPerFrame;
    int more = -1;
    for (int k = 0; k < can::kMotorsPerFrame; ++k) {
        const int i = base + k;
        const bool none = std::isnan(mo.cmd[k]);
        if (i < req.rotors && none && a.controller_motors < 0) a.controller_motors = i;
        if (i >= req.rotors && !none) more = i + 1;
    }
    if (a.controller_motors < 0 && more >= 0) a.controller_motors = more;
    if (a.controller_motors >= 0) return;
    if (a.got_motor_frame(g)) {
        rec_.duplicates++;
        return;
    }
    a.got_motor_frames = static_cast<std::uint8_t>(a.got_motor_frames | (1u << g));
    for (int k = 0; k < can::kMotorsPerFrame && base + k < req.rotors; ++k) a.motors[base + k] = mo.cmd[k];
    a.t_answer_ns = std::max(a.t_answer_ns, rx_time_ns(m));
    ++a.got;
}

void AnswerCollector::on_message(const StepRequest& req, const can::Message& msg, const can::RxMeta& m,
                                 const plant::RotorVec& applied, StepAnswer& a) {
    if (msg.msg == can::Msg::kCtrlStatus && can::is_boot_announcement(msg.status)) {
        // A fresh controller, without its predecessor's state. Pure lockstep
        // rebuilds that state (replay.hpp); the other policies go on, and
        // the run reports the restart.
        rec_.controller_restarts++;
        a.restarted = p_.pure_lockstep();
        a.heard = true;
        return;
    }
    if (from_controller(msg.msg)) a.heard = true;
    const int g = can::motor_frame_of(msg.msg);
    // The 4-bit counter repeats every 16 steps: a backlog of answers (a
    // controller that was stopped, then resumed) can carry this step's
    // counter. A frame stamped before this step's sensor set was sent
    // cannot answer it.
    const bool before_send = m.timestamp_ns > 0 && m.timestamp_ns < req.t_send_ns;
    if (msg.counter != req.counter || before_send) {
        on_late(msg, m, req.rotors, a);
        return;
    }
    if (a.older_answer_open && (msg.msg == can::Msg::kCtrlDob || msg.msg == can::Msg::kCtrlAutotune)) {
        rec_.late_frames++;  // the rest of the older answer whose STATUS came before
        return;
    }
    switch (msg.msg) {
        case can::Msg::kCtrlMotorsA:
        case can::Msg::kCtrlMotorsB:
        case can::Msg::kCtrlMotorsC:
        case can::Msg::kCtrlMotorsD: take_motors(req, g, msg.motors, m, a); break;
        case can::Msg::kCtrlStatus:
            if (msg.status.step_echo != (req.step & 0xFFFFFFu)) {
                // The status echoes the step it answers: this whole answer
                // (and the motor frames before it) is for an older step.
                rec_.late_frames += 1u + static_cast<unsigned>(std::popcount(a.got_motor_frames));
                measure_late(msg.status.step_echo, msg.counter, LateAnswer{msg.counter, a.got_motor_frames, a.t_answer_ns},
                             a.want_motor_frames);
                a.got_motor_frames = 0;
                a.got = 0;
                for (int i = 0; i < req.rotors; ++i) a.motors[i] = a.held(i, applied);
                a.t_answer_ns = 0;
                a.older_answer_open = true;
                return;
            }
            a.older_answer_open = false;
            a.faults = msg.status.faults;
            a.status_seen = true;
            rec_.on_status(req.t_s, msg.status);
            ++a.got;
            break;
        case can::Msg::kCtrlDob:
            for (int i = 0; i < 3; ++i) a.dhat_Nm[i] = msg.dob.d_Nm[i];
            a.dob_seen = true;
            ++a.got;
            break;
        case can::Msg::kCtrlAutotune:
            rec_.autotune.on_report(req.t_s, msg.autotune);
            a.autotune_seen = true;
            ++a.got;
            break;
        default: break;  // a bench message (our own echo): not an answer
    }
}

}  // namespace hilbench::bench
