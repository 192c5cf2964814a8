#pragma once
// A scenario's `name:` and a sweep's `sweep:` become part of output paths:
// both are read, and refused, by this one function (scenario.cpp).
#include <yaml-cpp/yaml.h>

#include <string>

namespace hilbench::bench {

// The string at map[key]: 1-64 characters from [A-Za-z0-9_.-], not starting
// with '.'; otherwise config::ConfigError at the key's position.
std::string read_run_name(const YAML::Node& map, const char* key, const std::string& file);

}  // namespace hilbench::bench
