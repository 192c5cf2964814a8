#pragma once
// Gains files (controller_under_test/gains/*.yaml): which controller, its
// gains and its own vehicle model, SI once loaded (gain_units: normalised
// files are converted at load). Loaded with yaml-cpp; every error
// names file:line:column, the key and what was expected.
#include <string>

#include "hilbench/config/key_table.hpp"

#include "hilbench/controller/attitude_estimator.hpp"
#include "hilbench/controller_binding/binding.hpp"

namespace hilbench::node {

using binding::ControllerKind;
using binding::kind_name;

// The binding's configuration, plus what only the file knows.
struct GainsFile : binding::BindingConfig {
    // How the file's inner-loop gains were read: "si" as written, or
    // "normalised" (fractions of the reachable torque, converted to SI at load).
    std::string gain_units = "si";
    // --protocol dronecan: the node's attitude estimate from RawIMU.
    controller::AttitudeEstimatorConfig estimator;
};

GainsFile load_gains(const std::string& path);                        // throws config::ConfigError
// The keys of a gains file of each kind (its JSON Schema: `hilbench schema gains`).
const config::KeyTable& gains_keys(ControllerKind kind);
GainsFile load_gains_from_string(const std::string& text, const std::string& name);

}  // namespace hilbench::node
