#pragma once
// The controller as a DroneCAN flight controller, portable like Binding:
// it reads uavcan.equipment.ahrs.RawIMU from the IMU node, estimates the
// attitude from it (attitude_estimator.hpp), and answers each IMU transfer
// with uavcan.equipment.esc.RawCommand for the airframe's ESCs, plus
// safety.ArmingStatus at 2 Hz and protocol.NodeStatus at 1 Hz of the IMU's
// time, sent before the command so that the command ends each answer.
// Like an autopilot's node monitor, it asks each node whose NodeStatus it
// hears for its GetNodeInfo, one request an answer, and keeps the names.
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
    std::uint64_t node_info_requests = 0, node_info_responses = 0;  // GetNodeInfo
};

// A node heard on the bus (its NodeStatus) and what its GetNodeInfo said.
struct SeenNode {
    std::uint8_t id = 0;
    bool requested = false, answered = false;
    std::uint8_t health = 0;  // its last NodeStatus
    char name[81] = {};       // GetNodeInfo's name, NUL-terminated
};

// RawCommand, ArmingStatus, NodeStatus and one GetNodeInfo request. A
// RawCommand of n 14-bit commands is a transfer of ceil(14 n / 8) bytes plus
// its 2-byte CRC, 7 bytes a frame: 2 frames for 6 rotors, 4 for 12.
inline constexpr int kRawCommandFrames = ((14 * controller::kMaxMotors + 7) / 8 + 2 + 6) / 7;
struct DroneCanReply {
    static constexpr int kMaxFrames = kRawCommandFrames + 3;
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
    static constexpr int kMaxNodes = 32;
    [[nodiscard]] const SeenNode* nodes() const { return nodes_; }
    [[nodiscard]] int node_count() const { return n_nodes_; }

private:
    bool on_imu(const can::Frame& f);
    void on_node_status(const can::Frame& f, std::uint8_t source);
    void on_node_info(const can::Frame& f);
    bool encode_node_info_request(DroneCanReply& out);
    void restart();  // a run starts: estimate, transfer ids and publication times anew
    Binding core_;
    DroneCanNodeConfig d_;
    controller::AttitudeEstimator est_;
    can::dronecan::Receiver imu_rx_{can::dronecan::kRawImu, can::dronecan::kDefaultImuNode};
    std::uint64_t imu_time_us_ = 0;  // the latest RawIMU's timestamp: the node's time base
    std::uint64_t next_arming_us_ = 0, next_status_us_ = 0;
    bool timed_ = false;  // the next_* times are set from the first IMU timestamp
    std::uint8_t tid_command_ = 0, tid_arming_ = 0, tid_status_ = 0, tid_request_ = 0;
    can::dronecan::Receiver info_rx_ = can::dronecan::Receiver::responses_to(can::dronecan::kGetNodeInfo, 0);
    SeenNode nodes_[kMaxNodes];
    int n_nodes_ = 0;
    DroneCanStats stats_;
};

}  // namespace hilbench::binding
