#include "exchange.hpp"

#include <algorithm>

#include "hilbench/common/clock.hpp"

namespace hilbench::bench {

bool AnswerCollector::collect(const StepRequest& req, plant::RotorVec& esc_cmd, StepAnswer& a, std::string& error) {
    for (int i = 0; i < 6; ++i) a.motors[i] = esc_cmd(i);
    const auto deadline = p_.deadline(req.period_end);
    while (!p_.ends_when_answered() || a.got < req.expected_frames) {
        const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - SteadyClock::now());
        if (left.count() <= 0) break;
        can::Frame f;
        can::RxMeta m;
        const can::TransportStatus st = bus_.receive(f, m, left);
        if (st == can::TransportStatus::kTimeout) break;
        if (st == can::TransportStatus::kErrorFrame) {
            rec_.error_frames++;
            continue;
        }
        if (st != can::TransportStatus::kOk) {
            error = "receive failed on " + bus_.name() + ": " + bus_.last_error();
            return false;
        }
        can::Message msg;
        const can::CodecStatus cs = can::decode(f, msg);
        if (cs == can::CodecStatus::kNotOurFrame) {
            rec_.foreign_rx++;
            continue;
        }
        if (cs != can::CodecStatus::kOk) {
            rec_.codec_errors.count(cs);
            continue;
        }
        on_message(req, msg, m, esc_cmd, a);
    }
    return true;
}

void AnswerCollector::on_message(const StepRequest& req, const can::Message& msg, const can::RxMeta& m,
                                 plant::RotorVec& esc_cmd, StepAnswer& a) {
    const bool motors = msg.msg == can::Msg::kCtrlMotorsA || msg.msg == can::Msg::kCtrlMotorsB;
    const int base = msg.msg == can::Msg::kCtrlMotorsA ? 0 : 3;
    // The 4-bit counter repeats every 16 steps: a backlog of answers (a
    // controller that was stopped, then resumed) can carry this step's
    // counter. A frame stamped before this step's sensor set was sent
    // cannot answer it.
    const bool before_send = m.timestamp_ns > 0 && m.timestamp_ns < req.t_send_ns;
    if (msg.counter != req.counter || before_send) {
        rec_.late_frames++;  // an answer to an earlier step
        if (motors && p_.applies_late_commands()) {
            for (int i = 0; i < 3; ++i) a.motors[base + i] = msg.motors.cmd[i];
            for (int i = 0; i < 3; ++i) esc_cmd(base + i) = msg.motors.cmd[i];
        }
        return;
    }
    switch (msg.msg) {
        case can::Msg::kCtrlMotorsA:
        case can::Msg::kCtrlMotorsB: {
            bool& flag = base == 0 ? a.got_a : a.got_b;
            if (flag) {
                rec_.duplicates++;
                return;
            }
            flag = true;
            for (int i = 0; i < 3; ++i) a.motors[base + i] = msg.motors.cmd[i];
            a.t_answer_ns = std::max(a.t_answer_ns, m.timestamp_ns > 0 ? m.timestamp_ns : clock::realtime_ns());
            ++a.got;
            break;
        }
        case can::Msg::kCtrlStatus:
            if (msg.status.step_echo != (req.step & 0xFFFFFFu)) {
                // The status echoes the step it answers: this whole answer
                // (and the motor frames before it) is for an older step.
                rec_.late_frames += 1u + (a.got_a ? 1u : 0u) + (a.got_b ? 1u : 0u);
                a.got_a = a.got_b = false;
                a.got = 0;
                for (int i = 0; i < 6; ++i) a.motors[i] = esc_cmd(i);
                a.t_answer_ns = 0;
                return;
            }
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
            ++a.got;
            break;
        default: break;  // a bench message (our own echo): not an answer
    }
}

}  // namespace hilbench::bench
