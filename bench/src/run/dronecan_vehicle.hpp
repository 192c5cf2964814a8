#pragma once
// protocol: dronecan. The bench is the vehicle on a DroneCAN bus: an ESC per rotor
// that obeys uavcan.equipment.esc.RawCommand and report esc.Status, an IMU
// node that publishes ahrs.RawIMU from the sensor path every control
// period, a magnetometer, a barometer and a GNSS receiver at their rates,
// and a NodeStatus for each of those nodes; each answers GetNodeInfo.
// docs/dronecan.md has the message map, the node ids and the bus load.
//
// One period: publish() sends what is due, the reference channel (the
// bench protocol's SETPOINT or RATE_SETPOINT and BENCH_SYNC: DroneCAN has
// no attitude-reference message) and, last, RawIMU, which the controller
// answers; collect() reads its RawCommand (under the run's exchange
// policy); after the loop has settled the answer, esc_timeouts() stops
// every motor whose ESC has gone command_timeout_s without a command.
//
// Pure lockstep must know at once when no answer can come, and which
// RawCommand answers which RawIMU (the command carries no step). A receiver
// fed what went onto the wire towards the controller (the same code as the
// controller's) counts the RawIMU transfers the controller completed: it
// answers each with one RawCommand, whose transfer ids count up from the
// run's first. The answers are taken in that order; one whose frame a
// fault destroyed, corrupted or reordered is lost, and its late frames
// are set aside by their transfer id.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "hilbench/bench/scenario.hpp"
#include "hilbench/can_protocol/dronecan.hpp"
#include "hilbench/plant_model/multirotor.hpp"
#include "hilbench/plant_model/sensors.hpp"
#include "run/exchange.hpp"
#include "run/faults.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

struct VehicleReference {
    bool rate_mode = false;
    double roll_rad = 0, pitch_rad = 0, yaw_rate_radps = 0;  // attitude mode
    double roll_rate_radps = 0, pitch_rate_radps = 0;        // rate mode (with yaw_rate_radps)
    double throttle = 0;                                    // ESC units
    can::Mode mode = can::Mode::kRun;
};

class DroneCanVehicle {
public:
    DroneCanVehicle(const Scenario& s, const plant::VehicleParameters& vp, FaultInjector& bus, RunRecord& rec);
    // Sends the period's transfers; sets req.t_send_ns just before RawIMU.
    // False with `error` when the transport fails.
    bool publish(StepRequest& req, const plant::Measurement& meas, const VehicleReference& ref, const plant::State& x,
                 const plant::RotorVec& esc_cmd, std::string& error);
    // Collects the RawCommand that answers the period's RawIMU into a
    // (a.motors per rotor, through esc_rotor). False with `error` when the
    // transport fails.
    bool collect(const ExchangePolicy& p, const StepRequest& req, StepAnswer& a, std::string& error);
    // At the end of the period at t: a timed-out ESC's rotor gets 0.
    void esc_timeouts(double t_s, plant::RotorVec& esc_cmd);
    [[nodiscard]] DroneCanSummary summary(double sim_s) const;

private:
    // A publisher of one message type at its rate: due() once per 1/rate_hz.
    struct Schedule {
        double period_s = 0;  // 0: never
        double next_s = 0;
        bool due(double t_s);
    };
    template <class M>
    bool send(can::dronecan::DataType type, std::uint8_t priority, int node, std::uint8_t& tid, const M& m,
              std::string& error);
    bool send_frames(const can::Frame* f, std::size_t n, std::string& error);
    // A GetNodeInfo request from the controller to a simulated node is
    // answered at once: true when f was one (error set if the answer
    // could not be sent).
    bool answer_node_info(const can::Frame& f, std::string& error);
    // The parts of publish(), in sending order.
    bool publish_esc_status(const plant::State& x, const plant::RotorVec& esc_cmd, std::string& error);
    bool publish_node_status(double t_s, std::string& error);
    bool publish_air_data(double t_s, const plant::State& x, std::string& error);  // mag, baro, GNSS when due
    bool send_reference(const StepRequest& req, const VehicleReference& ref, std::string& error);
    bool send_imu(StepRequest& req, const plant::Measurement& meas, std::string& error);
    // One frame from the bus. pure: RawCommand answers are followed by
    // transfer id (expected_tid_).
    void take_frame(const can::Frame& f, const can::RxMeta& m, bool pure, StepAnswer& a);
    void take_command(const can::Frame& f, const can::RxMeta& m, bool pure, StepAnswer& a);  // RawCommand
    void take_housekeeping(const can::Frame& f, std::uint16_t type_id);                    // ArmingStatus, NodeStatus
    // A RawCommand frame as sent: its transfer id.
    static std::uint8_t tid_of(const can::Frame& f) { return f.len > 0 ? f.data[f.len - 1] & 0x1FU : 0; }
    // The oldest due answer ends: completed (its commands are in a) or lost.
    void resolve(bool completed, StepAnswer& a);
    // The RawIMU frames that reached the wire since the last call, into the mirror.
    void consume_tap();
    // Pure lockstep: the period's RawIMU, as the wire carried it.
    enum class ImuFate { kPending, kDelivered, kLost };

    const Scenario& s_;
    const DroneCanSettings& d_;
    const plant::VehicleParameters& vp_;
    FaultInjector& bus_;
    RunRecord& rec_;
    DroneCanSummary sum_;

    Schedule esc_status_, node_status_, mag_, baro_, temperature_, gnss_;
    std::uint8_t tid_imu_ = 0, tid_mag_ = 0, tid_baro_ = 0, tid_temp_ = 0, tid_gnss_ = 0;
    std::array<std::uint8_t, plant::kMaxRotors> tid_esc_{};
    std::array<std::uint8_t, plant::kMaxRotors + 4> tid_node_status_{};  // the ESCs, then IMU, mag, baro, GNSS

    can::dronecan::Receiver command_rx_;
    can::dronecan::Receiver arming_rx_;
    can::dronecan::Receiver status_rx_;
    can::dronecan::Receiver imu_mirror_;  // the controller's RawIMU receiver, fed from the wire tap
    std::uint8_t imu_tid_sent_ = 0;
    ImuFate fate_ = ImuFate::kPending;
    std::uint64_t answers_due_ = 0;            // RawIMU transfers the controller completed and has not been heard answer
    std::optional<std::uint8_t> expected_tid_;  // the oldest due answer's transfer id (from the run's first command)

    // Each ESC's last command time (simulated s; -inf: none yet) and state.
    std::array<double, plant::kMaxRotors> last_command_s_{};
    std::array<bool, plant::kMaxRotors> timed_out_{};
    double last_t_s_ = 0;
};

}  // namespace hilbench::bench
