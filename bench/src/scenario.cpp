#include "hilbench/bench/scenario.hpp"

#include "run_name.hpp"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "hilbench/common/enum_table.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/config/config_error.hpp"
#include "hilbench/config/key_table.hpp"
#include "hilbench/plant_model/vehicle.hpp"

namespace hilbench::bench {
namespace {

using config::error_at;
using config::NumberSpec;
using config::read_integer;
using config::read_number;
using config::reject_unknown_keys;

constexpr double kDeg = std::numbers::pi / 180.0;

// The names of every enum a scenario file spells out: each table gives the
// parse, the print (to_string) and the "expected ..." list.
constexpr EnumName<Scenario::Control> kControlNames[] = {{Scenario::Control::kAttitude, "attitude"},
                                                         {Scenario::Control::kRate, "rate"},
                                                         {Scenario::Control::kRelayAutotune, "relay_autotune"}};
constexpr EnumName<Scenario::OnMissingAnswer> kOnMissingNames[] = {{Scenario::OnMissingAnswer::kWait, "wait"},
                                                                   {Scenario::OnMissingAnswer::kHold, "hold"}};
constexpr EnumName<Check::Axis> kAxisNames[] = {{Check::Axis::kRoll, "roll"},          {Check::Axis::kPitch, "pitch"},
                                                {Check::Axis::kYawRate, "yaw_rate"},   {Check::Axis::kAttitude, "attitude"},
                                                {Check::Axis::kRollRate, "roll_rate"}, {Check::Axis::kPitchRate, "pitch_rate"}};
constexpr EnumName<CanFault::Direction> kDirectionNames[] = {{CanFault::Direction::kBoth, "both"},
                                                             {CanFault::Direction::kToController, "to_controller"},
                                                             {CanFault::Direction::kToBench, "to_bench"}};
constexpr EnumName<CanFault::Kind> kCanFaultNames[] = {
    {CanFault::Kind::kDrop, "drop"},       {CanFault::Kind::kDuplicate, "duplicate"},
    {CanFault::Kind::kCorrupt, "corrupt"}, {CanFault::Kind::kDelay, "delay"},
    {CanFault::Kind::kReorder, "reorder"}, {CanFault::Kind::kSilence, "silence"},
    {CanFault::Kind::kForeignFlood, "foreign_flood"}};
constexpr EnumName<PlantFault::Kind> kPlantFaultNames[] = {
    {PlantFault::Kind::kRotorEfficiency, "rotor_efficiency"}, {PlantFault::Kind::kRotorFailure, "rotor_failure"},
    {PlantFault::Kind::kPayload, "payload"},                  {PlantFault::Kind::kSensorBias, "sensor_bias"},
    {PlantFault::Kind::kSensorNan, "sensor_nan"},             {PlantFault::Kind::kSensorFreeze, "sensor_freeze"}};
constexpr EnumName<plant::DisturbanceKind> kDisturbanceNames[] = {
    {plant::DisturbanceKind::kStep, "step"},
    {plant::DisturbanceKind::kRamp, "ramp"},
    {plant::DisturbanceKind::kSine, "sine"},
    {plant::DisturbanceKind::kOneMinusCosine, "one_minus_cosine"},
    {plant::DisturbanceKind::kDryden, "dryden"}};
constexpr EnumName<plant::DrydenForm> kDrydenFormNames[] = {{plant::DrydenForm::kLongitudinal, "longitudinal"},
                                                            {plant::DrydenForm::kTransverse, "transverse"}};
constexpr EnumName<bool> kExpectNames[] = {{true, "pass"}, {false, "fail"}};
// A disturbance's body axis, by name or by x/y/z: the index into the torque.
constexpr EnumName<int> kTorqueAxisNames[] = {{0, "roll"}, {1, "pitch"}, {2, "yaw"}, {0, "x"}, {1, "y"}, {2, "z"}};
// sensor_nan's signal: the index into the sensed (roll, pitch, yaw, p, q, r).
constexpr EnumName<int> kSignalNames[] = {{0, "roll"}, {1, "pitch"}, {2, "yaw"}, {3, "p"}, {4, "q"}, {5, "r"}};

// The keys of every mapping of a scenario file: the loader reads through
// these tables and `hilbench schema scenario` publishes them. `required`
// means required whatever the other keys say; a key that only some kinds
// need is read with required = true where they do (and its meaning says so).
using config::Key;
using config::KeyTable;
using config::ValueKind;
// A key's words, from its enum's table.
template <const auto& Table>
std::vector<std::string> words() {
    return enum_names(Table);
}
std::vector<std::string> vehicle_word() { return {"vehicle"}; }
std::vector<std::string> hover_word() { return {"hover"}; }
std::vector<std::string> controller_kind_words() {
    return {node::kind_name(node::ControllerKind::kSmcDobPid), node::kind_name(node::ControllerKind::kCascadePid)};
}
std::vector<std::string> check_kind_words();

constexpr Key kControllerKeys[] = {
    {"kind", ValueKind::kWord, "", 0, 0, true, 0, "the controller under test (must match the gains file's kind)",
     controller_kind_words},
    {"gains", ValueKind::kFile, "", 0, 0, true, 0, "its gains file (controller_under_test/gains/)"},
};
constexpr KeyTable kControllerTable = config::key_table("controller", kControllerKeys);
constexpr Key kAutotuneKeys[] = {
    {"beta", ValueKind::kNumber, "1", 0.01, 100, false, 4, "eq. (23)'s beta for the gains from the identified model"},
};
constexpr KeyTable kAutotuneTable = config::key_table("autotune", kAutotuneKeys);
constexpr Key kDroneCanKeys[] = {
    {"controller_node", ValueKind::kInteger, "node id", 1, 127, false, can::dronecan::kDefaultControllerNode, "the flight controller's node id"},
    {"esc_node_first", ValueKind::kInteger, "node id", 1, 122, false, can::dronecan::kDefaultEscNodeFirst, "ESC i (0-based) is this node id + i"},
    {"imu_node", ValueKind::kInteger, "node id", 1, 127, false, can::dronecan::kDefaultImuNode, "the node that publishes ahrs.RawIMU"},
    {"mag_node", ValueKind::kInteger, "node id", 1, 127, false, can::dronecan::kDefaultMagNode, "the node that publishes MagneticFieldStrength2"},
    {"baro_node", ValueKind::kInteger, "node id", 1, 127, false, can::dronecan::kDefaultBaroNode, "the node that publishes StaticPressure/Temperature"},
    {"gnss_node", ValueKind::kInteger, "node id", 1, 127, false, can::dronecan::kDefaultGnssNode, "the node that publishes gnss.Fix2"},
    {"esc_rotor", ValueKind::kNumbers, "1..n", 1, 12, false, 0,
     "the rotor (1..n, n the airframe's rotors) each RawCommand index drives; default 1, 2, ..., n", nullptr, nullptr,
     false},
    {"command_timeout_s", ValueKind::kNumber, "s", 0.001, 60, false, 0.2,
     "an ESC without RawCommand for this long stops its motor"},
    {"esc_status_rate_hz", ValueKind::kNumber, "Hz", 0, 1000, false, 20, "esc.Status per ESC (0: none)"},
    {"node_status_rate_hz", ValueKind::kNumber, "Hz", 0, 100, false, 1, "NodeStatus per simulated node (0: none)"},
    {"mag_rate_hz", ValueKind::kNumber, "Hz", 0, 1000, false, 50, "MagneticFieldStrength2 (0: none)"},
    {"baro_rate_hz", ValueKind::kNumber, "Hz", 0, 1000, false, 50, "StaticPressure (0: none)"},
    {"temperature_rate_hz", ValueKind::kNumber, "Hz", 0, 1000, false, 10, "StaticTemperature (0: none)"},
    {"gnss_rate_hz", ValueKind::kNumber, "Hz", 0, 100, false, 10, "gnss.Fix2 (0: none)"},
    {"battery_voltage_V", ValueKind::kNumber, "V", 1, 100, false, 22.2, "the battery's open-circuit voltage"},
    {"battery_resistance_ohm", ValueKind::kNumber, "ohm", 0, 10, false, 0.05, "the battery's internal resistance"},
    {"esc_efficiency", ValueKind::kNumber, "1", 0.05, 1, false, 0.7, "shaft power over electrical power"},
};
constexpr KeyTable kDroneCanTable = config::key_table("dronecan", kDroneCanKeys);
constexpr Key kReferenceKeys[] = {
    {"roll_deg", ValueKind::kSteps, "deg", -90, 90, false, 0, "roll reference steps [time_s, deg]"},
    {"pitch_deg", ValueKind::kSteps, "deg", -90, 90, false, 0, "pitch reference steps [time_s, deg]"},
    {"yaw_rate_dps", ValueKind::kSteps, "deg/s", -500, 500, false, 0, "yaw-rate reference steps [time_s, deg/s]"},
    {"throttle", ValueKind::kSteps, "ESC units", 0, 1, false, 0,
     "collective steps [time_s, ESC units], or hover (the default)", hover_word},
    {"limit_deg", ValueKind::kNumber, "deg", 0, 30, false, 15, "attitude references are limited to +-limit_deg"},
    {"roll_rate_dps", ValueKind::kSteps, "deg/s", -570, 570, false, 0, "control: rate: p* steps [time_s, deg/s]"},
    {"pitch_rate_dps", ValueKind::kSteps, "deg/s", -570, 570, false, 0, "control: rate: q* steps [time_s, deg/s]"},
};
constexpr KeyTable kReferenceTable = config::key_table("references", kReferenceKeys);
constexpr Key kDisturbanceKeys[] = {
    {"axis", ValueKind::kWord, "", 0, 0, true, 0, "the body axis the torque acts on", words<kTorqueAxisNames>},
    {"kind", ValueKind::kWord, "", 0, 0, true, 0, "the disturbance's shape", words<kDisturbanceNames>},
    {"start_s", ValueKind::kNumber, "s", 0, 1e6, false, 0, "when it starts"},
    {"end_s", ValueKind::kNumber, "s", 0, 1e6, false, 1e6, "when it ends"},
    {"amplitude_Nm", ValueKind::kNumber, "N*m", -10, 10, false, 0, "step, sine, one_minus_cosine: the amplitude"},
    {"rate_Nm_per_s", ValueKind::kNumber, "N*m/s", -10, 10, false, 0, "ramp: the slope"},
    {"frequency_hz", ValueKind::kNumber, "Hz", 0, 100, false, 0, "sine: the frequency"},
    {"phase_deg", ValueKind::kNumber, "deg", -360, 360, false, 0, "sine: the phase"},
    {"duration_s", ValueKind::kNumber, "s", 1e-3, 1e4, false, 0, "one_minus_cosine: the gust's length"},
    {"sigma_Nm", ValueKind::kNumberOrWord, "N*m, or vehicle", 0, 10, false, 0,
     "dryden: the torque's standard deviation, or vehicle (the vehicle file's turbulence_sigma_Nm)", vehicle_word},
    {"length_scale_m", ValueKind::kNumber, "m", 0.01, 1e4, false, 0, "dryden: the turbulence length scale"},
    {"airspeed_mps", ValueKind::kNumber, "m/s", 0.01, 100, false, 0, "dryden: the airspeed through it"},
    {"form", ValueKind::kWord, "", 0, 0, false, 0, "dryden: the spectrum's form (default longitudinal)",
     words<kDrydenFormNames>},
    {"seed", ValueKind::kInteger, "", 0, 4e9, false, 1, "dryden: the noise seed"},
};
constexpr KeyTable kDisturbanceTable = config::key_table("a disturbance", kDisturbanceKeys);
constexpr Key kPlantFaultKeys[] = {
    {"kind", ValueKind::kWord, "", 0, 0, true, 0, "what fails", words<kPlantFaultNames>},
    {"at_s", ValueKind::kNumber, "s", 0, 1e6, true, 0, "when it fails"},
    {"rotor", ValueKind::kInteger, "1..n", 1, 12, false, 0,
     "rotor_efficiency, rotor_failure: which rotor (1..n, n the airframe's rotors)"},
    {"efficiency", ValueKind::kNumber, "1", 0, 1, false, 0, "rotor_efficiency: the thrust fraction left"},
    {"mass_kg", ValueKind::kNumber, "kg", 0, 10, false, 0, "payload: the mass added"},
    {"offset_m", ValueKind::kVec3, "m", -1, 1, false, 0, "payload: its offset from the centre of mass"},
    {"angle_bias_deg", ValueKind::kVec3, "deg", -90, 90, false, 0, "sensor_bias: roll, pitch, yaw bias"},
    {"rate_bias_dps", ValueKind::kVec3, "deg/s", -1000, 1000, false, 0, "sensor_bias: p, q, r bias"},
    {"duration_s", ValueKind::kNumber, "s", 1e-6, 1e6, false, 1e6, "sensor_nan, sensor_freeze: how long"},
    {"signal", ValueKind::kWord, "", 0, 0, false, 0, "sensor_nan: which sensed signal", words<kSignalNames>},
};
constexpr KeyTable kPlantFaultTable = config::key_table("a fault", kPlantFaultKeys);
constexpr Key kSensorKeys[] = {
    {"angle_noise_deg", ValueKind::kNumber, "deg", 0, 30, false, 0, "white noise on the sensed angles (sd)"},
    {"rate_noise_dps", ValueKind::kNumber, "deg/s", 0, 300, false, 0, "white noise on the sensed rates (sd)"},
    {"angle_lsb_deg", ValueKind::kNumber, "deg", 0, 10, false, 0, "quantisation step of the sensed angles"},
    {"rate_lsb_dps", ValueKind::kNumber, "deg/s", 0, 100, false, 0, "quantisation step of the sensed rates"},
    {"seed", ValueKind::kInteger, "", 0, 4e9, false, 1, "the noise seed"},
};
constexpr KeyTable kSensorTable = config::key_table("sensors", kSensorKeys);
constexpr Key kCanFaultKeys[] = {
    {"kind", ValueKind::kWord, "", 0, 0, true, 0, "what the bus does to frames", words<kCanFaultNames>},
    {"start_s", ValueKind::kNumber, "s", 0, 1e6, true, 0, "when it starts"},
    {"end_s", ValueKind::kNumber, "s", 0, 1e6, true, 0, "when it ends"},
    {"probability", ValueKind::kNumber, "1", 0, 1, false, 1, "the share of frames it acts on"},
    {"bits", ValueKind::kInteger, "bits", 1, 8, false, 1, "corrupt: bits flipped a frame"},
    {"frames_per_period", ValueKind::kInteger, "frames", 0, 64, false, 8, "foreign_flood: frames a period"},
    {"direction", ValueKind::kWord, "", 0, 0, false, 0, "which frames (default both)", words<kDirectionNames>},
    {"seed", ValueKind::kInteger, "", 0, 4e9, false, 1, "the fault's own seed"},
    {"delay_s", ValueKind::kNumber, "s", 0, 1, false, 0.001, "delay: how long frames are held"},
    {"burst_frames", ValueKind::kInteger, "frames", 0, 1e6, false, 0, "drop: consecutive frames dropped a burst"},
};
constexpr KeyTable kCanFaultTable = config::key_table("a CAN fault", kCanFaultKeys);
constexpr Key kCheckKeys[] = {
    {"kind", ValueKind::kWord, "", 0, 0, true, 0, "what is checked", check_kind_words},
    {"name", ValueKind::kString, "", 0, 0, false, 0, "its name in the verdict table and junit.xml (default: kind)"},
    {"axis", ValueKind::kWord, "", 0, 0, false, 0, "the axis of a tracking check (default attitude)", words<kAxisNames>},
    {"max", ValueKind::kNumber, "the kind's unit", 0, 1e9, false, 0, "the value must be at most this"},
    {"min", ValueKind::kNumber, "the kind's unit", 0, 1e9, false, 0, "the value must be at least this"},
    {"window_s", ValueKind::kPair, "s", 0, 1e6, false, 0, "[start_s, end_s]: the rows the check looks at"},
    {"band_percent", ValueKind::kNumber, "percent", 0.1, 100, false, 5, "settling_time: the band around the step"},
    {"expect", ValueKind::kWord, "", 0, 0, false, 0, "pass (default) or fail: a check expected to fail",
     words<kExpectNames>},
};
constexpr KeyTable kCheckTable = config::key_table("a check", kCheckKeys);
constexpr Key kSeedsKeys[] = {
    {"first", ValueKind::kInteger, "", 0, 1e9, false, 1000, "run i sets key j to first + i + 1000003 j"},
    {"max_runs", ValueKind::kInteger, "runs", 1, 100000, false, 200, "the most runs; a check not settled by then is undecided"},
    {"batch", ValueKind::kInteger, "runs", 1, 100000, false, 20, "runs between looks at the pass counts"},
    {"keys", ValueKind::kStrings, "", 0, 0, true, 0,
     "the seeds varied: disturbances.N.seed (a dryden one), sensors.seed, can_faults.N.seed"},
};
constexpr KeyTable kSeedsTable = config::key_table("seeds", kSeedsKeys);
constexpr Key kRequireKeys[] = {
    {"pass_probability", ValueKind::kNumber, "1", 0.5, 0.9999, true, 0, "the probability each check must pass with"},
    {"confidence", ValueKind::kNumber, "1", 0.5, 0.9999, true, 0, "the confidence that is shown at"},
};
constexpr KeyTable kRequireTable = config::key_table("require", kRequireKeys);
constexpr Key kStatisticsKeys[] = {
    {"seeds", ValueKind::kMapping, "", 0, 0, true, 0, "which seeds vary, and how many runs", nullptr, &kSeedsTable},
    {"require", ValueKind::kMapping, "", 0, 0, true, 0, "the claim each check is judged by", nullptr, &kRequireTable},
    {"keep_failing_runs", ValueKind::kInteger, "runs", 0, 100000, false, 20,
     "failing runs whose signals.csv, bus.log and plots are kept (the worst run of each check always is)"},
};
constexpr KeyTable kStatisticsTable = config::key_table("statistics", kStatisticsKeys);
constexpr Key kScenarioKeys[] = {
    {"name", ValueKind::kString, "", 0, 0, true, 0, "1-64 characters from A-Z a-z 0-9 _ - . (the output folder's name)"},
    {"description", ValueKind::kString, "", 0, 0, false, 0, "what the scenario shows"},
    {"expect", ValueKind::kWord, "", 0, 0, false, 0, "pass (default) or fail", words<kExpectNames>},
    {"vehicle", ValueKind::kFile, "", 0, 0, true, 0, "the vehicle file (plant_model/vehicles/)"},
    {"controller", ValueKind::kMapping, "", 0, 0, true, 0, "the controller under test", nullptr, &kControllerTable},
    {"mode", ValueKind::kWord, "", 0, 0, false, 0, "lockstep (default) or realtime", words<kModeNames>},
    {"duration_s", ValueKind::kNumber, "s", 0.01, 86400, true, 0, "simulated time"},
    {"control_period_s", ValueKind::kNumber, "s", 1e-4, 0.1, false, 0.008, "must equal the gains file's dt_s"},
    {"answer_timeout_s", ValueKind::kNumber, "s", 1e-3, 60, false, 0.5, "on_missing_answer: hold: the wait a step"},
    {"silence_limit_periods", ValueKind::kInteger, "periods", 1, 1e6, false, 50,
     "periods without any frame from the controller that end the run"},
    {"references", ValueKind::kMapping, "", 0, 0, false, 0, "the reference profile", nullptr, &kReferenceTable},
    {"disturbances", ValueKind::kList, "", 0, 0, false, 0, "torque disturbances", nullptr, &kDisturbanceTable},
    {"faults", ValueKind::kList, "", 0, 0, false, 0, "plant and sensor faults", nullptr, &kPlantFaultTable},
    {"sensors", ValueKind::kMapping, "", 0, 0, false, 0, "the sensor model's noise", nullptr, &kSensorTable},
    {"can_faults", ValueKind::kList, "", 0, 0, false, 0, "bus faults", nullptr, &kCanFaultTable},
    {"checks", ValueKind::kList, "", 0, 0, true, 0, "the verdict's checks (at least one)", nullptr, &kCheckTable},
    {"control", ValueKind::kWord, "", 0, 0, false, 0, "attitude (default), rate or relay_autotune", words<kControlNames>},
    {"autotune", ValueKind::kMapping, "", 0, 0, false, 0, "control: relay_autotune: its settings", nullptr,
     &kAutotuneTable},
    {"on_missing_answer", ValueKind::kWord, "", 0, 0, false, 0, "lockstep: wait (default) or hold", words<kOnMissingNames>},
    {"silence_timeout_s", ValueKind::kNumber, "s", 0.1, 3600, false, 10,
     "on_missing_answer: wait: wall time without an answer that ends the run"},
    {"metrics_window_s", ValueKind::kPair, "s", 0, 1e6, false, 0, "[start_s, end_s] of the whole-run MSEs"},
    {"protocol", ValueKind::kWord, "", 0, 0, false, 0, "classic (default), fd or dronecan", words<kProtocolNames>},
    {"dronecan", ValueKind::kMapping, "", 0, 0, false, 0, "protocol: dronecan: the vehicle's nodes, ESCs and rates",
     nullptr, &kDroneCanTable},
    {"bitrate_bps", ValueKind::kNumber, "bit/s", 1e4, 1e6, false, 1e6, "nominal bit rate for the bus load"},
    {"data_bitrate_bps", ValueKind::kNumber, "bit/s", 1e5, 1.2e7, false, 5e6, "protocol: fd: the data phase's bit rate"},
    {"statistics", ValueKind::kMapping, "", 0, 0, false, 0,
     "fly once per seed and judge each check by its pass probability", nullptr, &kStatisticsTable},
};
constexpr KeyTable kScenarioTable = config::key_table("the scenario", kScenarioKeys);

using config::number_spec;
// A key that the mapping's kind makes required.
NumberSpec needed(const KeyTable& t, const char* key) {
    NumberSpec n = config::number_spec(t, key);
    n.required = true;
    return n;
}

// map[key] by one of the table's names; a missing optional key is `fallback`.
template <class E, std::size_t N>
E read_enum(const YAML::Node& map, const char* key, const EnumName<E> (&table)[N], std::optional<E> fallback,
            const std::string& file) {
    const std::string text = config::read_string(map, key, fallback ? enum_name(table, *fallback) : "", !fallback, file);
    if (const auto e = enum_parse(table, text)) return *e;
    throw error_at(map[key], file, key, enum_expected(table));
}

std::string dir_of(const std::string& path) {
    const auto slash = path.rfind('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
}

// A path from the scenario: relative to the scenario's folder, must be an
// existing regular file. Scenarios only name input files; nothing in them is
// executed or written.
std::string resolve_file(const YAML::Node& map, const char* key, const std::string& file) {
    const std::string p = config::read_string(map, key, "", true, file);
    if (p.empty() || p.find('\0') != std::string::npos) {
        throw error_at(map[key], file, key, "expected a path to an existing file");
    }
    const std::string full = p[0] == '/' ? p : dir_of(file) + "/" + p;
    struct stat st {};
    if (::stat(full.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) {
        throw error_at(map[key], file, key, "no such file: " + full);
    }
    return full;
}

std::vector<StepPoint> read_steps(const YAML::Node& map, const config::Key& k, double scale, const std::string& file) {
    const char* key = k.name;
    const char* unit = k.unit;
    const double lo = k.min, hi = k.max;
    std::vector<StepPoint> out;
    const YAML::Node n = map[key];
    if (!n) {
        return out;
    }
    if (!n.IsSequence()) {
        throw error_at(n, file, key, std::string("expected a list of [time_s, value_") + unit + "] pairs");
    }
    double last_t = -1;
    std::size_t i = 0;
    std::string tname, vname;
    out.reserve(n.size());
    // Iterators, not n[i] and n.size() per element: those walk the sequence
    // in yaml-cpp, which made loading quadratic in the number of points.
    for (auto it = n.begin(); it != n.end(); ++it, ++i) {
        const YAML::Node e = *it;
        if (!e.IsSequence() || e.size() != 2 || !e[0].IsScalar() || !e[1].IsScalar()) {
            throw error_at(e, file, key, std::string("expected a pair [time_s, value_") + unit + "]");
        }
        // Named after the list and the position, e.g. roll_deg[2].time_s
        // (the names are built once, reused). The elements are read where
        // they are: copying them into a new map would merge yaml-cpp's node
        // memory each time (quadratic).
        tname.assign(key).append("[").append(std::to_string(i)).append("].time_s");
        vname.assign(key).append("[").append(std::to_string(i)).append("].value");
        const double t = config::number_value(e[0], NumberSpec{tname.c_str(), "s", 0, 1e6, true, 0}, file);
        const double v = config::number_value(e[1], NumberSpec{vname.c_str(), unit, lo, hi, true, 0}, file);
        if (t <= last_t) {
            throw error_at(e, file, key, "times must increase");
        }
        last_t = t;
        out.push_back({t, v * scale});
    }
    return out;
}

plant::Vec3 read_vec3(const YAML::Node& map, const config::Key& k, double scale, const std::string& file) {
    const char* key = k.name;
    const double lo = k.min, hi = k.max;
    const YAML::Node n = map[key];
    if (!n) {
        return plant::Vec3::Zero();
    }
    if (!n.IsSequence() || n.size() != 3) {
        throw error_at(n, file, key, "expected a list of 3 numbers");
    }
    plant::Vec3 v;
    for (int i = 0; i < 3; ++i) {
        v(i) = config::number_value(n[i], NumberSpec{key, "", lo, hi, true, 0}, file) * scale;
    }
    return v;
}

// A dryden disturbance's sigma_Nm: vehicle flies the vehicle's own
// turbulence_sigma_Nm, which must then be stated.
void check_vehicle_sigma(const YAML::Node& root, const std::string& file, const Scenario& s,
                         const plant::VehicleParameters& vehicle) {
    if (!s.vehicle_sigma_disturbances.empty() && !(vehicle.turbulence_sigma_Nm > 0.0)) {
        const YAML::Node d = root["disturbances"][s.vehicle_sigma_disturbances.front()];
        throw error_at(d["sigma_Nm"], file, "sigma_Nm",
                       "is 'vehicle', but the vehicle file " + s.vehicle_path + " states no turbulence_sigma_Nm");
    }
}

void read_disturbances(const YAML::Node& root, const std::string& file, Scenario& s,
                       const plant::VehicleParameters& vehicle) {
    const YAML::Node list = root["disturbances"];
    if (!list) return;
    if (!list.IsSequence()) throw error_at(list, file, "disturbances", "expected a list");
    for (const auto& d : list) {
        reject_unknown_keys(d, kDisturbanceTable, file);
        plant::DisturbanceComponent c;
        const int axis = read_enum(d, "axis", kTorqueAxisNames, {}, file);
        c.kind = read_enum(d, "kind", kDisturbanceNames, {}, file);
        c.start_s = read_number(d, number_spec(kDisturbanceTable, "start_s"), file);
        c.end_s = read_number(d, number_spec(kDisturbanceTable, "end_s"), file);
        if (c.end_s < c.start_s) throw error_at(d, file, "end_s", "must be >= start_s");
        using DK = plant::DisturbanceKind;
        if (c.kind == DK::kStep || c.kind == DK::kSine || c.kind == DK::kOneMinusCosine) {
            c.amplitude_Nm = read_number(d, needed(kDisturbanceTable, "amplitude_Nm"), file);
        }
        switch (c.kind) {
            case DK::kStep: break;
            case DK::kRamp:
                c.rate_Nm_per_s = read_number(d, needed(kDisturbanceTable, "rate_Nm_per_s"), file);
                break;
            case DK::kSine:
                c.frequency_hz = read_number(d, needed(kDisturbanceTable, "frequency_hz"), file);
                c.phase_rad = read_number(d, number_spec(kDisturbanceTable, "phase_deg"), file) * kDeg;
                break;
            case DK::kOneMinusCosine:
                c.duration_s = read_number(d, needed(kDisturbanceTable, "duration_s"), file);
                break;
            case DK::kDryden:
                if (d["sigma_Nm"] && d["sigma_Nm"].IsScalar() && d["sigma_Nm"].Scalar() == "vehicle") {
                    s.vehicle_sigma_disturbances.push_back(s.disturbances.size());
                } else {
                    c.sigma_Nm = read_number(d, needed(kDisturbanceTable, "sigma_Nm"), file);
                }
                c.length_scale_m = read_number(d, needed(kDisturbanceTable, "length_scale_m"), file);
                c.airspeed_mps = read_number(d, needed(kDisturbanceTable, "airspeed_mps"), file);
                c.form = read_enum(d, "form", kDrydenFormNames, std::optional{plant::DrydenForm::kLongitudinal}, file);
                c.seed = static_cast<std::uint64_t>(read_integer(d, number_spec(kDisturbanceTable, "seed"), file));
                break;
        }
        s.disturbances.emplace_back(axis, c);
    }
    check_vehicle_sigma(root, file, s, vehicle);
}

void read_faults(const YAML::Node& root, const std::string& file, Scenario& s) {
    const YAML::Node list = root["faults"];
    if (!list) return;
    if (!list.IsSequence()) throw error_at(list, file, "faults", "expected a list");
    for (const auto& f : list) {
        reject_unknown_keys(f, kPlantFaultTable, file);
        PlantFault pf{};
        pf.kind = read_enum(f, "kind", kPlantFaultNames, {}, file);
        using PK = PlantFault::Kind;
        pf.at_s = read_number(f, number_spec(kPlantFaultTable, "at_s"), file);
        if (pf.at_s >= s.duration_s) {
            throw error_at(f["at_s"], file, "at_s", "the fault would start at or after the end of the run (duration_s " +
                                                        config::number_text(s.duration_s) + " s)");
        }
        switch (pf.kind) {
            case PK::kRotorEfficiency:
            case PK::kRotorFailure:
                pf.rotor = static_cast<int>(read_integer(f, needed(kPlantFaultTable, "rotor"), file)) - 1;
                if (pf.rotor >= s.rotors) {
                    throw error_at(f["rotor"], file, "rotor",
                                   "expected a rotor 1.." + std::to_string(s.rotors) + " (the vehicle's airframe has " +
                                       std::to_string(s.rotors) + ")");
                }
                if (pf.kind == PK::kRotorEfficiency) {
                    pf.efficiency = read_number(f, needed(kPlantFaultTable, "efficiency"), file);
                }
                break;
            case PK::kPayload:
                pf.mass_kg = read_number(f, needed(kPlantFaultTable, "mass_kg"), file);
                pf.offset_m = read_vec3(f, config::key_of(kPlantFaultTable, "offset_m"), 1.0, file);
                break;
            case PK::kSensorBias:
                pf.angle_bias_rad = read_vec3(f, config::key_of(kPlantFaultTable, "angle_bias_deg"), kDeg, file);
                pf.rate_bias_radps = read_vec3(f, config::key_of(kPlantFaultTable, "rate_bias_dps"), kDeg, file);
                break;
            case PK::kSensorNan:
            case PK::kSensorFreeze:
                pf.duration_s = read_number(f, number_spec(kPlantFaultTable, "duration_s"), file);
                if (pf.kind == PK::kSensorNan) pf.signal = read_enum(f, "signal", kSignalNames, {}, file);
                break;
        }
        if ((f["duration_s"] || f["signal"]) && pf.kind != PlantFault::Kind::kSensorNan &&
            pf.kind != PlantFault::Kind::kSensorFreeze) {
            throw error_at(f["duration_s"] ? f["duration_s"] : f["signal"], file, f["duration_s"] ? "duration_s" : "signal",
                           "only sensor_nan and sensor_freeze faults take this key");
        }
        s.plant_faults.push_back(pf);
    }
}

// expect: pass | fail (default pass).
bool read_pass_fail(const YAML::Node& map, const std::string& file) {
    return read_enum(map, "expect", kExpectNames, std::optional{true}, file);
}

bool safe_name(const std::string& n) {
    if (n.empty() || n.size() > 64 || n[0] == '.') return false;
    for (char c : n) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                        c == '-' || c == '.';
        if (!ok) return false;
    }
    return true;
}

void read_can_faults(const YAML::Node& root, const std::string& file, Scenario& s) {
    const YAML::Node list = root["can_faults"];
    if (!list) return;
    if (!list.IsSequence()) throw error_at(list, file, "can_faults", "expected a list");
    for (const auto& f : list) {
        reject_unknown_keys(f, kCanFaultTable, file);
        CanFault cf{};
        cf.kind = read_enum(f, "kind", kCanFaultNames, {}, file);
        cf.start_s = read_number(f, number_spec(kCanFaultTable, "start_s"), file);
        cf.end_s = read_number(f, number_spec(kCanFaultTable, "end_s"), file);
        if (cf.end_s < cf.start_s) throw error_at(f, file, "end_s", "must be >= start_s");
        if (cf.start_s >= s.duration_s) {
            throw error_at(f["start_s"], file, "start_s", "the fault would start at or after the end of the run (duration_s " +
                                                              config::number_text(s.duration_s) + " s)");
        }
        cf.probability = read_number(f, number_spec(kCanFaultTable, "probability"), file);
        cf.bits = static_cast<int>(read_integer(f, number_spec(kCanFaultTable, "bits"), file));
        cf.frames_per_period = static_cast<int>(read_integer(f, number_spec(kCanFaultTable, "frames_per_period"), file));
        cf.seed = static_cast<std::uint64_t>(read_integer(f, number_spec(kCanFaultTable, "seed"), file));
        cf.delay_s = read_number(f, number_spec(kCanFaultTable, "delay_s"), file);
        cf.burst_frames = static_cast<int>(read_integer(f, number_spec(kCanFaultTable, "burst_frames"), file));
        cf.direction = read_enum(f, "direction", kDirectionNames, std::optional{CanFault::Direction::kBoth}, file);
        if (cf.burst_frames > 0 && cf.kind != CanFault::Kind::kDrop) {
            throw error_at(f["burst_frames"], file, "burst_frames", "only a drop fault takes burst_frames");
        }
        s.can_faults.push_back(cf);
    }
}

Check::Axis read_axis(const YAML::Node& c, const std::string& file) {
    return read_enum(c, "axis", kAxisNames, std::optional{Check::Axis::kAttitude}, file);
}

// Each check kind, its unit and the largest limit it takes.
struct CheckKindInfo {
    const char* name;
    Check::Kind kind;
    const char* unit;
    double hi;
};
constexpr CheckKindInfo kCheckKinds[] = {
    {"motor_limit", Check::Kind::kMotorLimit, "ESC units", 1},
    {"mse", Check::Kind::kMse, "deg^2", 1e6},
    {"max_abs_error", Check::Kind::kMaxAbsError, "deg or deg/s", 1e4},
    {"overshoot", Check::Kind::kOvershoot, "percent", 1e4},
    {"settling_time", Check::Kind::kSettlingTime, "s", 1e4},
    {"steady_state_error", Check::Kind::kSteadyStateError, "deg or deg/s", 1e4},
    {"deadline_misses", Check::Kind::kDeadlineMisses, "periods", 1e9},
    {"consecutive_lost", Check::Kind::kConsecutiveLost, "periods", 1e9},
    {"latency_p99", Check::Kind::kLatencyP99, "us", 1e9},
    {"latency_p50", Check::Kind::kLatencyP50, "us", 1e9},
    {"fault_detected", Check::Kind::kFaultDetected, "periods", 1e6},
    {"autotune_completed", Check::Kind::kAutotuneCompleted, "s", 1e6},
    {"autotune_kp", Check::Kind::kAutotuneKp, "", 100},
    {"autotune_delay", Check::Kind::kAutotuneDelay, "s", 10},
    {"motor_ripple", Check::Kind::kMotorRipple, "ESC units", 1},
    {"motor_band_edge_fraction", Check::Kind::kMotorBandEdge, "", 1},
    {"bus_load", Check::Kind::kBusLoad, "percent", 1e4},
    {"rotor_speed_min", Check::Kind::kRotorSpeedMin, "rad/s", 1e5},
    {"esc_command_rate", Check::Kind::kEscCommandRate, "Hz", 1e5},
    {"command_timeouts", Check::Kind::kCommandTimeouts, "events", 1e9},
    {"node_health", Check::Kind::kNodeHealth, "0..3", 3},
};

// The checks that read what only a DroneCAN vehicle counts.
bool dronecan_only(Check::Kind k) {
    return k == Check::Kind::kEscCommandRate || k == Check::Kind::kCommandTimeouts || k == Check::Kind::kNodeHealth;
}

std::vector<std::string> check_kind_words() {
    std::vector<std::string> names;
    for (const auto& k : kCheckKinds) names.emplace_back(k.name);
    return names;
}

// The check's kind and its one bound: max (at most) or min (at least).
void read_kind_and_bound(const YAML::Node& c, const std::string& file, Check& ch) {
    const std::string kind = config::read_string(c, "kind", "", true, file);
    for (const auto& k : kCheckKinds) {
        if (kind != k.name) continue;
        ch.kind = k.kind;
        if (c["max"] && c["min"]) throw error_at(c["min"], file, "min", "give max or min, not both");
        ch.lower_bound = static_cast<bool>(c["min"]);
        ch.limit = read_number(c, NumberSpec{ch.lower_bound ? "min" : "max", k.unit, 0, k.hi, true, 0}, file);
        return;
    }
    std::string expected = "expected ";
    for (std::size_t i = 0; i < std::size(kCheckKinds); ++i) {
        expected += (i == 0 ? "" : i + 1 == std::size(kCheckKinds) ? " or " : ", ") + std::string(kCheckKinds[i].name);
    }
    throw error_at(c["kind"], file, "kind", expected);
}

void read_window(const YAML::Node& w, const std::string& file, const Scenario& s, Check& ch) {
    if (!w.IsSequence() || w.size() != 2) throw error_at(w, file, "window_s", "expected [start_s, end_s]");
    ch.window_start_s = config::number_value(w[0], NumberSpec{"window_s[0]", "s", 0, 1e6, true, 0}, file);
    ch.window_end_s = config::number_value(w[1], NumberSpec{"window_s[1]", "s", 0, 1e6, true, 0}, file);
    if (ch.window_end_s <= ch.window_start_s) throw error_at(w, file, "window_s", "end must follow start");
    // A window that opens after the run has ended would hold no sample, and
    // some checks would pass on nothing.
    if (ch.window_start_s >= s.duration_s) {
        throw error_at(w, file, "window_s", "starts at " + config::number_text(ch.window_start_s) +
                                                " s, at or after the end of the run (duration_s " +
                                                config::number_text(s.duration_s) + " s)");
    }
}

void read_checks(const YAML::Node& root, const std::string& file, Scenario& s) {
    const YAML::Node list = root["checks"];
    if (!list || !list.IsSequence() || list.size() == 0) {
        throw error_at(list ? list : root, file, "checks", "expected a non-empty list of checks");
    }
    for (const auto& c : list) {
        reject_unknown_keys(c, kCheckTable, file);
        Check ch{};
        read_kind_and_bound(c, file, ch);
        if (dronecan_only(ch.kind) && s.protocol != Scenario::Protocol::kDroneCan) {
            throw error_at(c["kind"], file, "kind",
                           config::read_string(c, "kind", "", true, file) + " needs protocol: dronecan (it reads what the "
                                                                             "DroneCAN vehicle counts)");
        }
        ch.name = config::read_string(c, "name", config::read_string(c, "kind", "", true, file), false, file);
        // Check names go into junit.xml and the verdict table as they are.
        if (const std::string p = config::printable_text_problem(ch.name); !p.empty()) {
            throw error_at(c["name"], file, "name", "a check name must be printable text: " + p);
        }
        ch.axis = read_axis(c, file);
        ch.expect_pass = read_pass_fail(c, file);
        if (const YAML::Node w = c["window_s"]) read_window(w, file, s, ch);
        ch.band_fraction = read_number(c, number_spec(kCheckTable, "band_percent"), file) / 100.0;
        s.checks.push_back(ch);
    }
}

void read_lockstep_policy(const YAML::Node& root, const std::string& path, Scenario& s) {
    s.on_missing_answer =
        read_enum(root, "on_missing_answer", kOnMissingNames, std::optional{Scenario::OnMissingAnswer::kWait}, path);
    const bool hold = s.on_missing_answer == Scenario::OnMissingAnswer::kHold;
    // Each timeout belongs to one policy: giving the other is a contradiction
    // the file should not carry silently.
    if (root["answer_timeout_s"] && !hold) {
        throw error_at(root["answer_timeout_s"], path, "answer_timeout_s",
                       "applies only with on_missing_answer: hold (a lockstep step waits for its answer by default)");
    }
    if (root["silence_timeout_s"] && hold) {
        throw error_at(root["silence_timeout_s"], path, "silence_timeout_s", "applies only with on_missing_answer: wait");
    }
    s.answer_timeout_s = read_number(root, number_spec(kScenarioTable, "answer_timeout_s"), path);
    s.silence_timeout_s = read_number(root, number_spec(kScenarioTable, "silence_timeout_s"), path);
}

void read_references(const YAML::Node& root, const std::string& path, Scenario& s) {
    const YAML::Node refs = root["references"];
    if (!refs) return;
    {
        reject_unknown_keys(refs, kReferenceTable, path);
        s.roll_ref = read_steps(refs, config::key_of(kReferenceTable, "roll_deg"), kDeg, path);
        s.pitch_ref = read_steps(refs, config::key_of(kReferenceTable, "pitch_deg"), kDeg, path);
        s.yaw_rate_ref = read_steps(refs, config::key_of(kReferenceTable, "yaw_rate_dps"), kDeg, path);
        // Rate references: within the DBC's +-10 rad/s; the controller limits them further.
        s.roll_rate_ref = read_steps(refs, config::key_of(kReferenceTable, "roll_rate_dps"), kDeg, path);
        s.pitch_rate_ref = read_steps(refs, config::key_of(kReferenceTable, "pitch_rate_dps"), kDeg, path);
        const bool has_att = refs["roll_deg"] || refs["pitch_deg"];
        const bool has_rate = refs["roll_rate_dps"] || refs["pitch_rate_dps"];
        if (has_rate && s.control != Scenario::Control::kRate) {
            throw error_at(refs[refs["roll_rate_dps"] ? "roll_rate_dps" : "pitch_rate_dps"], path, "roll_rate_dps",
                           "rate references need control: rate");
        }
        if (has_att && s.control == Scenario::Control::kRate) {
            throw error_at(refs[refs["roll_deg"] ? "roll_deg" : "pitch_deg"], path, "roll_deg",
                           "control: rate takes roll_rate_dps and pitch_rate_dps, not attitude references");
        }
        const YAML::Node thr = refs["throttle"];
        if (thr && thr.IsScalar() && thr.Scalar() == "hover") {
            s.throttle_hover = true;
        } else if (thr) {
            s.throttle_hover = false;
            s.throttle_ref = read_steps(refs, config::key_of(kReferenceTable, "throttle"), 1.0, path);
        }
        s.reference_limit_rad = read_number(refs, number_spec(kReferenceTable, "limit_deg"), path) * kDeg;
    }
}

void read_sensors(const YAML::Node& root, const std::string& path, Scenario& s) {
    if (const YAML::Node sn = root["sensors"]) {
        reject_unknown_keys(sn, kSensorTable, path);
        s.sensors.angle_noise_std_rad = read_number(sn, number_spec(kSensorTable, "angle_noise_deg"), path) * kDeg;
        s.sensors.rate_noise_std_radps = read_number(sn, number_spec(kSensorTable, "rate_noise_dps"), path) * kDeg;
        s.sensors.angle_lsb_rad = read_number(sn, number_spec(kSensorTable, "angle_lsb_deg"), path) * kDeg;
        s.sensors.rate_lsb_radps = read_number(sn, number_spec(kSensorTable, "rate_lsb_dps"), path) * kDeg;
        s.sensors.seed = static_cast<std::uint64_t>(read_integer(sn, number_spec(kSensorTable, "seed"), path));
    }
}

// One seed key: disturbances.N.seed (N a dryden disturbance), sensors.seed
// or can_faults.N.seed.
SeedKey read_seed_key(const YAML::Node& node, const std::string& file, const Scenario& s) {
    const std::string text = node.IsScalar() ? node.Scalar() : "";
    SeedKey k;
    k.text = text;
    const auto index_of = [&](const std::string& list, std::size_t size) {
        const std::string head = list + ".", tail = ".seed";
        if (text.size() <= head.size() + tail.size() || text.compare(0, head.size(), head) != 0 ||
            text.compare(text.size() - tail.size(), tail.size(), tail) != 0) {
            return false;
        }
        const std::string digits = text.substr(head.size(), text.size() - head.size() - tail.size());
        if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string::npos) return false;
        k.index = std::stoul(digits);
        if (k.index >= size) {
            throw error_at(node, file, "keys", text + ": the scenario has " + std::to_string(size) + " " + list);
        }
        return true;
    };
    if (text == "sensors.seed") {
        k.kind = SeedKey::Kind::kSensors;
    } else if (index_of("disturbances", s.disturbances.size())) {
        k.kind = SeedKey::Kind::kDisturbance;
        if (s.disturbances[k.index].second.kind != plant::DisturbanceKind::kDryden) {
            throw error_at(node, file, "keys", text + ": only a dryden disturbance has a seed");
        }
    } else if (index_of("can_faults", s.can_faults.size())) {
        k.kind = SeedKey::Kind::kCanFault;
    } else {
        throw error_at(node, file, "keys", "expected disturbances.N.seed, sensors.seed or can_faults.N.seed");
    }
    return k;
}

// Why a seed key's seed draws nothing in this scenario ("" when it draws
// something): a statistical run over such a key flies one run many times,
// and its pass-probability claim would rest on copies of one sample.
std::string seed_draws_nothing(const SeedKey& k, const Scenario& s, const plant::VehicleParameters& v) {
    switch (k.kind) {
        case SeedKey::Kind::kSensors: {
            const bool noise = s.sensors.angle_noise_std_rad > 0 || s.sensors.rate_noise_std_radps > 0;
            const bool vibration = v.imu_rate_hz > 0 && (v.vibration_gyro_radps > 0 || v.vibration_ripple_radps_per_cmd > 0);
            if (noise || vibration) return "";
            return "the scenario's sensors have no noise (sensors: angle_noise_deg and rate_noise_dps are 0 or absent) "
                   "and the vehicle's sensor path no rotor vibration, so the seed draws nothing";
        }
        case SeedKey::Kind::kDisturbance: {
            bool from_vehicle = false;
            for (const std::size_t i : s.vehicle_sigma_disturbances) from_vehicle = from_vehicle || i == k.index;
            const double sigma = from_vehicle ? v.turbulence_sigma_Nm : s.disturbances[k.index].second.sigma_Nm;
            if (sigma > 0) return "";
            return std::string("the dryden disturbance's sigma_Nm is 0") +
                   (from_vehicle ? " (the vehicle's turbulence_sigma_Nm)" : "") + ", so the seed draws nothing";
        }
        case SeedKey::Kind::kCanFault: {
            const CanFault& f = s.can_faults[k.index];
            const bool drawn_fraction = f.probability > 0 && f.probability < 1;
            switch (f.kind) {
                case CanFault::Kind::kDrop:
                    if (f.burst_frames == 0 && drawn_fraction) return "";
                    return f.burst_frames > 0 ? "a drop of a burst of frames draws nothing"
                                              : "a drop with probability 0 or 1 draws nothing";
                case CanFault::Kind::kDuplicate:
                case CanFault::Kind::kReorder:
                    if (drawn_fraction) return "";
                    return std::string("a ") + to_string(f.kind) + " with probability 0 or 1 draws nothing";
                case CanFault::Kind::kCorrupt:
                    if (f.probability > 0) return "";  // which bits flip is drawn
                    return "a corruption with probability 0 draws nothing";
                case CanFault::Kind::kDelay:
                case CanFault::Kind::kSilence:
                case CanFault::Kind::kForeignFlood:
                    return std::string("a ") + to_string(f.kind) + " fault is the same for every seed";
            }
        }
    }
    return "";
}

void read_statistics(const YAML::Node& root, const std::string& path, Scenario& s, const plant::VehicleParameters& v) {
    const YAML::Node st = root["statistics"];
    if (!st) return;
    if (!st.IsMap()) throw error_at(st, path, "statistics", "expected a mapping {seeds, require}");
    reject_unknown_keys(st, kStatisticsTable, path);
    Statistics out;
    const YAML::Node seeds = st["seeds"], req = st["require"];
    if (!seeds || !seeds.IsMap()) throw error_at(seeds ? seeds : st, path, "seeds", "expected {keys, first, max_runs, batch}");
    if (!req || !req.IsMap()) throw error_at(req ? req : st, path, "require", "expected {pass_probability, confidence}");
    reject_unknown_keys(seeds, kSeedsTable, path);
    reject_unknown_keys(req, kRequireTable, path);
    out.first_seed = read_integer(seeds, number_spec(kSeedsTable, "first"), path);
    out.max_runs = static_cast<long>(read_integer(seeds, number_spec(kSeedsTable, "max_runs"), path));
    out.batch = static_cast<long>(read_integer(seeds, number_spec(kSeedsTable, "batch"), path));
    if (out.batch > out.max_runs) throw error_at(seeds["batch"], path, "batch", "must be at most max_runs");
    const YAML::Node keys = seeds["keys"];
    if (!keys || !keys.IsSequence() || keys.size() == 0) {
        throw error_at(keys ? keys : seeds, path, "keys", "expected a non-empty list of seed keys");
    }
    for (const auto& k : keys) {
        out.keys.push_back(read_seed_key(k, path, s));
        if (const std::string why = seed_draws_nothing(out.keys.back(), s, v); !why.empty()) {
            throw error_at(k, path, "keys",
                           out.keys.back().text + " changes nothing in the run: " + why +
                               " (expected a key whose seed varies the run: sensor noise, a dryden disturbance with "
                               "sigma_Nm > 0, a CAN fault drawn with a probability)");
        }
        for (std::size_t j = 0; j + 1 < out.keys.size(); ++j) {
            if (out.keys[j].text == out.keys.back().text) throw error_at(k, path, "keys", out.keys[j].text + " is listed twice");
        }
    }
    out.pass_probability = read_number(req, number_spec(kRequireTable, "pass_probability"), path);
    out.confidence = read_number(req, number_spec(kRequireTable, "confidence"), path);
    out.keep_failing_runs = static_cast<long>(read_integer(st, number_spec(kStatisticsTable, "keep_failing_runs"), path));
    s.statistics = out;
}

}  // namespace

std::uint64_t run_seed(const Statistics& st, long run_index, std::size_t key) {
    return static_cast<std::uint64_t>(st.first_seed) + static_cast<std::uint64_t>(run_index) +
           kSeedKeyStride * static_cast<std::uint64_t>(key);
}

Scenario with_run_seeds(const Scenario& s, long run_index) {
    Scenario r = s;
    if (!s.statistics) return r;
    for (std::size_t j = 0; j < s.statistics->keys.size(); ++j) {
        const SeedKey& k = s.statistics->keys[j];
        const std::uint64_t seed = run_seed(*s.statistics, run_index, j);
        switch (k.kind) {
            case SeedKey::Kind::kDisturbance: r.disturbances[k.index].second.seed = seed; break;
            case SeedKey::Kind::kSensors: r.sensors.seed = seed; break;
            case SeedKey::Kind::kCanFault: r.can_faults[k.index].seed = seed; break;
        }
    }
    return r;
}

const char* to_string(Scenario::Mode m) { return enum_name(kModeNames, m); }
const char* to_string(Scenario::Protocol p) { return enum_name(kProtocolNames, p); }
const char* to_string(Scenario::Control c) { return enum_name(kControlNames, c); }
const char* to_string(Check::Axis a) { return enum_name(kAxisNames, a); }
const char* to_string(CanFault::Direction d) { return enum_name(kDirectionNames, d); }
const char* to_string(CanFault::Kind k) { return enum_name(kCanFaultNames, k); }
const char* to_string(PlantFault::Kind k) { return enum_name(kPlantFaultNames, k); }

double reference_at(const std::vector<StepPoint>& seq, double t) {
    // Times increase strictly (the loader checks): the last point at or
    // before t, by binary search, so a long recorded reference costs log n
    // per period.
    const auto it = std::upper_bound(seq.begin(), seq.end(), t + 1e-12,
                                     [](double x, const StepPoint& p) { return x < p.t_s; });
    return it == seq.begin() ? 0.0 : std::prev(it)->value;
}

std::string read_run_name(const YAML::Node& map, const char* key, const std::string& file) {
    const std::string name = config::read_string(map, key, "", true, file);
    // The name becomes part of the default output path: no separators, no
    // leading dot, so a file cannot steer where the bench writes.
    if (!safe_name(name)) {
        throw error_at(map[key], file, key, "expected 1-64 characters from A-Z a-z 0-9 _ - . , not starting with '.'");
    }
    return name;
}

// protocol, bitrate_bps and data_bitrate_bps.
static void read_protocol(const YAML::Node& root, const std::string& path, Scenario& s) {
    s.protocol = read_enum(root, "protocol", kProtocolNames, std::optional{Scenario::Protocol::kClassic}, path);
    s.bitrate_bps = read_number(root, number_spec(kScenarioTable, "bitrate_bps"), path);
    s.data_bitrate_bps = read_number(root, number_spec(kScenarioTable, "data_bitrate_bps"), path);
    if (root["data_bitrate_bps"] && s.protocol != Scenario::Protocol::kFd) {
        throw error_at(root["data_bitrate_bps"], path, "data_bitrate_bps", "only with protocol: fd (the CAN FD data phase)");
    }
    // One ESC per rotor; RawCommand index i drives rotor esc_rotor[i].
    const int n = s.rotors;
    s.dronecan.escs = n;
    for (int i = 0; i < n; ++i) s.dronecan.esc_rotor[static_cast<std::size_t>(i)] = i;
    const YAML::Node dc = root["dronecan"];
    if (!dc) return;
    if (s.protocol != Scenario::Protocol::kDroneCan) {
        throw error_at(dc, path, "dronecan", "only with protocol: dronecan");
    }
    if (!dc.IsMap()) throw error_at(dc, path, "dronecan", "expected a mapping");
    reject_unknown_keys(dc, kDroneCanTable, path);
    DroneCanSettings& d = s.dronecan;
    const auto node = [&](const char* key) { return static_cast<int>(read_integer(dc, number_spec(kDroneCanTable, key), path)); };
    d.controller_node = node("controller_node");
    d.esc_node_first = node("esc_node_first");
    d.imu_node = node("imu_node");
    d.mag_node = node("mag_node");
    d.baro_node = node("baro_node");
    d.gnss_node = node("gnss_node");
    const auto num = [&](const char* key) { return read_number(dc, number_spec(kDroneCanTable, key), path); };
    d.command_timeout_s = num("command_timeout_s");
    d.esc_status_rate_hz = num("esc_status_rate_hz");
    d.node_status_rate_hz = num("node_status_rate_hz");
    d.mag_rate_hz = num("mag_rate_hz");
    d.baro_rate_hz = num("baro_rate_hz");
    d.temperature_rate_hz = num("temperature_rate_hz");
    d.gnss_rate_hz = num("gnss_rate_hz");
    d.battery_voltage_V = num("battery_voltage_V");
    d.battery_resistance_ohm = num("battery_resistance_ohm");
    d.esc_efficiency = num("esc_efficiency");
    if (const YAML::Node m = dc["esc_rotor"]) {
        const std::string rotors = "1.." + std::to_string(n);
        if (!m.IsSequence() || m.size() != static_cast<std::size_t>(n)) {
            throw error_at(m, path, "esc_rotor",
                           "expected a list of the " + std::to_string(n) + " rotors " + rotors + " (the vehicle's airframe)");
        }
        std::array<bool, plant::kMaxRotors> seen{};
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
            const YAML::Node v = m[i];
            long long r = 0;
            try {
                r = v.as<long long>();
            } catch (const YAML::Exception&) {
                throw error_at(v, path, "esc_rotor", "expected a rotor number " + rotors);
            }
            if (r < 1 || r > n) throw error_at(v, path, "esc_rotor", "expected a rotor number " + rotors);
            if (seen[static_cast<std::size_t>(r - 1)]) {
                throw error_at(v, path, "esc_rotor", "expected each rotor once: rotor " + std::to_string(r) + " repeats");
            }
            seen[static_cast<std::size_t>(r - 1)] = true;
            d.esc_rotor[i] = static_cast<int>(r - 1);
        }
    }
    // Every simulated node and the controller need ids of their own.
    std::vector<std::pair<int, std::string>> ids = {{d.controller_node, "controller_node"}, {d.imu_node, "imu_node"},
                                                    {d.mag_node, "mag_node"},               {d.baro_node, "baro_node"},
                                                    {d.gnss_node, "gnss_node"}};
    for (int i = 0; i < n; ++i) ids.emplace_back(d.esc_node_first + i, "esc_node_first + " + std::to_string(i));
    for (std::size_t i = 0; i < ids.size(); ++i) {
        for (std::size_t j = i + 1; j < ids.size(); ++j) {
            if (ids[i].first == ids[j].first) {
                throw error_at(dc, path, "dronecan",
                               "expected distinct node ids: " + ids[i].second + " and " + ids[j].second + " are both " +
                                   std::to_string(ids[i].first));
            }
        }
    }
}

