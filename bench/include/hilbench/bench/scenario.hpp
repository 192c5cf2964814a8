#pragma once
// Scenario files (scenarios/*.yaml): what to fly, what to inject, what to
// check. Degrees appear only here, at the surface; the loader converts them
// to SI. Every key, unit, default and range: scenarios/README.md.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hilbench/can_protocol/dronecan.hpp"
#include "hilbench/common/enum_table.hpp"
#include "hilbench/config/key_table.hpp"

#include "hilbench/plant_model/disturbances.hpp"
#include "hilbench/plant_model/multirotor.hpp"
#include "hilbench/plant_model/sensors.hpp"

namespace hilbench::bench {

struct StepPoint {
    double t_s;
    double value;  // SI (rad, rad/s or ESC units)
};

struct PlantFault {
    enum class Kind { kRotorEfficiency, kRotorFailure, kPayload, kSensorBias, kSensorNan, kSensorFreeze } kind;
    double at_s = 0;
    double duration_s = 1e300;  // sensor_nan, sensor_freeze: how long (default: to the end)
    int signal = 0;             // sensor_nan: 0..5 = roll, pitch, yaw, p, q, r
    int rotor = 0;  // 0-based
    double efficiency = 1;
    double mass_kg = 0;
    plant::Vec3 offset_m = plant::Vec3::Zero();
    plant::Vec3 angle_bias_rad = plant::Vec3::Zero();
    plant::Vec3 rate_bias_radps = plant::Vec3::Zero();
    // True for the kinds that act on the measurement the controller is sent
    // rather than on the plant (a new kind must say which: no default).
    [[nodiscard]] constexpr bool touches_sensors() const {
        switch (kind) {
            case Kind::kSensorBias:
            case Kind::kSensorNan:
            case Kind::kSensorFreeze: return true;
            case Kind::kRotorEfficiency:
            case Kind::kRotorFailure:
            case Kind::kPayload: return false;
        }
        return false;
    }
};

struct CanFault {
    enum class Kind { kDrop, kDuplicate, kCorrupt, kDelay, kReorder, kSilence, kForeignFlood } kind;
    double start_s = 0;
    double end_s = 0;
    double probability = 1;   // per frame (drop, duplicate, corrupt, reorder)
    double delay_s = 0.001;   // delay: every frame held this long (wall clock) before delivery
    int burst_frames = 0;     // drop: when > 0, exactly this many consecutive frames from start_s are lost
    int bits = 1;             // corrupt: bits flipped per frame
    int frames_per_period = 0;  // foreign flood
    enum class Direction { kBoth, kToController, kToBench } direction = Direction::kBoth;
    std::uint64_t seed = 1;
};

struct Check {
    enum class Kind {
        kMotorLimit,      // max motor command never above `limit`
        kMse,             // eq. (24) over a window, deg^2
        kMaxAbsError,     // deg (attitude) or deg/s (yaw rate)
        kOvershoot,       // percent of the step size
        kSettlingTime,    // s, 2 % band... (see README)
        kSteadyStateError,
        kDeadlineMisses,  // lockstep: steps without an answer in time
        kConsecutiveLost, // most consecutive steps without an answer
        kLatencyP99,      // sensor-to-command latency, us
        kLatencyP50,      // its median, us (e.g. `min:` to see an injected delay)
        kFaultDetected,   // the controller raised a status fault within N periods of a CAN fault
        kAutotuneCompleted,  // the controller reported a finished relay identification within `limit` s
        kAutotuneKp,         // the identified Kp (eq. 22), dimensionless
        kAutotuneDelay,      // the identified delay d (eq. 22), s
        kMotorRipple,        // RMS of the period-to-period motor command change over the window, ESC units
        kMotorBandEdge,      // fraction of motor samples at the mixer's band edges over the window
        kBusLoad,            // the run's bus load, percent (summary.json protocol.bus_load_percent)
        kRotorSpeedMin,      // the lowest rotor speed over the window, rad/s (e.g. `max:` to see a spin-down)
        kEscCommandRate,     // protocol: dronecan: RawCommand transfers per second of simulated time, Hz
        kCommandTimeouts,    // protocol: dronecan: times an ESC stopped its motor for want of RawCommand
        kNodeHealth,         // protocol: dronecan: the worst NodeStatus health of the controller (0 OK .. 3 CRITICAL)
    } kind;
    std::string name;
    // The signal a check reads. kAttitude is roll and pitch together.
    enum class Axis { kRoll, kPitch, kYawRate, kRollRate, kPitchRate, kAttitude } axis = Axis::kAttitude;
    double limit = 0;               // in the check's unit: `max` (or `min` when lower_bound)
    bool lower_bound = false;       // min: the value must be at least `limit`
    double window_start_s = 0;
    double window_end_s = 1e18;
    double band_fraction = 0.05;    // settling band
    bool expect_pass = true;        // expect: pass | fail, what the scenario expects of this check
};

// A seed the statistics block varies: the seed of a dryden disturbance,
// of the sensor noise, or of a CAN fault.
struct SeedKey {
    enum class Kind { kDisturbance, kSensors, kCanFault } kind = Kind::kSensors;
    std::size_t index = 0;  // into disturbances or can_faults
    std::string text;       // as the file spells it: disturbances.0.seed
};

// statistics: the scenario is a random experiment. It is flown once per
// seed (run i sets key j to first_seed + i + 1000003 j, the sweeps' rule)
// and each check is judged by its pass count with the sequential rule of
// common/sequential.hpp (scenarios/README.md, "Statistical verdicts").
struct Statistics {
    long long first_seed = 1000;
    long max_runs = 200;
    long batch = 20;  // runs between looks
    std::vector<SeedKey> keys;
    double pass_probability = 0.95;  // what each check must pass with
    double confidence = 0.9;         // the confidence that is shown at
    long keep_failing_runs = 20;     // failing runs whose full outputs are kept (the worst runs always are)
};

// protocol: dronecan: the bench is the vehicle's ESCs (one per rotor) and its sensors
// on a DroneCAN bus (docs/dronecan.md). Node ids 1..127.
struct DroneCanSettings {
    int controller_node = can::dronecan::kDefaultControllerNode;  // the flight controller whose RawCommand the ESCs obey
    int esc_node_first = can::dronecan::kDefaultEscNodeFirst;    // ESC i (0-based) is node esc_node_first + i
    int imu_node = can::dronecan::kDefaultImuNode, mag_node = can::dronecan::kDefaultMagNode;
    int baro_node = can::dronecan::kDefaultBaroNode, gnss_node = can::dronecan::kDefaultGnssNode;
    // RawCommand.cmd[i] drives rotor esc_rotor[i] (0-based; the file's list
    // is 1-based), for the airframe's escs rotors.
    int escs = 6;
    std::array<int, plant::kMaxRotors> esc_rotor{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
    // An ESC that has had no RawCommand for this long stops its motor, s
    // (ArduPilot AP_Periph's ESC_CMD_TIMO default, 200 ms). Negative
    // commands stop the motor (the default of a non-reversible ESC).
    double command_timeout_s = 0.2;
    // Publication rates, Hz; 0: not published. RawIMU goes every control period.
    double esc_status_rate_hz = 20, node_status_rate_hz = 1;
    double mag_rate_hz = 50, baro_rate_hz = 50, temperature_rate_hz = 10, gnss_rate_hz = 10;
    // esc.Status's electrical figures: a battery of open-circuit voltage
    // battery_voltage_V behind battery_resistance_ohm feeds ESCs that turn
    // the rotor's shaft power k_m w^3 into current at esc_efficiency.
    double battery_voltage_V = 22.2;  // 6S LiPo, 3.7 V a cell
    double battery_resistance_ohm = 0.05;
    double esc_efficiency = 0.7;
};

struct Scenario {
    std::string path;  // the file it came from
    std::string name;
    std::string description;
    std::string vehicle_path;
    int rotors = 6;                 // the vehicle's airframe's rotor count
    std::string frame = "hex_plus";  // its named frame, or custom (an explicit rotor list)
    std::vector<std::array<double, 3>> rotor_positions_B_m;  // its rotors' hubs in B (FRD), m
    std::vector<int> rotor_spins;                            // +1 counter-clockwise seen from above
    // metrics_window_s: the window of summary.json's tracking MSEs (and so
    // of a sweep's), s; the whole run by default.
    double metrics_window_start_s = 0, metrics_window_end_s = 1e300;
    std::string controller_kind;  // smc_dob_pid | cascade_pid (node::kind_name of the gains file's kind)
    std::string gains_path;
    enum class Mode { kLockstep, kRealtime } mode = Mode::kLockstep;
    // classic: 8 classic frames per period (hilbench.dbc); fd: 2 CAN FD
    // frames, each a container of one direction's PDUs (hilbench_fd.dbc,
    // can_protocol/container.hpp). The bit rates are what summary.json's bus
    // load is computed at (the bench does not set the adapter's bit timing).
    // dronecan: the bench is a DroneCAN vehicle (DroneCanSettings).
    enum class Protocol { kClassic, kFd, kDroneCan } protocol = Protocol::kClassic;
    DroneCanSettings dronecan;
    double bitrate_bps = 1e6;       // nominal (arbitration) bit rate, bit/s
    double data_bitrate_bps = 5e6;  // CAN FD data phase, bit/s
    // What the controller is asked to do: attitude (outer + inner loop),
    // rate (inner loop alone on roll_rate/pitch_rate/yaw_rate references),
    // relay_autotune (the relay test of section 3.2 on roll).
    enum class Control { kAttitude, kRate, kRelayAutotune } control = Control::kAttitude;
    double autotune_beta = 4;  // eq. (23) performance parameter for the gains the bench derives
    double duration_s = 10;
    double dt_s = 0.008;
    // Lockstep: what a step does when the controller's answer is missing.
    // kWait (default): the plant never advances without the answer; steps go
    // unanswered only through the scenario's own can_faults, which the bench
    // knows at once. kHold: wait at most answer_timeout_s of wall time, then
    // hold the last commands and advance (a lossy free-running link).
    enum class OnMissingAnswer { kWait, kHold } on_missing_answer = OnMissingAnswer::kWait;
    double silence_timeout_s = 10;   // lockstep wait: wall time without the answer that ends the run
    double answer_timeout_s = 0.5;   // lockstep hold: per-step wait for the motor frames
    int silence_limit_periods = 50;  // consecutive unanswered steps that end the run
    std::vector<StepPoint> roll_ref, pitch_ref, yaw_rate_ref, throttle_ref;
    std::vector<StepPoint> roll_rate_ref, pitch_rate_ref;  // rad/s, control: rate
    bool throttle_hover = true;  // throttle from the vehicle's hover speed
    double reference_limit_rad = 0.2617993877991494;
    std::vector<std::pair<int, plant::DisturbanceComponent>> disturbances;  // axis, component
    // Indices into disturbances of the dryden ones whose sigma_Nm is
    // `vehicle`: they fly the vehicle file's turbulence_sigma_Nm (resolved
    // when the run's vehicle is loaded, so a calibration's candidate vehicle
    // brings its own).
    std::vector<std::size_t> vehicle_sigma_disturbances;
    plant::SensorParameters sensors;
    std::vector<PlantFault> plant_faults;
    std::vector<CanFault> can_faults;
    std::vector<Check> checks;
    bool expect_pass = true;  // expect: pass | fail
    std::optional<Statistics> statistics;
};

// Seed key j of a run gets the run's seed + kSeedKeyStride j: distinct
// streams for each key (statistics blocks, sweeps' monte_carlo, calibrate).
inline constexpr std::uint64_t kSeedKeyStride = 1'000'003;

// Run run_index's seeds (0-based) of the statistics block set in a copy.
Scenario with_run_seeds(const Scenario& s, long run_index);
// The seed key j gets in run run_index.
std::uint64_t run_seed(const Statistics& st, long run_index, std::size_t key);

// The scenario-file spellings, for outputs and messages.
// The keys of a scenario file, every mapping in it (its JSON Schema is made
// from them: `hilbench schema scenario`).
const config::KeyTable& scenario_keys();

// The names of the modes (the scenario's mode: and run --mode).
inline constexpr EnumName<Scenario::Mode> kModeNames[] = {{Scenario::Mode::kLockstep, "lockstep"},
                                                          {Scenario::Mode::kRealtime, "realtime"}};

// The names of the protocols: the scenario's protocol:, the node's
// --protocol, and summary.json's protocol.kind.
inline constexpr EnumName<Scenario::Protocol> kProtocolNames[] = {{Scenario::Protocol::kClassic, "classic"},
                                                                  {Scenario::Protocol::kFd, "fd"},
                                                                  {Scenario::Protocol::kDroneCan, "dronecan"}};

const char* to_string(Scenario::Mode m);
const char* to_string(Scenario::Protocol p);
const char* to_string(Scenario::Control c);
const char* to_string(Check::Axis a);
const char* to_string(CanFault::Direction d);
const char* to_string(CanFault::Kind k);
const char* to_string(PlantFault::Kind k);

// Loads and fully validates; throws config::ConfigError (file:line:column,
// key, expectation). Relative paths resolve against the scenario's folder;
// they must name existing regular files.
Scenario load_scenario(const std::string& path);
// The same with another vehicle file in place of the scenario's (`hilbench
// calibrate --vehicle`): every check that involves the vehicle uses it.
Scenario load_scenario(const std::string& path, const std::string& vehicle_path);

// The reference value at time t of a step sequence (held from each point on).
double reference_at(const std::vector<StepPoint>& seq, double t_s);

}  // namespace hilbench::bench
