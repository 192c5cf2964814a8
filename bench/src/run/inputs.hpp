#pragma once
// The vehicle and gains files a scenario names, loaded and cross-checked,
// and the controller host its options ask for.
#include <string>

#include "hilbench/bench/run_options.hpp"
#include "hilbench/bench/scenario.hpp"
#include "hilbench/controller_node/gains.hpp"
#include "hilbench/plant_model/vehicle.hpp"
#include "run/controller_host.hpp"

namespace hilbench::bench {

struct Inputs {
    plant::VehicleParameters vehicle;
    node::GainsFile gains;
};

// The files the scenario names, re-read and cross-checked; "" when usable.
std::string load_inputs(const Scenario& s, Inputs& in);

HostConfig host_config(const Scenario& s, const RunOptions& o, const Inputs& in);

}  // namespace hilbench::bench
