#pragma once
// Reading a sweep file (its format: sweep_spec.hpp).
#include <string>

#include "hilbench/bench/sweep_spec.hpp"
#include "hilbench/config/key_table.hpp"

namespace hilbench::bench {

// Throws config::ConfigError (file:line:column, key, expectation).
Sweep load_sweep(const std::string& path);

// The keys of a sweep file (its JSON Schema: `hilbench schema sweep`).
const config::KeyTable& sweep_keys();

}  // namespace hilbench::bench
