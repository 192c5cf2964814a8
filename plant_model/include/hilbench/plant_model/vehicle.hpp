#pragma once
// Loading VehicleParameters from YAML (plant_model/vehicles/*.yaml).
#include <string>
#include <vector>

#include "hilbench/config/config_error.hpp"
#include "hilbench/config/key_table.hpp"
#include "hilbench/plant_model/multirotor.hpp"

namespace hilbench::plant {

// The schema: every numeric field with its unit, range and default.
const std::vector<config::NumberSpec>& vehicle_schema();
// The vehicle file's keys as a table (its JSON Schema: `hilbench schema vehicle`).
const config::KeyTable& vehicle_keys();

// Loads and validates a vehicle file. Throws config::ConfigError naming
// file:line:column, the key and what was expected.
VehicleParameters load_vehicle(const std::string& path);
VehicleParameters load_vehicle_from_string(const std::string& yaml_text, const std::string& display_name);

}  // namespace hilbench::plant
