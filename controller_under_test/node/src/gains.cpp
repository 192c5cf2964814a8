#include "hilbench/controller_node/gains.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "hilbench/common/enum_table.hpp"
#include "hilbench/config/airframe_keys.hpp"
#include "hilbench/config/config_error.hpp"
#include "hilbench/config/file_memo.hpp"
#include "hilbench/config/key_table.hpp"
#include "hilbench/controller/mixer.hpp"

namespace hilbench::node {
namespace {

using config::NumberSpec;
using config::read_number;
using config::reject_unknown_keys;
using Scalar = controller::Scalar;
using config::Key;
using config::KeyTable;
using config::ValueKind;

// The keys of every mapping of a gains file: the loader reads through these
// tables and `hilbench schema gains` publishes them.
std::vector<std::string> smc_kind_word() { return {"smc_dob_pid"}; }
std::vector<std::string> cascade_kind_word() { return {"cascade_pid"}; }
constexpr EnumName<controller::DobVariant> kDobVariantNames[] = {{controller::DobVariant::kConsistent, "consistent"},
                                                                 {controller::DobVariant::kPaperEq17, "paper_eq17"}};
constexpr EnumName<bool> kNormalisedNames[] = {{false, "si"}, {true, "normalised"}};
std::vector<std::string> dob_variant_words() { return enum_names(kDobVariantNames); }
std::vector<std::string> gain_units_words() { return enum_names(kNormalisedNames); }

// map[key] by one of the table's names (default: the first).
template <class E, std::size_t N>
E read_word(const YAML::Node& map, const char* key, const EnumName<E> (&table)[N], const std::string& file) {
    const std::string text = config::read_string(map, key, table[0].name, false, file);
    if (const auto e = enum_parse(table, text)) return *e;
    throw config::error_at(map[key], file, key, enum_expected(table));
}

// The airframe as the controller's parameters (PX4's CA_ROTORn_PX/PY/KM):
// an explicit rotor's keys.
constexpr Key kRotorKeys[] = {
    {"position_B_m", ValueKind::kVec3, "m", -5.0, 5.0, true, 0,
     "the rotor hub in the body frame (FRD: x forward, y right, z down)"},
    {"spin", ValueKind::kWord, "", 0, 0, true, 0,
     "ccw: counter-clockwise seen from above (its drag yaws the body clockwise), cw: clockwise", config::spin_words},
    {"yaw_moment_arm_m", ValueKind::kNumber, "m", 1e-4, 1, false, 0, "this rotor's k_m/k_f; default the model's",
     nullptr, nullptr, false},
};
constexpr KeyTable kRotorTable = config::key_table("a rotor", kRotorKeys);

constexpr Key kModelKeys[] = {
    {"Ixx_kgm2", ValueKind::kNumber, "kg*m^2", 1e-5, 10, true, 0, "the controller's roll inertia (b = 1/I, eq. 8)"},
    {"Iyy_kgm2", ValueKind::kNumber, "kg*m^2", 1e-5, 10, true, 0, "the controller's pitch inertia"},
    {"Izz_kgm2", ValueKind::kNumber, "kg*m^2", 1e-5, 10, true, 0, "the controller's yaw inertia"},
    {"frame", ValueKind::kWord, "", 0, 0, false, 0,
     "the airframe the mixer allocates for, a named frame (common/airframe.hpp; default hex_plus, the paper's "
     "hexacopter, allocated by eqs. 4-6); not with rotors",
     config::frame_words, nullptr, false},
    {"rotors", ValueKind::kList, "", 0, 0, false, 0,
     "an explicit airframe (4 to 12 rotors), allocated by the pseudo-inverse of its effectiveness; not with frame",
     nullptr, &kRotorTable, false},
    {"arm_length_m", ValueKind::kNumber, "m", 0.03, 2, false, 0,
     "the named frame's arm length (required with frame, meaningless with rotors)", nullptr, nullptr, false},
    {"yaw_moment_arm_m", ValueKind::kNumber, "m", 1e-4, 1, true, 0, "rotor drag torque per thrust"},
    {"thrust_per_esc_N", ValueKind::kNumber, "N per ESC unit", 0.01, 1e4, true, 0, "the mixer's thrust per ESC unit"},
    {"u_max_N", ValueKind::kNumber, "N", 0.001, 1e3, true, 0, "the thrust a rotor may add or take for control"},
    {"esc_min", ValueKind::kNumber, "ESC units", 0, 1, false, 0, "the lowest command"},
    {"esc_max", ValueKind::kNumber, "ESC units", 0, 1, false, 1, "the highest command"},
};
constexpr KeyTable kModelTable = config::key_table("model", kModelKeys);
constexpr Key kPidKeys[] = {
    {"Kc", ValueKind::kNumber, "(output unit)/(error unit)", 0, 1e4, true, 0, "proportional gain"},
    {"tauI_s", ValueKind::kNumber, "s (0 = no integral)", 0, 1e4, true, 0, "integral time"},
    {"tauD_s", ValueKind::kNumber, "s", 0, 100, false, 0, "derivative time"},
    {"deriv_filter_N", ValueKind::kNumber, "1", 1, 1000, false, 10, "derivative filter ratio"},
    {"out_limit", ValueKind::kNumber, "rad/s (outer) or N*m (inner)", 1e-6, 1e6, false, 0,
     "output limit (default: rate_ref_limit_radps for the outer PID, 10 N*m for the inner ones)", nullptr, nullptr,
     false},
};
constexpr KeyTable kPidTable = config::key_table("a PID", kPidKeys);
constexpr Key kSmcAxisKeys[] = {
    {"K1", ValueKind::kNumber, "N*m", 0, 100, true, 0, "switching gain (eq. 11)"},
    {"K2", ValueKind::kNumber, "kg*m^2/s", 0, 1e3, true, 0, "observer gain (eqs. 14-17)"},
    {"boundary_layer_radps", ValueKind::kNumber, "rad/s (0 = sign(), paper)", 0, 100, false, 0,
     "a boundary layer in place of sign()"},
};
constexpr KeyTable kSmcAxisTable = config::key_table("an SMC axis", kSmcAxisKeys);
constexpr Key kSmcKeys[] = {
    {"roll", ValueKind::kMapping, "", 0, 0, true, 0, "the roll rate's SMC-DOB", nullptr, &kSmcAxisTable},
    {"pitch", ValueKind::kMapping, "", 0, 0, true, 0, "the pitch rate's SMC-DOB", nullptr, &kSmcAxisTable},
    {"yaw", ValueKind::kMapping, "", 0, 0, true, 0, "the yaw rate's SMC-DOB", nullptr, &kSmcAxisTable},
    {"dob_variant", ValueKind::kWord, "", 0, 0, false, 0,
     "consistent (default) or paper_eq17 (eq. 17 as printed; docs/controller.md)", dob_variant_words},
};
constexpr KeyTable kSmcTable = config::key_table("smc", kSmcKeys);
constexpr Key kFailsafeKeys[] = {
    {"hold_periods", ValueKind::kInteger, "periods", 0, 1000, false, 3, "periods the last command is held"},
    {"stale_periods", ValueKind::kInteger, "periods", 1, 1000, false, 3,
     "periods without a complete sensor set before the input is stale"},
};
constexpr KeyTable kFailsafeTable = config::key_table("failsafe", kFailsafeKeys);
constexpr Key kEstimatorKeys[] = {
    {"tilt_time_constant_s", ValueKind::kNumber, "s", 0.01, 100, false, 0.5,
     "the accelerometer's pull on roll and pitch against the gyro's integral"},
};
constexpr KeyTable kEstimatorTable = config::key_table("estimator", kEstimatorKeys);
#define HILBENCH_GAINS_COMMON_KEYS                                                                                   \
    {"description", ValueKind::kString, "", 0, 0, false, 0, "what the gains are"},                                \
        {"dt_s", ValueKind::kNumber, "s", 1e-4, 0.1, false, 0.008, "the control period"},                         \
        {"attitude_ref_limit_rad", ValueKind::kNumber, "rad", 0.0, 1.0, false, 0.2617993877991494,               \
         "attitude references are limited to +-this"},                                                            \
        {"rate_ref_limit_radps", ValueKind::kNumber, "rad/s", 0.01, 30, false, 3.0, "the outer loop's output limit"}, \
        {"model", ValueKind::kMapping, "", 0, 0, true, 0, "the controller's own vehicle model", nullptr, &kModelTable}, \
        {"failsafe", ValueKind::kMapping, "", 0, 0, false, 0, "the node's failsafe", nullptr, &kFailsafeTable},    \
        {"estimator", ValueKind::kMapping, "", 0, 0, false, 0,                                                    \
         "--protocol dronecan: the attitude estimate from RawIMU (docs/dronecan.md)", nullptr, &kEstimatorTable}, \
        {"gain_units", ValueKind::kWord, "", 0, 0, false, 0,                                                      \
         "si (default) or normalised (inner-loop gains as fractions of the reachable torque)", gain_units_words}
constexpr Key kSmcGainsKeys[] = {
    {"controller", ValueKind::kWord, "", 0, 0, true, 0, "the controller these gains are for", smc_kind_word},
    HILBENCH_GAINS_COMMON_KEYS,
    {"smc", ValueKind::kMapping, "", 0, 0, true, 0, "the inner loop (eqs. 8-18)", nullptr, &kSmcTable},
    {"outer_pid", ValueKind::kMapping, "", 0, 0, true, 0, "the outer loop (rad/s per rad)", nullptr, &kPidTable},
};
constexpr Key kCascadeGainsKeys[] = {
    {"controller", ValueKind::kWord, "", 0, 0, true, 0, "the controller these gains are for", cascade_kind_word},
    HILBENCH_GAINS_COMMON_KEYS,
    {"inner_pid", ValueKind::kMapping, "", 0, 0, true, 0, "roll and pitch rate PID (N*m per rad/s)", nullptr,
     &kPidTable},
    {"yaw_pid", ValueKind::kMapping, "", 0, 0, true, 0, "yaw rate PID (N*m per rad/s)", nullptr, &kPidTable},
    {"outer_pid", ValueKind::kMapping, "", 0, 0, true, 0, "the outer loop (rad/s per rad)", nullptr, &kPidTable},
};
#undef HILBENCH_GAINS_COMMON_KEYS
constexpr KeyTable kSmcGainsTable = config::key_table("the gains file", kSmcGainsKeys);
constexpr KeyTable kCascadeGainsTable = config::key_table("the gains file", kCascadeGainsKeys);

using config::number_spec;

YAML::Node require_map(const YAML::Node& parent, const char* key, const std::string& file) {
    const YAML::Node n = parent[key];
    if (!n) {
        throw config::error_at(parent, file, key, "missing required section; expected a mapping");
    }
    if (!n.IsMap()) {
        throw config::error_at(n, file, key, "expected a mapping");
    }
    return n;
}

// The mixer's airframe: frame (default hex_plus, the paper's allocation) with
// arm_length_m, or an explicit rotors list; checked as the vehicle file's
// (airframe::check: count, positions, the effectiveness's rank).
void read_airframe(const YAML::Node& m, const std::string& file, controller::MixerModel& mix) {
    config::reject_frame_with_rotors(m, file);
    airframe::Airframe a;
    const double d = mix.yaw_moment_arm_m;
    if (const YAML::Node rotors = m["rotors"]) {
        if (m["arm_length_m"]) {
            throw config::error_at(m["arm_length_m"], file, "arm_length_m",
                                   "means nothing with an explicit rotors list (the positions say it)");
        }
        NumberSpec km = number_spec(kRotorTable, "yaw_moment_arm_m");
        km.default_value = d;
        // Per newton of thrust: k_f = 1, k_m = the rotor's k_m/k_f.
        a = config::read_rotor_list(rotors, kRotorTable, file, [&](const YAML::Node& r, airframe::Rotor& out) {
            out.thrust_coeff_N_per_radps2 = 1.0;
            out.torque_coeff_Nm_per_radps2 = read_number(r, km, file);
        });
        mix.allocation = controller::Allocation::kPseudoInverse;
    } else {
        const airframe::Frame f = config::read_frame(m, file);
        if (!m["arm_length_m"]) {
            throw config::error_at(m, file, "arm_length_m", "missing: the named frame's arm length, m");
        }
        mix.arm_length_m = read_number(m, number_spec(kModelTable, "arm_length_m"), file);
        // Per newton of thrust (k_f = 1, k_m = d); the mixer needs no
        // coaxial spacing (thrust along -z_B has no moment from z).
        a = airframe::named(f, mix.arm_length_m, airframe::is_coaxial(f) ? 0.1 : 0.0, 1.0, d);
        mix.allocation = f == airframe::Frame::kHexPlus ? controller::Allocation::kPaperHexacopter
                                                        : controller::Allocation::kPseudoInverse;
    }
    config::require_flyable(a, m, file);
    mix.rotor_count = a.count;
    for (int i = 0; i < a.count; ++i) {
        mix.rotor[i].x_m = static_cast<Scalar>(a.rotors[i].position_B_m[0]);
        mix.rotor[i].y_m = static_cast<Scalar>(a.rotors[i].position_B_m[1]);
        mix.rotor[i].yaw_per_thrust_m = static_cast<Scalar>(a.rotors[i].spin * a.rotors[i].torque_coeff_Nm_per_radps2);
    }
}

void read_common(const YAML::Node& root, const std::string& file, controller::CommonConfig& c) {
    const KeyTable& t = kSmcGainsTable;  // the keys both kinds share
    c.dt_s = read_number(root, number_spec(t, "dt_s"), file);
    c.attitude_ref_limit_rad = read_number(root, number_spec(t, "attitude_ref_limit_rad"), file);
    c.rate_ref_limit_radps = read_number(root, number_spec(t, "rate_ref_limit_radps"), file);
    const YAML::Node m = require_map(root, "model", file);
    reject_unknown_keys(m, kModelTable, file);
    auto& v = c.model;
    v.Ixx_kgm2 = read_number(m, number_spec(kModelTable, "Ixx_kgm2"), file);
    v.Iyy_kgm2 = read_number(m, number_spec(kModelTable, "Iyy_kgm2"), file);
    v.Izz_kgm2 = read_number(m, number_spec(kModelTable, "Izz_kgm2"), file);
    v.mixer.yaw_moment_arm_m = read_number(m, number_spec(kModelTable, "yaw_moment_arm_m"), file);
    read_airframe(m, file, v.mixer);
    v.mixer.thrust_per_esc_N = read_number(m, number_spec(kModelTable, "thrust_per_esc_N"), file);
    v.mixer.u_max_N = read_number(m, number_spec(kModelTable, "u_max_N"), file);
    v.mixer.esc_min = read_number(m, number_spec(kModelTable, "esc_min"), file);
    v.mixer.esc_max = read_number(m, number_spec(kModelTable, "esc_max"), file);
    if (v.mixer.esc_min >= v.mixer.esc_max) {
        throw config::error_at(m, file, "esc_max", "must be greater than esc_min");
    }
}

controller::PidGains read_pid(const YAML::Node& parent, const char* key, const std::string& file, Scalar out_lim,
                              const char* out_unit) {
    const YAML::Node n = require_map(parent, key, file);
    reject_unknown_keys(n, kPidTable, file);
    controller::PidGains g;
    g.Kc = read_number(n, number_spec(kPidTable, "Kc"), file);
    g.tauI_s = read_number(n, number_spec(kPidTable, "tauI_s"), file);
    g.tauD_s = read_number(n, number_spec(kPidTable, "tauD_s"), file);
    g.deriv_filter_N = read_number(n, number_spec(kPidTable, "deriv_filter_N"), file);
    // The limit's default and unit are those of the loop the PID is in.
    NumberSpec out = number_spec(kPidTable, "out_limit");
    out.unit = out_unit;
    out.default_value = out_lim;
    const Scalar lim = read_number(n, out, file);
    g.out_min = -lim;
    g.out_max = lim;
    return g;
}

controller::SmcDobGains read_smc(const YAML::Node& parent, const char* key, const std::string& file,
                                 controller::DobVariant variant) {
    const YAML::Node n = require_map(parent, key, file);
    reject_unknown_keys(n, kSmcAxisTable, file);
    controller::SmcDobGains g;
    g.K1 = read_number(n, number_spec(kSmcAxisTable, "K1"), file);
    g.K2 = read_number(n, number_spec(kSmcAxisTable, "K2"), file);
    g.boundary_layer = read_number(n, number_spec(kSmcAxisTable, "boundary_layer_radps"), file);
    g.variant = variant;
    return g;
}

// gain_units: normalised. The paper gives its gains without
// units; this reading takes the inner loop's torque gains as fractions of the
// axis's reachable torque (Mixer::torque_limits at u_max: 2 sqrt(3) l u,
// 4 l u, 6 d u) and converts them to SI here, so that everything past the
// loader stays SI. K1 is a torque, and K2 b (the observer's bandwidth, 1/s)
// is kept, so both scale by the same factor. The cascade's inner PID has one
// gain set for roll and pitch; it takes roll's reach (pitch's is 15 % more).
// Outer-loop gains (rate reference per attitude error) have units either way.
void apply_normalised_reading(GainsFile& g) {
    controller::Mixer m;
    m.set_model(g.common().model.mixer);
    Scalar tau_max[3];
    m.torque_limits(g.common().model.mixer.u_max_N, tau_max);
    if (g.kind == ControllerKind::kSmcDobPid) {
        controller::SmcDobGains* axes[3] = {&g.smc.roll, &g.smc.pitch, &g.smc.yaw};
        for (int a = 0; a < 3; ++a) {
            axes[a]->K1 *= tau_max[a];
            axes[a]->K2 *= tau_max[a];
        }
    } else {
        g.pid.inner.Kc *= tau_max[0];
        g.pid.yaw.Kc *= tau_max[2];
    }
}

GainsFile parse(const YAML::Node& root, const std::string& file) {
    if (!root.IsMap()) {
        throw config::error_at(root, file, "", "expected a mapping at the top level");
    }
    GainsFile g;
    const std::string kind = config::read_string(root, "controller", "", true, file);
    if (kind == "smc_dob_pid") {
        g.kind = ControllerKind::kSmcDobPid;
        reject_unknown_keys(root, kSmcGainsTable, file);
        read_common(root, file, g.smc.common);
        const YAML::Node smc = require_map(root, "smc", file);
        reject_unknown_keys(smc, kSmcTable, file);
        const controller::DobVariant variant = read_word(smc, "dob_variant", kDobVariantNames, file);
        g.smc.roll = read_smc(smc, "roll", file, variant);
        g.smc.pitch = read_smc(smc, "pitch", file, variant);
        g.smc.yaw = read_smc(smc, "yaw", file, variant);
        g.smc.outer = read_pid(root, "outer_pid", file, g.smc.common.rate_ref_limit_radps, "rad/s");
    } else if (kind == "cascade_pid") {
        g.kind = ControllerKind::kCascadePid;
        reject_unknown_keys(root, kCascadeGainsTable, file);
        read_common(root, file, g.pid.common);
        g.pid.inner = read_pid(root, "inner_pid", file, 10, "N*m");
        g.pid.yaw = read_pid(root, "yaw_pid", file, 10, "N*m");
        g.pid.outer = read_pid(root, "outer_pid", file, g.pid.common.rate_ref_limit_radps, "rad/s");
    } else {
        throw config::error_at(root["controller"], file, "controller", "expected smc_dob_pid or cascade_pid, got '" +
                                                                           kind + "'");
    }
    if (const YAML::Node fs = root["failsafe"]) {
        reject_unknown_keys(fs, kFailsafeTable, file);
        g.failsafe.hold_periods = static_cast<std::uint16_t>(config::read_integer(fs, number_spec(kFailsafeTable, "hold_periods"), file));
        g.stale_periods = static_cast<int>(config::read_integer(fs, number_spec(kFailsafeTable, "stale_periods"), file));
    }
    if (const YAML::Node est = root["estimator"]) {
        reject_unknown_keys(est, kEstimatorTable, file);
        g.estimator.tilt_time_constant_s = config::read_number(est, number_spec(kEstimatorTable, "tilt_time_constant_s"), file);
    }
    g.failsafe.idle_esc = g.common().model.mixer.esc_min;
    const bool normalised = read_word(root, "gain_units", kNormalisedNames, file);
    if (normalised) apply_normalised_reading(g);
    g.gain_units = enum_name(kNormalisedNames, normalised);
    return g;
}

}  // namespace

const config::KeyTable& gains_keys(ControllerKind kind) {
    return kind == ControllerKind::kSmcDobPid ? kSmcGainsTable : kCascadeGainsTable;
}

GainsFile load_gains(const std::string& path) {
    // A run loads its gains twice (the scenario's check, then the run): parsed once per text.
    static config::FileMemo<GainsFile> memo;
    return memo.load(path, [](const YAML::Node& root, const std::string& p) { return parse(root, p); });
}

GainsFile load_gains_from_string(const std::string& text, const std::string& name) {
    // The same reader as a file's: syntax errors, an empty text and duplicate
    // keys are refused with the name and the place.
    return parse(config::load_yaml_text(text, name), name);
}

}  // namespace hilbench::node
