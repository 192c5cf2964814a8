#include "hilbench/controller_node/gains.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "hilbench/config/config_error.hpp"
#include "hilbench/config/file_memo.hpp"
#include "hilbench/controller/mixer.hpp"

namespace hilbench::node {
namespace {

using config::NumberSpec;
using config::read_number;
using config::reject_unknown_keys;
using Scalar = controller::Scalar;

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

void read_common(const YAML::Node& root, const std::string& file, controller::CommonConfig& c) {
    c.dt_s = read_number(root, NumberSpec{"dt_s", "s", 1e-4, 0.1, false, 0.008}, file);
    c.attitude_ref_limit_rad =
        read_number(root, NumberSpec{"attitude_ref_limit_rad", "rad", 0.0, 1.0, false, 0.2617993877991494}, file);
    c.rate_ref_limit_radps = read_number(root, NumberSpec{"rate_ref_limit_radps", "rad/s", 0.01, 30, false, 3.0}, file);
    const YAML::Node m = require_map(root, "model", file);
    static const char* const keys[] = {"Ixx_kgm2", "Iyy_kgm2", "Izz_kgm2", "arm_length_m", "yaw_moment_arm_m",
                                       "thrust_per_esc_N", "u_max_N", "esc_min", "esc_max", nullptr};
    reject_unknown_keys(m, keys, file, "model");
    auto& v = c.model;
    v.Ixx_kgm2 = read_number(m, NumberSpec{"Ixx_kgm2", "kg*m^2", 1e-5, 10, true, 0}, file);
    v.Iyy_kgm2 = read_number(m, NumberSpec{"Iyy_kgm2", "kg*m^2", 1e-5, 10, true, 0}, file);
    v.Izz_kgm2 = read_number(m, NumberSpec{"Izz_kgm2", "kg*m^2", 1e-5, 10, true, 0}, file);
    v.mixer.arm_length_m = read_number(m, NumberSpec{"arm_length_m", "m", 0.03, 2, true, 0}, file);
    v.mixer.yaw_moment_arm_m = read_number(m, NumberSpec{"yaw_moment_arm_m", "m", 1e-4, 1, true, 0}, file);
    v.mixer.thrust_per_esc_N = read_number(m, NumberSpec{"thrust_per_esc_N", "N per ESC unit", 0.01, 1e4, true, 0}, file);
    v.mixer.u_max_N = read_number(m, NumberSpec{"u_max_N", "N", 0.001, 1e3, true, 0}, file);
    v.mixer.esc_min = read_number(m, NumberSpec{"esc_min", "ESC units", 0, 1, false, 0}, file);
    v.mixer.esc_max = read_number(m, NumberSpec{"esc_max", "ESC units", 0, 1, false, 1}, file);
    if (v.mixer.esc_min >= v.mixer.esc_max) {
        throw config::error_at(m, file, "esc_max", "must be greater than esc_min");
    }
}

controller::PidGains read_pid(const YAML::Node& parent, const char* key, const std::string& file, Scalar out_lim,
                              const char* out_unit) {
    const YAML::Node n = require_map(parent, key, file);
    static const char* const keys[] = {"Kc", "tauI_s", "tauD_s", "deriv_filter_N", "out_limit", nullptr};
    reject_unknown_keys(n, keys, file, key);
    controller::PidGains g;
    g.Kc = read_number(n, NumberSpec{"Kc", "(output unit)/(error unit)", 0, 1e4, true, 0}, file);
    g.tauI_s = read_number(n, NumberSpec{"tauI_s", "s (0 = no integral)", 0, 1e4, true, 0}, file);
    g.tauD_s = read_number(n, NumberSpec{"tauD_s", "s", 0, 100, false, 0}, file);
    g.deriv_filter_N = read_number(n, NumberSpec{"deriv_filter_N", "1", 1, 1000, false, 10}, file);
    const Scalar lim = read_number(n, NumberSpec{"out_limit", out_unit, 1e-6, 1e6, false, out_lim}, file);
    g.out_min = -lim;
    g.out_max = lim;
    return g;
}

controller::SmcDobGains read_smc(const YAML::Node& parent, const char* key, const std::string& file,
                                 controller::DobVariant variant) {
    const YAML::Node n = require_map(parent, key, file);
    static const char* const keys[] = {"K1", "K2", "boundary_layer_radps", nullptr};
    reject_unknown_keys(n, keys, file, key);
    controller::SmcDobGains g;
    g.K1 = read_number(n, NumberSpec{"K1", "N*m", 0, 100, true, 0}, file);
    g.K2 = read_number(n, NumberSpec{"K2", "kg*m^2/s", 0, 1e3, true, 0}, file);
    g.boundary_layer = read_number(n, NumberSpec{"boundary_layer_radps", "rad/s (0 = sign(), paper)", 0, 100, false, 0}, file);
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
        static const char* const keys[] = {"controller", "description", "dt_s", "attitude_ref_limit_rad",
                                           "rate_ref_limit_radps", "model", "smc", "outer_pid", "failsafe",
                                           "gain_units", nullptr};
        reject_unknown_keys(root, keys, file, "the gains file");
        read_common(root, file, g.smc.common);
        const YAML::Node smc = require_map(root, "smc", file);
        static const char* const smc_keys[] = {"roll", "pitch", "yaw", "dob_variant", nullptr};
        reject_unknown_keys(smc, smc_keys, file, "smc");
        const std::string var = config::read_string(smc, "dob_variant", "consistent", false, file);
        controller::DobVariant variant = controller::DobVariant::kConsistent;
        if (var == "paper_eq17") {
            variant = controller::DobVariant::kPaperEq17;
        } else if (var != "consistent") {
            throw config::error_at(smc["dob_variant"], file, "dob_variant", "expected consistent or paper_eq17");
        }
        g.smc.roll = read_smc(smc, "roll", file, variant);
        g.smc.pitch = read_smc(smc, "pitch", file, variant);
        g.smc.yaw = read_smc(smc, "yaw", file, variant);
        g.smc.outer = read_pid(root, "outer_pid", file, g.smc.common.rate_ref_limit_radps, "rad/s");
    } else if (kind == "cascade_pid") {
        g.kind = ControllerKind::kCascadePid;
        static const char* const keys[] = {"controller", "description", "dt_s", "attitude_ref_limit_rad",
                                           "rate_ref_limit_radps", "model", "inner_pid", "yaw_pid", "outer_pid",
                                           "failsafe", "gain_units", nullptr};
        reject_unknown_keys(root, keys, file, "the gains file");
        read_common(root, file, g.pid.common);
        g.pid.inner = read_pid(root, "inner_pid", file, 10, "N*m");
        g.pid.yaw = read_pid(root, "yaw_pid", file, 10, "N*m");
        g.pid.outer = read_pid(root, "outer_pid", file, g.pid.common.rate_ref_limit_radps, "rad/s");
    } else {
        throw config::error_at(root["controller"], file, "controller", "expected smc_dob_pid or cascade_pid, got '" +
                                                                           kind + "'");
    }
    if (const YAML::Node fs = root["failsafe"]) {
        static const char* const keys[] = {"hold_periods", "stale_periods", nullptr};
        reject_unknown_keys(fs, keys, file, "failsafe");
        const double hold = read_number(fs, NumberSpec{"hold_periods", "periods", 0, 1000, false, 3}, file);
        const double stale = read_number(fs, NumberSpec{"stale_periods", "periods", 1, 1000, false, 3}, file);
        if (hold != std::floor(hold) || stale != std::floor(stale)) {
            throw config::error_at(fs, file, "hold_periods", "expected whole numbers of periods");
        }
        g.failsafe.hold_periods = static_cast<std::uint16_t>(hold);
        g.stale_periods = static_cast<int>(stale);
    }
    g.failsafe.idle_esc = g.common().model.mixer.esc_min;
    const std::string units = config::read_string(root, "gain_units", "si", false, file);
    if (units == "normalised") {
        apply_normalised_reading(g);
    } else if (units != "si") {
        throw config::error_at(root["gain_units"], file, "gain_units",
                               "expected si or normalised (inner-loop gains as fractions of the reachable torque)");
    }
    g.gain_units = units;
    return g;
}

}  // namespace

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
