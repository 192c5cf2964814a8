#pragma once
// One scenario's control periods. prepare() once, step(k) for each period,
// finish() once; step(k) is the list of what one period does:
//   faults due at t -> sense -> references -> send the sensor set (through
//   the CAN fault injector) -> foreign flood -> collect the answer (lockstep
//   or realtime policy) -> apply it or hold -> integrate the plant -> record.
// signals.mcap (report/telemetry.hpp) gets each period's row and timing,
// every frame bus.log gets (the loop observes its LoggedTransport) and each
// injected fault's start and end.
// protocol: dronecan sends and collects through the DroneCAN vehicle
// (dronecan_vehicle.hpp) and adds its ESCs' command timeouts.
#include <chrono>
#include <memory>
#include <string>

#include "run/dronecan_vehicle.hpp"
#include "run/exchange.hpp"
#include "run/faults.hpp"
#include "hilbench/bench/run_options.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/can_protocol/candump_log.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/plant_model/disturbances.hpp"
#include "hilbench/plant_model/plant.hpp"
#include "hilbench/plant_model/sensor_path.hpp"
#include "hilbench/plant_model/sensors.hpp"
#include "hilbench/plant_model/vehicle.hpp"
#include "report/report.hpp"

namespace hilbench::bench {

class RunLoop final : private can::FrameObserver {
public:
    enum class Outcome { kContinue, kStop, kInfrastructure };

    // log: bus.log, or nullptr for a run that keeps no outputs (a seed of a
    // statistical run): the frames are then counted only, and a controller
    // that restarts cannot be replayed its history.
    RunLoop(const Scenario& s, const plant::VehicleParameters& vp, const node::GainsFile& gains, can::Transport& raw,
            can::CandumpWriter* log, Report& report, const RunOptions& o);
    void prepare();
    // kStop: the run ends early for a reason the verdict reports (cause());
    // kInfrastructure: the bus failed (cause()).
    Outcome step(long k);
    // Sends what a fault still holds back and settles the counters.
    void finish();
    [[nodiscard]] const std::string& cause() const { return cause_; }
    [[nodiscard]] long steps() const { return n_steps_; }
    [[nodiscard]] std::uint64_t frames_tx() const { return logged_.frames_tx(); }
    [[nodiscard]] std::uint64_t frames_rx() const { return logged_.frames_rx(); }

private:
    struct References {
        double roll = 0, pitch = 0, yaw_rate = 0, roll_rate = 0, pitch_rate = 0, throttle = 0;  // rad, rad/s, ESC
    };
    void realtime_tick();
    void pace(double t);
    plant::Measurement sense(double t);
    [[nodiscard]] References references(double t) const;
    bool send_sensor_set(StepRequest& req, const plant::Measurement& meas, const References& ref);
    void send_flood();
    // Collects the step's answer; replays the history to a controller that
    // restarted meanwhile (pure lockstep, replay.hpp). False: the transport failed.
    bool collect(const StepRequest& req, StepAnswer& a);
    bool replay_to_restarted(const StepRequest& req, StepAnswer& a);
    void settle(const StepAnswer& a, double t);
    void record(double t, const References& ref, const plant::StepResult& r, const StepAnswer& a,
                const StepRequest& req, const plant::Measurement& meas);
    // signals.mcap's /events: the injected faults that start or end in [t, t + dt).
    void note_fault_edges(double t);
    // can::FrameObserver: a frame bus.log got, to signals.mcap's /can.
    void on_frame(std::int64_t timestamp_us, bool tx, const can::Frame& frame, bool error_frame) override;
    // summary.json's protocol block: the frames on the wire and the bus load.
    [[nodiscard]] ProtocolSummary protocol_summary() const;

    const Scenario& s_;
    const RunOptions& o_;
    Report& report_;
    RunRecord& rec_;
    can::CandumpWriter* log_;
    can::Transport& raw_;
    can::LoggedTransport logged_;
    FaultInjector bus_;
    std::unique_ptr<ExchangePolicy> policy_;
    AnswerCollector collector_;

    plant::Plant plant_;
    std::unique_ptr<DroneCanVehicle> dronecan_;  // protocol: dronecan
    long periods_stepped_ = 0;  // plant periods integrated (summary.json plant_solver)
    plant::DisturbanceGenerator dist_;
    plant::SensorPath path_;  // the vehicle's IMU, filters, estimator and transport delay
    plant::SensorModel sensors_;
    PlantFaultSchedule plant_faults_;
    SensorFaults sensor_faults_;
    FloodSource flood_;
    plant::Inputs in_;
    double hover_cmd_ = 0;
    double band_half_ = 1, esc_lo_ = 0, esc_hi_ = 1;  // the controller's mixer band around the throttle, ESC units

    can::Mode run_mode_ = can::Mode::kRun;
    int expected_frames_ = 3;
    int rotors_ = 6;  // the airframe's
    bool expects_dob_ = false;
    long n_steps_ = 0;
    bool realtime_ = false;
    std::chrono::nanoseconds period_{0};
    SteadyClock::time_point period_end_;
    double t_wall0_ = 0, next_progress_ = 0;
    int consecutive_ = 0;      // unanswered steps in a row (max_consecutive_lost)
    int silent_periods_ = 0;   // steps in a row with no frame at all from the controller (silence_limit_periods)
    double dhat_[3] = {0, 0, 0};
    std::uint8_t last_faults_ = 0;
    std::string cause_;
    telemetry::Recorder* telemetry_ = nullptr;  // signals.mcap, or none
    double t_now_ = 0;                          // the period in progress, simulated s
    double last_lateness_us_ = 0;               // realtime: this period's start against its schedule
    std::uint64_t misses_before_ = 0;           // rec_.deadline_misses when the period began
    bool sensed_channel_ = false;               // /sensors: the measurement can differ from the plant's state
};

// Wraps a signed angle into [-pi, pi] for the ATTITUDE frame's yaw.
double wrap_pi(double a);

}  // namespace hilbench::bench
