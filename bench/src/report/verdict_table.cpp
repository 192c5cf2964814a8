// The verdict table printed at the end of a run, read back from summary.json
// so that what is printed is exactly what was recorded.
#include <cmath>
#include <cstdio>
#include <string>

#include "hilbench/bench/runner.hpp"
#include "report/summary.hpp"

namespace hilbench::bench {
namespace {

// A statistical run: each check's decision, its counts and bounds, then
// its claim in words.
void print_statistics(const Summary& sum, const RunResult& r) {
    const StatisticsSummary& st = *sum.statistics;
    std::printf("  %ld runs (seeds from %lld), %s; each check: pass probability >= %.4g at %.4g %% confidence\n",
                static_cast<long>(st.runs), static_cast<long long>(st.first_seed), st.stopped.c_str(), st.pass_probability,
                100 * st.confidence);
    std::printf("  %-28s %-10s %7s %7s %9s %9s %14s  %s\n", "check", "decision", "runs", "passes", "lower", "upper",
                "quantile bound", "unit");
    for (const auto& c : st.checks) {
        const std::string decision = c.as_expected ? c.decision : c.decision == "undecided" ? "UNDECIDED" : c.decision == "withheld" ? "WITHHELD" : c.decision + "!";
        std::printf("  %-28s %-10s %7ld %7ld %9.4f %9.4f %14.4g  %s\n", c.name.c_str(), decision.c_str(),
                    static_cast<long>(c.runs), static_cast<long>(c.passes), c.lower_bound, c.upper_bound,
                    c.quantile_bound.value_or(std::nan("")), c.unit.c_str());
    }
    for (const auto& c : st.checks) std::printf("  - %s\n", c.claim.c_str());
    std::printf("  runs kept with full outputs: %zu (the worst of each check, %ld of %ld failing)%s\n", st.kept_runs.size(),
                static_cast<long>(st.failing_runs - st.failing_runs_not_kept), static_cast<long>(st.failing_runs),
                st.failing_runs_not_kept > 0 ? "; the rest are in runs.csv" : "");
    std::printf("  %.2f s of wall time, per-run median %.0fx real time\n", st.wall_s, st.run_realtime_factor_p50);
    for (const auto& w : sum.warnings) std::printf("  WARNING: %s\n", w.c_str());
    std::printf("  verdict: %s (exit %d)%s%s\n", r.verdict.c_str(), r.exit_code, r.cause.empty() ? "" : " - ", r.cause.c_str());
}

}  // namespace

namespace {

// signals.mcap's size and the live stream's counts, drops and refusals.
void print_telemetry(const TelemetrySummary& t) {
    if (t.mcap_messages > 0) {
        std::printf("  signals.mcap: %llu messages, %.1f MB\n", static_cast<unsigned long long>(t.mcap_messages),
                    static_cast<double>(t.mcap_bytes) / 1e6);
    }
    if (!t.live) return;
    const LiveSummary& l = *t.live;
    const std::uint64_t refused = l.refused_bad_json + l.refused_unknown_op + l.refused_bad_subscription +
                                  l.refused_binary + l.refused_too_big + l.refused_too_many_clients +
                                  l.refused_handshake;
    std::printf("  live %s: %llu clients (at most %llu at once), %llu messages sent, %llu dropped (queue full), %llu "
                "skipped (slow client), %llu client messages or connections refused\n",
                l.address.c_str(), static_cast<unsigned long long>(l.connections),
                static_cast<unsigned long long>(l.max_clients_at_once), static_cast<unsigned long long>(l.messages_sent),
                static_cast<unsigned long long>(l.dropped_queue_full), static_cast<unsigned long long>(l.dropped_slow_client),
                static_cast<unsigned long long>(refused));
}

}  // namespace

void print_verdict(const Scenario& s, const std::string& out_dir, const std::string& iface, const RunResult& r) {
    // A refused run wrote nothing: what is in --out (another run's outputs,
    // say) is not this run's and is not shown.
    const auto sum = r.wrote_outputs ? read_summary(out_dir + "/summary.json") : std::nullopt;
    if (!sum) {
        std::printf("\nscenario %s: %s (exit %d), no outputs written\n", s.name.c_str(), r.cause.c_str(), r.exit_code);
        return;
    }
    std::printf("\nscenario %s (%s, %s)\n", s.name.c_str(), s.controller_kind.c_str(), iface.c_str());
    if (sum->statistics) {
        print_statistics(*sum, r);
        std::printf("  outputs: %s/{summary.json,runs.csv,junit.xml,runs/}\n", out_dir.c_str());
        std::printf("  report: %s/report.html\n", out_dir.c_str());
        return;
    }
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
    if (sum->telemetry) print_telemetry(*sum->telemetry);
    for (const auto& w : sum->warnings) std::printf("  WARNING: %s\n", w.c_str());
    std::printf("  verdict: %s (exit %d)%s%s\n", r.verdict.c_str(), r.exit_code, r.cause.empty() ? "" : " - ",
                r.cause.c_str());
    std::printf("  outputs: %s/{summary.json,junit.xml,signals.csv,%sbus.log,plots/}\n", out_dir.c_str(),
                sum->telemetry && sum->telemetry->mcap_messages > 0 ? "signals.mcap," : "");
    std::printf("  report: %s/report.html\n", out_dir.c_str());
}

}  // namespace hilbench::bench