const config::KeyTable& scenario_keys() { return kScenarioTable; }

Scenario load_scenario(const std::string& path) { return load_scenario(path, ""); }

Scenario load_scenario(const std::string& path, const std::string& vehicle_path) {
    const YAML::Node root = config::load_yaml_file(path);
    if (!root.IsMap()) throw error_at(root, path, "", "expected a mapping at the top level");
    reject_unknown_keys(root, kScenarioTable, path);
    Scenario s;
    s.path = path;
    s.name = read_run_name(root, "name", path);
    s.description = config::read_string(root, "description", "", false, path);
    s.expect_pass = read_pass_fail(root, path);
    s.vehicle_path = resolve_file(root, "vehicle", path);
    if (!vehicle_path.empty()) s.vehicle_path = vehicle_path;
    const YAML::Node ctrl = root["controller"];
    if (!ctrl || !ctrl.IsMap()) throw error_at(ctrl ? ctrl : root, path, "controller", "expected {kind, gains}");
    reject_unknown_keys(ctrl, kControllerTable, path);
    s.controller_kind = config::read_string(ctrl, "kind", "", true, path);
    if (const auto kinds = controller_kind_words();
        std::find(kinds.begin(), kinds.end(), s.controller_kind) == kinds.end()) {
        throw error_at(ctrl["kind"], path, "kind", "expected " + kinds[0] + " or " + kinds[1]);
    }
    s.gains_path = resolve_file(ctrl, "gains", path);
    // The files the scenario names are validated too, before anything starts;
    // their own errors name their own file and line. The vehicle's airframe
    // sizes what is per rotor (faults, ESCs, motor frames).
    const plant::VehicleParameters vehicle = plant::load_vehicle(s.vehicle_path);
    s.rotors = vehicle.rotor_count();
    s.frame = vehicle.rotors.count > 0 ? "custom" : enum_name(airframe::kFrameNames, vehicle.frame);
    const airframe::Airframe af = vehicle.airframe();
    for (int i = 0; i < af.count; ++i) {
        const auto& r = af.rotors[i];
        s.rotor_positions_B_m.push_back({r.position_B_m[0], r.position_B_m[1], r.position_B_m[2]});
        s.rotor_spins.push_back(r.spin);
    }
    s.mode = read_enum(root, "mode", kModeNames, std::optional{Scenario::Mode::kLockstep}, path);
    read_protocol(root, path, s);
    s.control = read_enum(root, "control", kControlNames, std::optional{Scenario::Control::kAttitude}, path);
    if (s.protocol == Scenario::Protocol::kDroneCan && s.control == Scenario::Control::kRelayAutotune) {
        throw error_at(root["control"], path, "control",
                       "attitude or rate with protocol: dronecan (the relay test's report has no DroneCAN message)");
    }
    if (const YAML::Node at = root["autotune"]) {
        reject_unknown_keys(at, kAutotuneTable, path);
        s.autotune_beta = read_number(at, number_spec(kAutotuneTable, "beta"), path);
    }
    s.duration_s = read_number(root, number_spec(kScenarioTable, "duration_s"), path);
    s.dt_s = read_number(root, number_spec(kScenarioTable, "control_period_s"), path);
    read_lockstep_policy(root, path, s);
    s.silence_limit_periods =
        static_cast<int>(read_integer(root, number_spec(kScenarioTable, "silence_limit_periods"), path));

    read_references(root, path, s);
    read_sensors(root, path, s);
    const node::GainsFile gains = node::load_gains(s.gains_path);
    if (s.controller_kind != node::kind_name(gains.kind)) {
        throw error_at(ctrl["kind"], path, "kind",
                       "the gains file " + s.gains_path + " is for " + node::kind_name(gains.kind));
    }
    if (const int k = gains.common().model.mixer.rotor_count; k != s.rotors) {
        throw error_at(ctrl["gains"], path, "gains",
                       "the gains file " + s.gains_path + " allocates for " + std::to_string(k) +
                           " rotors, the vehicle's airframe has " + std::to_string(s.rotors) +
                           ": expected gains whose model describes the vehicle's airframe");
    }
    if (std::abs(gains.common().dt_s - s.dt_s) > 1e-12) {
        throw error_at(root["control_period_s"] ? root["control_period_s"] : root, path, "control_period_s",
                       "must equal the gains file's dt_s (" + std::to_string(gains.common().dt_s) + " s)");
    }
    read_disturbances(root, path, s, vehicle);
    read_faults(root, path, s);
    read_can_faults(root, path, s);
    read_checks(root, path, s);
    if (const YAML::Node w = root["metrics_window_s"]) {
        // The same rules as a check's window.
        Check probe{};
        read_window(w, path, s, probe);
        s.metrics_window_start_s = probe.window_start_s;
        s.metrics_window_end_s = probe.window_end_s;
    }
    read_statistics(root, path, s, vehicle);
    return s;
}

}  // namespace hilbench::bench
