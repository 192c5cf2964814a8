// The verdict table printed at the end of a run, read back from summary.json
// so that what is printed is exactly what was recorded.
#include <cstdio>

#include "hilbench/bench/runner.hpp"
#include "report/summary.hpp"

namespace hilbench::bench {

void print_verdict(const Scenario& s, const std::string& out_dir, const std::string& iface, const RunResult& r) {
    // A refused run wrote nothing: what is in --out (another run's outputs,
    // say) is not this run's and is not shown.
    const auto sum = r.wrote_outputs ? read_summary(out_dir + "/summary.json") : std::nullopt;
    if (!sum) {
        std::printf("\nscenario %s: %s (exit %d), no outputs written\n", s.name.c_str(), r.cause.c_str(), r.exit_code);
        return;
    }
    std::printf("\nscenario %s (%s, %s)\n", s.name.c_str(), s.controller_kind.c_str(), iface.c_str());
    if (!sum->checks.empty()) {
        std::printf("  %-28s %-7s %14s %14s  %s\n", "check", "result", "value", "limit", "unit");
        for (const auto& c : sum->checks) {
            std::printf("  %-28s %-7s %14.4g %14.4g  %s%s\n", c.name.c_str(),
                        c.as_expected ? (c.passed ? "pass" : "fail*") : (c.passed ? "PASS!" : "FAIL"), c.value, c.limit,
                        c.unit.c_str(), c.as_expected && !c.passed ? "  (expected to fail)" : "");
        }
    }
    if (sum->metrics) {
        for (const char* line : kVerdictMetricLines) std::printf("  %s\n", fields::format_fields(line, *sum->metrics).c_str());
    }
    for (const auto& w : sum->warnings) std::printf("  WARNING: %s\n", w.c_str());
    std::printf("  verdict: %s (exit %d)%s%s\n", r.verdict.c_str(), r.exit_code, r.cause.empty() ? "" : " - ",
                r.cause.c_str());
    std::printf("  outputs: %s/{summary.json,junit.xml,signals.csv,bus.log,plots/}\n", out_dir.c_str());
    std::printf("  report: %s/report.html\n", out_dir.c_str());
}

}  // namespace hilbench::bench
