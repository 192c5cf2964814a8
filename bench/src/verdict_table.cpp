// The verdict table printed at the end of a run, read back from summary.json
// so that what is printed is exactly what was recorded.
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hilbench/bench/runner.hpp"

namespace hilbench::bench {

void print_verdict(const Scenario& s, const RunOptions& o, const RunResult& r) {
    std::ifstream in(o.out_dir + "/summary.json");
    if (!in) {
        std::printf("\nscenario %s: %s (exit %d), no outputs written\n", s.name.c_str(), r.cause.c_str(), r.exit_code);
        return;
    }
    nlohmann::json j;
    if (in) {
        try {
            in >> j;
        } catch (const nlohmann::json::exception&) {
        }
    }
    std::printf("\nscenario %s (%s, %s)\n", s.name.c_str(), s.controller_kind.c_str(), o.iface.c_str());
    if (j.contains("checks")) {
        std::printf("  %-28s %-7s %14s %14s  %s\n", "check", "result", "value", "limit", "unit");
        for (const auto& c : j["checks"]) {
            const bool exp = c.value("as_expected", false);
            const bool passed = c.value("passed", false);
            std::printf("  %-28s %-7s %14.4g %14.4g  %s%s\n", c.value("name", "").c_str(),
                        exp ? (passed ? "pass" : "fail*") : (passed ? "PASS!" : "FAIL"), c.value("value", 0.0),
                        c.value("limit", 0.0), c.value("unit", "").c_str(),
                        exp && !passed ? "  (expected to fail)" : "");
        }
    }
    if (j.contains("metrics")) {
        const auto& m = j["metrics"];
        std::printf("  MSE roll/pitch/attitude: %.4f / %.4f / %.4f deg^2; max motor %.3f; %llu cycles, %llu deadline misses\n",
                    m["mse_deg2"].value("roll", 0.0), m["mse_deg2"].value("pitch", 0.0),
                    m["mse_deg2"].value("attitude", 0.0), m.value("max_motor_cmd", 0.0),
                    static_cast<unsigned long long>(m.value("cycles", 0)),
                    static_cast<unsigned long long>(m.value("deadline_misses", 0)));
        std::printf("  frames tx/rx %llu/%llu; latency p50/p99/max %.0f/%.0f/%.0f us; %.1f s simulated in %.1f s (%.1fx)\n",
                    static_cast<unsigned long long>(m.value("frames_tx", 0)),
                    static_cast<unsigned long long>(m.value("frames_rx", 0)), m["latency_us"].value("p50", 0.0),
                    m["latency_us"].value("p99", 0.0), m["latency_us"].value("max", 0.0), m.value("sim_s", 0.0),
                    m.value("wall_s", 0.0), m.value("realtime_factor", 0.0));
    }
    if (j.contains("warnings")) {
        for (const auto& w : j["warnings"]) std::printf("  WARNING: %s\n", w.get<std::string>().c_str());
    }
    std::printf("  verdict: %s (exit %d)%s%s\n", r.verdict.c_str(), r.exit_code, r.cause.empty() ? "" : " - ",
                r.cause.c_str());
    std::printf("  outputs: %s/{summary.json,junit.xml,signals.csv,bus.log,plots/}\n", o.out_dir.c_str());
}

}  // namespace hilbench::bench
