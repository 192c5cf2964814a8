#pragma once
// The controller as a DroneCAN flight controller, portable like Binding:
// it reads uavcan.equipment.ahrs.RawIMU from the IMU node, estimates the
// attitude from it (attitude_estimator.hpp), and answers each IMU transfer
// with uavcan.equipment.esc.RawCommand for the six ESCs, plus
// safety.ArmingStatus at 2 Hz and protocol.NodeStatus at 1 Hz of the IMU's
// time, sent before the command so that the command ends each answer.
//
// The reference (roll, pitch, yaw rate, throttle and the mode) has no
// DroneCAN message: it comes from the bench protocol's SETPOINT (or
// RATE_SETPOINT) and BENCH_SYNC frames on the same bus (11-bit ids, which
// never collide with DroneCAN's 29-bit ones). The wrapped Binding takes
// them and runs the cascade and the failsafe as it does on the bench
// protocol. docs/dronecan.md has the message map.
#include <cstdint>

#include "hilbench/can_protocol/dronecan.hpp"
#include "hilbench/controller/attitude_estimator.hpp"
#include "hilbench/controller_binding/binding.hpp"

namespace hilbench::binding {

struct DroneCanNodeConfig {
    std::uint8_t node_id = can::dronecan::kDefaultControllerNode;
    std::uint8_t imu_node = can::dronecan::kDefaultImuNode;
    controller::AttitudeEstimatorConfig estimator;
};

struct DroneCanStats {
    std::uint64_t imu_transfers = 0;   // RawIMU transfers accepted
    std::uint64_t imu_refused = 0;     // RawIMU frames or payloads refused (the receiver's codes)
    std::uint64_t commands = 0;        // RawCommand transfers sent
};

// RawCommand, ArmingStatus and NodeStatus: 2 + 1 + 1 frames at most.
struct DroneCanReply {
    static constexpr int kMaxFrames = 4;
    can::Frame frames[kMaxFrames];
    int count = 0;
};

class DroneCanBinding {
public:
    void configure(const BindingConfig& c, const DroneCanNodeConfig& d);
    // One received frame. True when it completed a RawIMU transfer: the
    // caller computes (step) and answers (encode_reply).
    bool on_frame(const can::Frame& f, std::int64_t now_ns);
    // Computes the command from the latest estimate and reference.
    void step();
    // The answer, in sending order. False only on an internal encoding failure.
    bool encode_reply(DroneCanReply& out);

    [[nodiscard]] const BindingStats& stats() const { return core_.stats(); }
    [[nodiscard]] const DroneCanStats& dronecan_stats() const { return stats_; }
    [[nodiscard]] const controller::AttitudeEstimate& estimate() const { return est_.estimate(); }

private:
    bool on_imu(const can::Frame& f);
    void restart();  // a run starts: estimate, transfer ids and publication times anew
    Binding core_;
    DroneCanNodeConfig d_;
    controller::AttitudeEstimator est_;
    can::dronecan::Receiver imu_rx_{can::dronecan::kRawImu, can::dronecan::kDefaultImuNode};
    std::uint64_t imu_time_us_ = 0;  // the latest RawIMU's timestamp: the node's time base
    std::uint64_t next_arming_us_ = 0, next_status_us_ = 0;
    bool timed_ = false;  // the next_* times are set from the first IMU timestamp
    std::uint8_t tid_command_ = 0, tid_arming_ = 0, tid_status_ = 0;
    can::Mode last_sync_mode_ = can::Mode::kIdle;
    DroneCanStats stats_;
};

}  // namespace hilbench::binding
