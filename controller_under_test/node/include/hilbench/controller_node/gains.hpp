#pragma once
// Gains files (controller_under_test/gains/*.yaml): which controller, its
// gains and its own vehicle model, SI once loaded (gain_units: normalised
// files are converted at load). Loaded with yaml-cpp; every error
// names file:line:column, the key and what was expected.
#include <string>

#include "hilbench/controller/cascade.hpp"
#include "hilbench/controller/failsafe.hpp"

namespace hilbench::node {

enum class ControllerKind { kSmcDobPid, kCascadePid };

struct GainsFile {
    ControllerKind kind = ControllerKind::kSmcDobPid;
    controller::SmcDobPidConfig smc;      // used when kind == kSmcDobPid
    controller::CascadePidConfig pid;     // used when kind == kCascadePid
    controller::FailsafeConfig failsafe;
    int stale_periods = 3;  // periods without a complete sensor set before "stale"
    // How the file's inner-loop gains were read: "si" as written, or
    // "normalised" (fractions of the reachable torque, converted to SI at load).
    std::string gain_units = "si";
    [[nodiscard]] const controller::CommonConfig& common() const {
        return kind == ControllerKind::kSmcDobPid ? smc.common : pid.common;
    }
};

GainsFile load_gains(const std::string& path);                        // throws config::ConfigError
GainsFile load_gains_from_string(const std::string& text, const std::string& name);
const char* kind_name(ControllerKind k);

}  // namespace hilbench::node
