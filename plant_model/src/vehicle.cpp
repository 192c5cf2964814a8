#include "hilbench/plant_model/vehicle.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "hilbench/config/airframe_keys.hpp"
#include "hilbench/config/file_memo.hpp"

namespace hilbench::plant {
namespace {

struct Field {
    config::NumberSpec spec;
    double VehicleParameters::*member;
};

const VehicleParameters kDefaults{};

// Ranges bound what is physically meaningful for multirotors from ~0.2 kg to
// ~25 kg, so a unit slip (mm for m, g for kg) is caught rather than flown.
const std::vector<Field>& fields() {
    static const std::vector<Field> f = {
        {{"mass_kg", "kg", 0.05, 50.0, true, 0}, &VehicleParameters::mass_kg},
        {{"arm_length_m", "m", 0.03, 2.0, false, kDefaults.arm_length_m}, &VehicleParameters::arm_length_m},
        {{"coax_spacing_m", "m", 0.0, 1.0, false, 0.0}, &VehicleParameters::coax_spacing_m},
        {{"Ixx_kgm2", "kg*m^2", 1e-5, 10.0, true, 0}, &VehicleParameters::Ixx_kgm2},
        {{"Iyy_kgm2", "kg*m^2", 1e-5, 10.0, true, 0}, &VehicleParameters::Iyy_kgm2},
        {{"Izz_kgm2", "kg*m^2", 1e-5, 10.0, true, 0}, &VehicleParameters::Izz_kgm2},
        {{"Ixy_kgm2", "kg*m^2", -10.0, 10.0, false, 0.0}, &VehicleParameters::Ixy_kgm2},
        {{"Ixz_kgm2", "kg*m^2", -10.0, 10.0, false, 0.0}, &VehicleParameters::Ixz_kgm2},
        {{"Iyz_kgm2", "kg*m^2", -10.0, 10.0, false, 0.0}, &VehicleParameters::Iyz_kgm2},
        {{"thrust_coeff_N_per_radps2", "N/(rad/s)^2", 1e-9, 1e-2, true, 0},
         &VehicleParameters::thrust_coeff_N_per_radps2},
        {{"torque_coeff_Nm_per_radps2", "N*m/(rad/s)^2", 1e-12, 1e-3, true, 0},
         &VehicleParameters::torque_coeff_Nm_per_radps2},
        {{"motor_time_constant_s", "s", 1e-3, 1.0, true, 0}, &VehicleParameters::motor_time_constant_s},
        {{"esc_cmd_min", "ESC units", 0.0, 1.0, false, kDefaults.esc_cmd_min}, &VehicleParameters::esc_cmd_min},
        {{"esc_cmd_max", "ESC units", 0.0, 1.0, false, kDefaults.esc_cmd_max}, &VehicleParameters::esc_cmd_max},
        {{"esc_slew_per_s", "ESC units/s", 0.0, 1e6, false, 0.0}, &VehicleParameters::esc_slew_per_s},
        {{"rotor_speed_per_cmd_radps", "rad/s per ESC unit", 10.0, 1e5, true, 0},
         &VehicleParameters::rotor_speed_per_cmd_radps},
        {{"rotor_speed_limit_radps", "rad/s", 10.0, 1e5, true, 0}, &VehicleParameters::rotor_speed_limit_radps},
        {{"gravity_mps2", "m/s^2", 1.0, 30.0, false, kDefaults.gravity_mps2}, &VehicleParameters::gravity_mps2},
        {{"motor_time_constant_down_s", "s", 0.0, 1.0, false, 0.0}, &VehicleParameters::motor_time_constant_down_s},
        {{"esc_delay_s", "s", 0.0, 0.1, false, 0.0}, &VehicleParameters::esc_delay_s},
        {{"thrust_curve_quadratic_fraction", "", 0.0, 1.0, false, 1.0},
         &VehicleParameters::thrust_curve_quadratic_fraction},
        {{"battery_sag_at_full_cmd", "", 0.0, 0.5, false, 0.0}, &VehicleParameters::battery_sag_at_full_cmd},
        {{"imu_rate_hz", "Hz", 0.0, 100000.0, false, 0.0}, &VehicleParameters::imu_rate_hz},
        {{"gyro_lpf_cutoff_hz", "Hz", 0.0, 10000.0, false, 0.0}, &VehicleParameters::gyro_lpf_cutoff_hz},
        {{"attitude_lpf_cutoff_hz", "Hz", 0.0, 10000.0, false, 0.0}, &VehicleParameters::attitude_lpf_cutoff_hz},
        {{"attitude_path_lag_s", "s", 0.0, 1.0, false, 0.0}, &VehicleParameters::attitude_path_lag_s},
        {{"vibration_gyro_radps", "rad/s", 0.0, 10.0, false, 0.0}, &VehicleParameters::vibration_gyro_radps},
        {{"vibration_ripple_radps_per_cmd", "rad/s per ESC unit", 0.0, 100.0, false, 0.0},
         &VehicleParameters::vibration_ripple_radps_per_cmd},
        {{"turbulence_sigma_Nm", "N*m", 0.0, 10.0, false, 0.0}, &VehicleParameters::turbulence_sigma_Nm},
    };
    return f;
}

struct IntField {
    config::NumberSpec spec;
    int VehicleParameters::*member;
};

const std::vector<IntField>& int_fields() {
    static const std::vector<IntField> f = {
        {{"gyro_lpf_order", "", 1, 2, false, 2}, &VehicleParameters::gyro_lpf_order},
        {{"attitude_lpf_order", "", 1, 2, false, 1}, &VehicleParameters::attitude_lpf_order},
        {{"sensor_delay_samples", "IMU samples", 0, 64, false, 0}, &VehicleParameters::sensor_delay_samples},
    };
    return f;
}

// One rotor of an explicit `rotors:` list (config/airframe_keys.hpp); its
// k_f and k_m default to the vehicle's.
const config::Key kRotorKeys[] = {
    {"position_B_m", config::ValueKind::kVec3, "m", -5.0, 5.0, true, 0,
     "the rotor hub in the body frame (FRD: x forward, y right, z down)"},
    {"spin", config::ValueKind::kWord, "", 0, 0, true, 0,
     "ccw: counter-clockwise seen from above (its drag yaws the body clockwise), cw: clockwise", &config::spin_words},
    {"thrust_coeff_N_per_radps2", config::ValueKind::kNumber, "N/(rad/s)^2", 1e-9, 1e-2, false, 0,
     "this rotor's k_f; default the vehicle's", nullptr, nullptr, false},
    {"torque_coeff_Nm_per_radps2", config::ValueKind::kNumber, "N*m/(rad/s)^2", 1e-12, 1e-3, false, 0,
     "this rotor's k_m; default the vehicle's", nullptr, nullptr, false},
};
constexpr config::KeyTable kRotorTable = config::key_table("a rotor", kRotorKeys);

// The airframe's keys and its geometry, checked: a frame name, or an
// explicit list, not both; a coaxial frame's spacing; then the rotors'
// count, positions and effectiveness rank (airframe::check).
void parse_airframe(const YAML::Node& root, VehicleParameters& p, const std::string& file) {
    config::reject_frame_with_rotors(root, file);
    p.frame = config::read_frame(root, file);
    const YAML::Node frame = root["frame"];
    const YAML::Node rotors = root["rotors"];
    if (rotors) {
        config::NumberSpec kf = config::number_spec(kRotorTable, "thrust_coeff_N_per_radps2");
        kf.default_value = p.thrust_coeff_N_per_radps2;
        config::NumberSpec km = config::number_spec(kRotorTable, "torque_coeff_Nm_per_radps2");
        km.default_value = p.torque_coeff_Nm_per_radps2;
        p.rotors = config::read_rotor_list(rotors, kRotorTable, file, [&](const YAML::Node& r, airframe::Rotor& out) {
            out.thrust_coeff_N_per_radps2 = config::read_number(r, kf, file);
            out.torque_coeff_Nm_per_radps2 = config::read_number(r, km, file);
        });
        for (const char* k : {"arm_length_m", "coax_spacing_m"}) {
            if (root[k]) throw config::error_at(root[k], file, k, "means nothing with an explicit rotors list (the "
                                                                  "positions say it)");
        }
    } else if (airframe::is_coaxial(p.frame) && !(p.coax_spacing_m > 0.0)) {
        throw config::error_at(frame, file, "coax_spacing_m",
                               "is required by a coaxial frame: the vertical distance of an arm's two rotors, m");
    } else if (!airframe::is_coaxial(p.frame) && root["coax_spacing_m"]) {
        throw config::error_at(root["coax_spacing_m"], file, "coax_spacing_m", "needs a coaxial frame (octo_coax_x8 or y6)");
    }
    config::require_flyable(p.airframe(), root, file);
    const RotorVec w = p.hover_speeds_radps();
    for (int i = 0; i < p.rotor_count(); ++i) {
        if (!std::isfinite(w(i))) {
            throw config::error_at(rotors ? rotors[static_cast<std::size_t>(i)] : root, file, "rotors",
                                   "rotor " + std::to_string(i + 1) +
                                       " would need a negative thrust for a balanced hover: expected rotors around "
                                       "the centre of gravity");
        }
    }
}

VehicleParameters parse(const YAML::Node& root, const std::string& file) {
    std::vector<const char*> allowed{"name", "source", "frame", "rotors"};
    for (const auto& f : fields()) {
        allowed.push_back(f.spec.key);
    }
    for (const auto& f : int_fields()) {
        allowed.push_back(f.spec.key);
    }
    allowed.push_back(nullptr);
    config::reject_unknown_keys(root, allowed.data(), file, "the vehicle file");
    VehicleParameters p;
    p.name = config::read_string(root, "name", "", true, file);
    if (root["source"] && !root["source"].IsScalar() && !root["source"].IsSequence() && !root["source"].IsMap()) {
        throw config::error_at(root["source"], file, "source", "expected free text");
    }
    for (const auto& f : fields()) {
        p.*(f.member) = config::read_number(root, f.spec, file);
    }
    for (const auto& f : int_fields()) {
        p.*(f.member) = static_cast<int>(config::read_integer(root, f.spec, file));
    }
    parse_airframe(root, p, file);
    if (p.imu_rate_hz == 0.0) {
        // The sensor path's keys mean nothing without an IMU rate.
        for (const auto& [k, v] : {std::pair{"gyro_lpf_cutoff_hz", p.gyro_lpf_cutoff_hz},
                                   std::pair{"attitude_lpf_cutoff_hz", p.attitude_lpf_cutoff_hz},
                                   std::pair{"attitude_path_lag_s", p.attitude_path_lag_s},
                                   std::pair{"sensor_delay_samples", static_cast<double>(p.sensor_delay_samples)},
                                   std::pair{"vibration_gyro_radps", p.vibration_gyro_radps},
                                   std::pair{"vibration_ripple_radps_per_cmd", p.vibration_ripple_radps_per_cmd}}) {
            if (v != 0.0) {
                throw config::error_at(root[k], file, k, "needs imu_rate_hz > 0 (the sensor path runs at the IMU rate)");
            }
        }
    }
    // A filter's cutoff must lie below the IMU's Nyquist frequency.
    for (const auto& [key, hz] : {std::pair{"gyro_lpf_cutoff_hz", p.gyro_lpf_cutoff_hz},
                                  std::pair{"attitude_lpf_cutoff_hz", p.attitude_lpf_cutoff_hz}}) {
        if (hz > 0.0 && !(hz < 0.5 * p.imu_rate_hz)) {
            throw config::error_at(root[key], file, key, "must be below half of imu_rate_hz (the Nyquist frequency)");
        }
    }
    // Cross-field rules.
    if (p.esc_cmd_min >= p.esc_cmd_max) {
        throw config::error_at(root["esc_cmd_max"] ? root["esc_cmd_max"] : root, file, "esc_cmd_max",
                               "must be greater than esc_cmd_min");
    }
    const Mat3 J = p.inertia_kgm2();
    // A physical inertia tensor is positive definite and satisfies the
    // triangle inequalities on its principal moments.
    const double det1 = J(0, 0);
    const double det2 = J(0, 0) * J(1, 1) - J(0, 1) * J(1, 0);
    const double det3 = J.determinant();
    if (!(det1 > 0 && det2 > 0 && det3 > 0) || p.Ixx_kgm2 + p.Iyy_kgm2 < p.Izz_kgm2 ||
        p.Iyy_kgm2 + p.Izz_kgm2 < p.Ixx_kgm2 || p.Izz_kgm2 + p.Ixx_kgm2 < p.Iyy_kgm2) {
        throw config::error_at(root["Izz_kgm2"] ? root["Izz_kgm2"] : root, file, "Izz_kgm2",
                               "the inertia tensor is not physical (needs positive definiteness and "
                               "Ixx + Iyy >= Izz etc.)");
    }
    return p;
}

}  // namespace

const std::vector<config::NumberSpec>& vehicle_schema() {
    static const std::vector<config::NumberSpec> s = [] {
        std::vector<config::NumberSpec> v;
        for (const auto& f : fields()) {
            v.push_back(f.spec);
        }
        for (const auto& f : int_fields()) {
            v.push_back(f.spec);
        }
        return v;
    }();
    return s;
}

const config::KeyTable& vehicle_keys() {
    // From the same field lists the loader reads, so the schema cannot
    // name a key, range or default the loader does not.
    static const std::vector<config::Key> keys = [] {
        std::vector<config::Key> k;
        k.push_back({"name", config::ValueKind::kString, "", 0, 0, true, 0, "the vehicle's name"});
        k.push_back({"source", config::ValueKind::kText, "", 0, 0, false, 0,
                     "where the figures come from (free text, a list or a mapping)"});
        k.push_back({"frame", config::ValueKind::kWord, "", 0, 0, false, 0,
                     "a named airframe (common/airframe.hpp; default hex_plus, the paper's hexacopter), built from "
                     "arm_length_m; not with rotors",
                     &config::frame_words, nullptr, false});
        k.push_back({"rotors", config::ValueKind::kList, "", 0, 0, false, 0,
                     "an explicit airframe: 4 to 12 rotors, each its position and spin; not with frame", nullptr,
                     &kRotorTable, false});
        for (const auto& f : fields()) {
            k.push_back({f.spec.key, config::ValueKind::kNumber, f.spec.unit, f.spec.min, f.spec.max, f.spec.required,
                         f.spec.default_value, ""});
        }
        for (const auto& f : int_fields()) {
            k.push_back({f.spec.key, config::ValueKind::kInteger, f.spec.unit, f.spec.min, f.spec.max,
                         f.spec.required, f.spec.default_value, ""});
        }
        return k;
    }();
    static const config::KeyTable table{"the vehicle file", keys.data(), keys.size()};
    return table;
}

VehicleParameters load_vehicle(const std::string& path) {
    // A run loads its vehicle twice, a sweep once per run: parsed once per text.
    static config::FileMemo<VehicleParameters> memo;
    return memo.load(path, [](const YAML::Node& root, const std::string& p) { return parse(root, p); });
}

VehicleParameters load_vehicle_from_string(const std::string& text, const std::string& display_name) {
    // The same reader as a file's: syntax errors, an empty text and duplicate
    // keys are refused with the name and the place.
    return parse(config::load_yaml_text(text, display_name), display_name);
}

}  // namespace hilbench::plant
