// libFuzzer harnesses for the three YAML loaders, on arbitrary text:
//   HILBENCH_FUZZ_TARGET=1 vehicle file, 2 gains file, 3 scenario file.
// The only acceptable outcomes are a loaded file or a config::ConfigError
// that names a line (or 0 for a whole-file problem) and a key. Any other
// exception, a crash, a hang or a NaN in a loaded file is a finding.
// The scenario loader reads from a file: each input is written to
// WORK/a/b/scenario.yaml, where WORK holds links to the source tree's
// plant_model/ and controller_under_test/, so the shipped scenarios'
// relative paths (../../plant_model/...) resolve as they do in scenarios/*/.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "hilbench/config/config_error.hpp"

#ifndef HILBENCH_FUZZ_TARGET
#error "define HILBENCH_FUZZ_TARGET"
#endif
// Each harness links only the library it fuzzes.
#if HILBENCH_FUZZ_TARGET == 1
#include "hilbench/plant_model/vehicle.hpp"
#elif HILBENCH_FUZZ_TARGET == 2
#include "hilbench/controller_node/gains.hpp"
#else
#include "hilbench/bench/scenario.hpp"
#endif

namespace {

namespace fs = std::filesystem;

#if HILBENCH_FUZZ_TARGET == 3
std::string scenario_path() {
    static const std::string path = [] {
        const fs::path work = fs::temp_directory_path() / ("hilbench-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(work / "a" / "b");
        for (const char* d : {"plant_model", "controller_under_test"}) {
            std::error_code ec;
            fs::create_directory_symlink(fs::path(HILBENCH_SOURCE_DIR) / d, work / d, ec);
        }
        return (work / "a" / "b" / "scenario.yaml").string();
    }();
    return path;
}
#endif

void check_error(const hilbench::config::ConfigError& e) {
    if (e.line() < 0 || e.column() < 0) __builtin_trap();
    if (std::string(e.what()).empty()) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
#if HILBENCH_FUZZ_TARGET == 1
        const auto v = hilbench::plant::load_vehicle_from_string(text, "fuzz.yaml");
        // A loaded vehicle trims: every rotor of its airframe has a finite,
        // positive hover speed (the loader refuses any other).
        if (!std::isfinite(v.mass_kg) || v.rotor_count() < 4 || v.rotor_count() > 12) __builtin_trap();
        const auto w = v.hover_speeds_radps();
        for (int i = 0; i < v.rotor_count(); ++i) {
            if (!(std::isfinite(w(i)) && w(i) > 0)) __builtin_trap();
        }
#elif HILBENCH_FUZZ_TARGET == 2
        const auto g = hilbench::node::load_gains_from_string(text, "fuzz.yaml");
        if (!std::isfinite(g.common().dt_s) || g.common().dt_s <= 0) __builtin_trap();
#else
        const std::string path = scenario_path();
        std::FILE* f = std::fopen(path.c_str(), "wb");
        if (f == nullptr) return 0;
        std::fwrite(data, 1, size, f);
        std::fclose(f);
        const auto s = hilbench::bench::load_scenario(path);
        if (!std::isfinite(s.duration_s) || !std::isfinite(s.dt_s) || s.dt_s <= 0) __builtin_trap();
#endif
    } catch (const hilbench::config::ConfigError& e) {
        check_error(e);
    }
    // Anything else propagates: libFuzzer reports an uncaught exception as a crash.
    return 0;
}
