#include "hilbench/can_protocol/container.hpp"
#include "hilbench/controller_node/node.hpp"

#include <signal.h>
#include <time.h>

#include <algorithm>

#include "hilbench/common/clock.hpp"

namespace hilbench::node {

namespace {

using can::Frame;
using can::TransportStatus;
using namespace std::chrono_literals;

std::int64_t mono_ns() { return clock::monotonic_ns(); }

}  // namespace

ControllerNode::ControllerNode(const GainsFile& gains) : g_(gains) { b_.configure(g_); }

void ControllerNode::use_dronecan(const binding::DroneCanNodeConfig& d) {
    binding::DroneCanNodeConfig with_gains = d;
    with_gains.estimator = g_.estimator;  // the gains file's estimate settings
    dc_.configure(g_, with_gains);
    dronecan_ = true;
}

bool ControllerNode::answer_dronecan(can::Transport& bus) {
    dc_.step();
    binding::DroneCanReply r;
    if (!dc_.encode_reply(r)) {
        error_ = "internal: a DroneCAN reply failed to encode";
        return false;
    }
    if (!send_all(bus, r.frames, r.count)) return false;
    ++replies_;
    return true;
}

NodeStats ControllerNode::stats() const {
    const binding::BindingStats& b = dronecan_ ? dc_.stats() : b_.stats();
    NodeStats s;
    s.imu_transfers = dc_.dronecan_stats().imu_transfers;
    s.imu_refused = dc_.dronecan_stats().imu_refused;
    s.node_info_requests = dc_.dronecan_stats().node_info_requests;
    s.node_info_responses = dc_.dronecan_stats().node_info_responses;
    s.steps = replies_;
    s.frames_rx = b.frames_rx;
    s.frames_tx = frames_tx_;
    s.foreign = b.foreign;
    for (int i = 0; i < binding::kCodecStatusCount; ++i) {
        s.errors[i] = b.errors[i];
    }
    s.stale_steps = b.stale_steps;
    s.send_failures = send_failures_;
    s.fd_containers_rx = fd_rx_;
    for (int i = 0; i < binding::kCodecStatusCount; ++i) {
        s.container_errors[i] = container_errors_[i];
    }
    return s;
}

bool ControllerNode::on_pdu(const Frame& f, std::int64_t now_ns) {
    if (!b_.on_frame(f, now_ns)) {
        return false;
    }
    last_sync_ns_ = now_ns;
    return true;
}

bool ControllerNode::on_frame(const Frame& f, std::int64_t now_ns) {
    if (!can::is_container(f)) {
        return on_pdu(f, now_ns);
    }
    // A CAN FD container: its PDUs in slot order, SYNC last, each checked by
    // the binding exactly as a classic frame would be.
    bool sync = false;
    const can::CodecStatus st = can::for_each_pdu(f, [&](const Frame& pdu) { sync = on_pdu(pdu, now_ns) || sync; });
    if (st != can::CodecStatus::kOk) {
        ++container_errors_[static_cast<int>(st)];
        return false;
    }
    fd_ = true;
    ++fd_rx_;
    return sync;
}

bool ControllerNode::step_lockstep(const Frame& f, std::int64_t now_ns, can::Transport& bus) {
    if (dronecan_) return !dc_.on_frame(f, now_ns) || answer_dronecan(bus);
    // A SYNC is answered whether or not the set is complete; the answer says
    // which (fresh, or stale with the failsafe's flags).
    return !on_frame(f, now_ns) || answer(bus, b_.set_complete());
}

bool ControllerNode::send_all(can::Transport& bus, const Frame* f, int n) {
    // protocol: fd: one container per page the reply uses (page 1 only for
    // rotors 7-12), sent as the classic frames would be.
    Frame c[can::kMaxContainerPages];
    std::size_t pages = 0;
    if (fd_ && n > 1) {
        if (can::pack_containers(can::kControllerContainerId, f, static_cast<std::size_t>(n), c, can::kMaxContainerPages,
                                 pages) != can::CodecStatus::kOk) {
            error_ = "internal: a reply did not fit its CAN FD containers";
            return false;
        }
        f = c;
        n = static_cast<int>(pages);
    }
    for (int i = 0; i < n; ++i) {
        if (bus.send(f[i]) != TransportStatus::kOk) {
            ++send_failures_;
            error_ = "send failed";
            return false;
        }
        ++frames_tx_;
    }
    return true;
}

bool ControllerNode::answer(can::Transport& bus, bool fresh) {
    const std::int64_t t0 = mono_ns();
    b_.step(fresh);
    const std::int64_t t1 = mono_ns();
    const auto us = static_cast<std::uint16_t>(report_compute_time_ ? std::min<std::int64_t>((t1 - t0) / 1000, 65535) : 0);
    binding::Reply r;
    if (!b_.encode_reply(us, r)) {
        error_ = "internal: a reply frame failed to encode";
        return false;
    }
    if (!send_all(bus, r.frames, r.count)) {
        return false;
    }
    ++replies_;
    return true;
}

bool ControllerNode::announce_boot(can::Transport& bus) {
    if (dronecan_) return true;  // a DroneCAN node's NodeStatus uptime says it restarted; the bench does not replay
    Frame f;
    if (!binding::Binding::encode_boot(f)) {
        error_ = "internal: the boot announcement failed to encode";
        return false;
    }
    return send_all(bus, &f, 1);
}

int ControllerNode::run_lockstep(can::Transport& bus, const std::atomic<bool>& stop, long max_steps) {
    if (!announce_boot(bus)) {
        return 3;
    }
    Frame f;
    can::RxMeta meta;
    while (!stop.load() && (max_steps < 0 || static_cast<long>(replies_) < max_steps)) {
        const TransportStatus st = bus.receive(f, meta, 20ms);
        if (st == TransportStatus::kTimeout || st == TransportStatus::kErrorFrame) {
            continue;
        }
        if (st != TransportStatus::kOk) {
            error_ = "receive failed";
            return 3;
        }
        if (!step_lockstep(f, mono_ns(), bus)) {
            return 3;
        }
        maybe_raise();
    }
    return 0;
}

void ControllerNode::maybe_raise() {
    if (raise_after_ == 0 || replies_ < raise_after_) return;
    raise_after_ = 0;  // once
    ::raise(raise_signal_);
}

int ControllerNode::run_free(can::Transport& bus, const std::atomic<bool>& stop, long max_steps) {
    if (dronecan_) return run_lockstep(bus, stop, max_steps);
    report_compute_time_ = true;
    if (!announce_boot(bus)) {
        return 3;
    }
    const auto period_ns = static_cast<std::int64_t>(g_.common().dt_s * 1e9);
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    Frame f;
    can::RxMeta meta;
    while (!stop.load() && (max_steps < 0 || static_cast<long>(replies_) < max_steps)) {
        next.tv_nsec += period_ns;
        while (next.tv_nsec >= 1'000'000'000L) {
            next.tv_nsec -= 1'000'000'000L;
            ++next.tv_sec;
        }
        // Absolute deadline: no drift; EINTR (a signal) just re-checks stop.
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
            if (stop.load()) {
                return 0;
            }
        }
        // Drain what arrived during the period.
        for (;;) {
            const TransportStatus st = bus.receive(f, meta, 0us);
            if (st == TransportStatus::kTimeout) {
                break;
            }
            if (st == TransportStatus::kOk) {
                on_frame(f, mono_ns());
            } else if (st != TransportStatus::kErrorFrame) {
                error_ = "receive failed";
                return 3;
            }
        }
        const bool fresh = last_sync_ns_ != 0 && mono_ns() - last_sync_ns_ <= g_.stale_periods * period_ns;
        if (last_sync_ns_ == 0) {
            continue;  // nothing to answer yet
        }
        if (!answer(bus, fresh)) {
            return 3;
        }
        maybe_raise();
    }
    return 0;
}

}  // namespace hilbench::node
