#include "hilbench/controller_binding/dronecan_binding.hpp"

namespace hilbench::binding {

namespace dc = can::dronecan;
using S = controller::Scalar;

namespace {
constexpr std::uint64_t kArmingPeriod_us = 500'000;  // 2 Hz, as ArduPilot sends it
constexpr std::uint64_t kStatusPeriod_us = 1'000'000;  // 1 Hz (NodeStatus.uavcan: at least every second)
}  // namespace

void DroneCanBinding::configure(const BindingConfig& c, const DroneCanNodeConfig& d) {
    core_.configure(c);
    d_ = d;
    est_.configure(d.estimator);
    restart();  // the receivers for d's node ids
}

bool DroneCanBinding::on_imu(const can::Frame& f) {
    const dc::Status st = imu_rx_.accept(f);
    if (st == dc::Status::kInProgress || st == dc::Status::kNotOurs) return false;
    if (st != dc::Status::kOk) {
        ++stats_.imu_refused;
        return false;
    }
    dc::RawImu m;
    if (dc::decode(imu_rx_.payload(), imu_rx_.size(), m) != dc::Status::kOk) {
        ++stats_.imu_refused;
        return false;
    }
    controller::ImuSample s;
    s.interval_s = S(m.integration_interval_s);
    for (int i = 0; i < 3; ++i) {
        s.gyro_integral_rad[i] = S(m.rate_gyro_integral_rad[static_cast<unsigned>(i)]);
        s.gyro_latest_radps[i] = S(m.rate_gyro_latest_radps[static_cast<unsigned>(i)]);
        s.accel_mps2[i] = S(m.accelerometer_latest_mps2[static_cast<unsigned>(i)]);
    }
    const controller::AttitudeEstimate e = est_.update(s);
    core_.set_measurement(can::Attitude{double(e.roll_rad), double(e.pitch_rad), double(e.yaw_rad)},
                          can::Rates{double(e.p_radps), double(e.q_radps), double(e.r_radps)});
    imu_time_us_ = m.timestamp_us;
    if (!timed_) {
        next_arming_us_ = next_status_us_ = imu_time_us_;
        timed_ = true;
    }
    ++stats_.imu_transfers;
    return true;
}

void DroneCanBinding::restart() {
    est_.reset();
    imu_rx_ = dc::Receiver(dc::kRawImu, d_.imu_node);
    info_rx_ = dc::Receiver::responses_to(dc::kGetNodeInfo, d_.node_id);
    timed_ = false;
    tid_command_ = tid_arming_ = tid_status_ = tid_request_ = 0;
    n_nodes_ = 0;
}

void DroneCanBinding::on_node_status(const can::Frame& f, std::uint8_t source) {
    // NodeStatus is one frame (7 bytes and the tail byte).
    if (f.len != 8 || (f.data[7] & 0xC0U) != 0xC0U) return;
    dc::NodeStatus st;
    if (dc::decode(f.data.data(), 7, st) != dc::Status::kOk) return;
    for (int i = 0; i < n_nodes_; ++i) {
        if (nodes_[i].id == source) {
            nodes_[i].health = st.health;
            return;
        }
    }
    if (n_nodes_ == kMaxNodes) return;  // a bus of more nodes: the first kMaxNodes are followed
    SeenNode& n = nodes_[n_nodes_++];
    n = SeenNode{};
    n.id = source;
    n.health = st.health;
}

void DroneCanBinding::on_node_info(const can::Frame& f) {
    if (info_rx_.accept(f) != dc::Status::kOk) return;
    dc::NodeInfo info;
    if (dc::decode(info_rx_.payload(), info_rx_.size(), info) != dc::Status::kOk) return;
    for (int i = 0; i < n_nodes_; ++i) {
        SeenNode& n = nodes_[i];
        if (n.id != info_rx_.source() || !n.requested) continue;
        n.answered = true;
        for (std::size_t k = 0; k < info.n_name && k < 80; ++k) n.name[k] = info.name[k];
        n.name[info.n_name < 80 ? info.n_name : 80] = '\0';
        ++stats_.node_info_responses;
    }
}

bool DroneCanBinding::encode_node_info_request(DroneCanReply& out) {
    for (int i = 0; i < n_nodes_; ++i) {
        SeenNode& n = nodes_[i];
        if (n.requested) continue;
        n.requested = true;
        std::size_t k = 0;
        const dc::ServiceId id{dc::kPriorityNodeStatus, static_cast<std::uint8_t>(dc::kGetNodeInfo.id), true, n.id, d_.node_id};
        const bool ok = dc::encode_service_transfer(id, dc::kGetNodeInfo.signature, tid_request_, nullptr, 0,
                                                    out.frames + out.count,
                                                    static_cast<std::size_t>(DroneCanReply::kMaxFrames - out.count),
                                                    k) == dc::Status::kOk;
        tid_request_ = static_cast<std::uint8_t>((tid_request_ + 1U) & 0x1FU);
        out.count += static_cast<int>(k);
        ++stats_.node_info_requests;
        return ok;  // one request an answer
    }
    return true;
}

bool DroneCanBinding::on_frame(const can::Frame& f, std::int64_t now_ns) {
    if (f.extended) {
        dc::MessageId m;
        if (dc::parse_message_id(f, m)) {
            if (m.type_id == dc::kNodeStatus.id && m.source != d_.node_id) {
                on_node_status(f, m.source);
                return false;
            }
            return on_imu(f);
        }
        on_node_info(f);
        return false;
    }
    // The reference channel; its SYNC is not a trigger here. When it starts
    // a run (the core says so), the estimate, the transfer ids and the
    // publication times start again too, so that a run does not depend on
    // what came before it (the readiness probes).
    core_.on_frame(f, now_ns);
    if (core_.run_started()) restart();
    return false;
}

void DroneCanBinding::step() { core_.step(core_.has_sync() && est_.started()); }

bool DroneCanBinding::encode_reply(DroneCanReply& out) {
    out.count = 0;
    bool ok = true;
    std::size_t n = 0;
    auto room = [&] { return static_cast<std::size_t>(DroneCanReply::kMaxFrames - out.count); };
    const std::uint8_t flags = core_.flags();
    const can::Mode mode = core_.mode();
    const bool armed = mode == can::Mode::kRun || mode == can::Mode::kRate || mode == can::Mode::kRelayAutotune;
    if (imu_time_us_ >= next_arming_us_) {
        next_arming_us_ += kArmingPeriod_us;
        dc::ArmingStatus a;
        a.status = armed ? dc::kArmingFullyArmed : dc::kArmingDisarmed;
        ok = dc::encode_message(dc::MessageId{dc::kPriorityArmingStatus, dc::kArmingStatus.id, d_.node_id}, dc::kArmingStatus,
                                tid_arming_, a, out.frames + out.count, room(), n) == dc::Status::kOk &&
             ok;
        tid_arming_ = static_cast<std::uint8_t>((tid_arming_ + 1U) & 0x1FU);
        out.count += static_cast<int>(n);
    }
    if (imu_time_us_ >= next_status_us_) {
        next_status_us_ += kStatusPeriod_us;
        dc::NodeStatus s;
        s.uptime_s = static_cast<std::uint32_t>(imu_time_us_ / 1'000'000U);
        // WARNING while the failsafe acts or an input was refused; a
        // saturated mixer is the controller at work, not ill health.
        s.health = (flags & ~static_cast<unsigned>(can::kFaultOutputSaturated)) != 0 ? dc::kHealthWarning : dc::kHealthOk;
        s.mode = dc::kModeOperational;
        s.vendor_status = flags;
        ok = dc::encode_message(dc::MessageId{dc::kPriorityNodeStatus, dc::kNodeStatus.id, d_.node_id}, dc::kNodeStatus,
                                tid_status_, s, out.frames + out.count, room(), n) == dc::Status::kOk &&
             ok;
        tid_status_ = static_cast<std::uint8_t>((tid_status_ + 1U) & 0x1FU);
        out.count += static_cast<int>(n);
    }
    ok = encode_node_info_request(out) && ok;
    // ESC units [0, 1] to RawCommand's 0 .. 8191 (the core keeps each motor
    // within [esc_min, esc_max] within [0, 1]).
    dc::RawCommand rc;
    const int rotors = core_.motor_count();
    rc.n = static_cast<std::uint8_t>(rotors);
    const controller::Command& c = core_.last_command();
    for (int i = 0; i < rotors; ++i) {
        const S v = controller::clamp(c.motor[i], S(0), S(1)) * S(dc::kRawCommandMax) + S(0.5);
        rc.cmd[static_cast<unsigned>(i)] = static_cast<std::int16_t>(v);
    }
    ok = dc::encode_message(dc::MessageId{dc::kPriorityRawCommand, dc::kRawCommand.id, d_.node_id}, dc::kRawCommand,
                            tid_command_, rc, out.frames + out.count, room(), n) == dc::Status::kOk &&
         ok;
    tid_command_ = static_cast<std::uint8_t>((tid_command_ + 1U) & 0x1FU);
    out.count += static_cast<int>(n);
    return ok;
}

}  // namespace hilbench::binding
