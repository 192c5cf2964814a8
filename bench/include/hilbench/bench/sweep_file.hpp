#pragma once
// Reading a sweep file (its format: sweep_spec.hpp).
#include <string>

#include "hilbench/bench/sweep_spec.hpp"

namespace hilbench::bench {

// Throws config::ConfigError (file:line:column, key, expectation).
Sweep load_sweep(const std::string& path);

}  // namespace hilbench::bench
