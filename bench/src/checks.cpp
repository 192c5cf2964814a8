#include "checks.hpp"

#include <algorithm>
#include <cmath>

#include "hilbench/common/stats.hpp"

namespace hilbench::bench {
namespace {

// Signals a check can read. Attitude angles in deg; rates in deg/s.
enum Signal { kRollSig = 0, kPitchSig = 1, kYawRateSig = 2, kRollRateSig = 3, kPitchRateSig = 4 };

std::vector<int> signals_of(Check::Axis a) {
    switch (a) {
        case Check::Axis::kRoll: return {kRollSig};
        case Check::Axis::kPitch: return {kPitchSig};
        case Check::Axis::kYawRate: return {kYawRateSig};
        case Check::Axis::kRollRate: return {kRollRateSig};
        case Check::Axis::kPitchRate: return {kPitchRateSig};
        case Check::Axis::kAttitude: return {kRollSig, kPitchSig};
    }
    return {kRollSig};
}

double ref(const Row& r, int sig) { return sig < 3 ? r.ref_deg[sig] : r.rate_ref_dps[sig - 3]; }
double resp(const Row& r, int sig) {
    return sig < 2 ? r.euler_deg[sig] : sig == kYawRateSig ? r.rate_dps[2] : r.rate_dps[sig - 3];
}
// Attitude errors wrapped to +-180 deg; rate errors as they are.
double err(const Row& r, int sig) {
    const double e = resp(r, sig) - ref(r, sig);
    return sig < 2 ? wrap_error_deg(e) : e;
}

struct Ctx {
    const Check& c;
    const std::vector<Row>& rows;
    std::vector<int> sigs;
    std::string angle_unit;
    [[nodiscard]] bool in_window(const Row& r) const { return r.t_s >= c.window_start_s && r.t_s <= c.window_end_s; }
};

void motor_limit(const Ctx& x, CheckOutcome& o) {
    double m = 0;
    for (const auto& r : x.rows) for (double v : r.motor) m = std::max(m, v);
    o.value = m;
    o.unit = "ESC units";
}

// Eq. (24): mean of (response - reference)^2; "attitude" averages roll and pitch.
void mse(const Ctx& x, CheckOutcome& o) {
    double sum = 0;
    long n = 0;
    for (const auto& r : x.rows) {
        if (!x.in_window(r)) continue;
        for (int a : x.sigs) {
            const double e = err(r, a);
            sum += e * e;
            ++n;
        }
    }
    o.value = n > 0 ? sum / static_cast<double>(n) : 0;
    o.unit = x.angle_unit + "^2";
    if (n == 0) o.detail = "no samples in the window";
}

void max_abs_error(const Ctx& x, CheckOutcome& o) {
    double m = 0;
    for (const auto& r : x.rows) {
        if (!x.in_window(r)) continue;
        for (int a : x.sigs) m = std::max(m, std::abs(err(r, a)));
    }
    o.value = m;
    o.unit = x.angle_unit;
}

// The first reference step inside the window, on the check's first signal:
// rows [i0, i1) hold the new reference.
struct StepSpan {
    bool found = false;
    std::size_t i0 = 0, i1 = 0;
    double before = 0, after = 0;
};

StepSpan find_step(const Ctx& x, int a) {
    StepSpan s;
    const auto& rows = x.rows;
    for (std::size_t i = 1; i < rows.size(); ++i) {
        if (!x.in_window(rows[i])) continue;
        if (ref(rows[i], a) != ref(rows[i - 1], a)) {
            s = StepSpan{true, i, rows.size(), ref(rows[i - 1], a), ref(rows[i], a)};
            break;
        }
    }
    for (std::size_t i = s.i0 + 1; s.found && i < rows.size(); ++i) {
        if (!x.in_window(rows[i]) || ref(rows[i], a) != s.after) {
            s.i1 = i;
            break;
        }
    }
    if (!s.found) s.i1 = rows.size();
    return s;
}

void step_response(const Ctx& x, CheckOutcome& o) {
    const int a = x.sigs.front();
    const StepSpan sp = find_step(x, a);
    const auto kind = x.c.kind;
    if (!sp.found || sp.i1 <= sp.i0 + 1) {
        o.detail = "no reference step in the window";
        o.unit = kind == Check::Kind::kSettlingTime ? "s" : (kind == Check::Kind::kOvershoot ? "%" : x.angle_unit);
        return;
    }
    const double step = sp.after - sp.before;
    // Deviation from the new reference (attitude wrapped to +-180 deg).
    auto dev = [&](std::size_t i) {
        const double d = resp(x.rows[i], a) - sp.after;
        return a < 2 ? wrap_error_deg(d) : d;
    };
    if (kind == Check::Kind::kOvershoot) {
        double peak = 0;
        for (std::size_t i = sp.i0; i < sp.i1; ++i) peak = std::max(peak, dev(i) * (step > 0 ? 1 : -1));
        o.value = std::abs(step) > 0 ? 100.0 * peak / std::abs(step) : 0;
        o.unit = "%";
    } else if (kind == Check::Kind::kSettlingTime) {
        const double band = x.c.band_fraction * std::abs(step);
        std::size_t last_out = sp.i0;
        for (std::size_t i = sp.i0; i < sp.i1; ++i) if (std::abs(dev(i)) > band) last_out = i;
        o.value = x.rows[std::min(last_out + 1, sp.i1 - 1)].t_s - x.rows[sp.i0].t_s;
        o.unit = "s";
        if (last_out + 1 >= sp.i1) o.detail = "never settled inside the window";
    } else {
        // Mean |error| over the last 0.5 s before the next step or the window end.
        double sum = 0;
        long n = 0;
        for (std::size_t i = sp.i0; i < sp.i1; ++i) {
            if (x.rows[i].t_s >= x.rows[sp.i1 - 1].t_s - 0.5) {
                sum += std::abs(dev(i));
                ++n;
            }
        }
        o.value = n > 0 ? sum / static_cast<double>(n) : 0;
        o.unit = x.angle_unit;
    }
}

void fault_detected(const Scenario& s, const RunRecord& r, CheckOutcome& o) {
    o.unit = "periods";
    double first = -1;
    for (double t : r.fault_status_times_s) {
        if (t + 1e-9 >= r.fault_start_s) {
            first = t;
            break;
        }
    }
    if (r.fault_start_s > 1e299) {
        o.detail = "the scenario injects no CAN fault";
    } else if (first < 0) {
        o.detail = "the controller never reported a fault";
        o.value = 1e9;
    } else {
        o.value = std::round((first - r.fault_start_s) / s.dt_s);
    }
}

void autotune_completed(const RunRecord& r, CheckOutcome& o) {
    const auto& at = r.autotune;
    o.unit = "s";
    if (at.done_at_s >= 0) {
        o.value = at.done_at_s;
    } else {
        o.value = r.rows.empty() ? 0 : r.rows.back().t_s;
        o.detail = at.frames == 0            ? "the controller sent no CTRL_AUTOTUNE frame"
                   : at.failed_at_s >= 0 ? "the controller reported a failed identification"
                                         : "the identification did not finish";
    }
}

void counter_check(double value, const char* unit, CheckOutcome& o) {
    o.value = value;
    o.unit = unit;
}

CheckOutcome evaluate_one(const Scenario& s, const RunRecord& r, const Check& c) {
    CheckOutcome o;
    o.name = c.name;
    o.limit = c.limit;
    const Ctx x{c, r.rows, signals_of(c.axis), signals_of(c.axis).front() >= 2 ? "deg/s" : "deg"};
    switch (c.kind) {
        case Check::Kind::kMotorLimit: motor_limit(x, o); break;
        case Check::Kind::kMse: mse(x, o); break;
        case Check::Kind::kMaxAbsError: max_abs_error(x, o); break;
        case Check::Kind::kOvershoot:
        case Check::Kind::kSettlingTime:
        case Check::Kind::kSteadyStateError: step_response(x, o); break;
        case Check::Kind::kDeadlineMisses: counter_check(static_cast<double>(r.deadline_misses), "periods", o); break;
        case Check::Kind::kConsecutiveLost: counter_check(r.max_consecutive_lost, "periods", o); break;
        case Check::Kind::kLatencyP50:
        case Check::Kind::kLatencyP99:
            o.value = stats::percentile(r.latency_us, c.kind == Check::Kind::kLatencyP50 ? 0.5 : 0.99);
            o.unit = "us";
            if (r.latency_us.empty()) o.detail = "no step was answered: no latency measured";
            break;
        case Check::Kind::kFaultDetected: fault_detected(s, r, o); break;
        case Check::Kind::kAutotuneCompleted: autotune_completed(r, o); break;
    }
    // A check passes when it could be evaluated (no detail) and its value is
    // within its bound: at most `max`, or at least `min`.
    o.passed = o.detail.empty() && (c.lower_bound ? o.value >= c.limit : o.value <= c.limit);
    o.as_expected = o.passed == c.expect_pass;
    return o;
}

}  // namespace

std::vector<CheckOutcome> evaluate(const Scenario& s, const RunRecord& r) {
    std::vector<CheckOutcome> out;
    out.reserve(s.checks.size());
    for (const auto& c : s.checks) out.push_back(evaluate_one(s, r, c));
    return out;
}

Verdict decide(const std::vector<CheckOutcome>& checks, const std::string& early_stop_cause) {
    Verdict v;
    bool all = early_stop_cause.empty();
    for (const auto& c : checks) all = all && c.as_expected;
    v.verdict = all ? "pass" : "fail";
    v.exit_code = all ? 0 : 1;
    v.cause = early_stop_cause;
    if (v.cause.empty() && !all) {
        for (const auto& c : checks) {
            if (!c.as_expected) {
                v.cause = "check '" + c.name + "' " + (c.passed ? "passed but was expected to fail" : "failed") + ": " +
                          std::to_string(c.value) + " " + c.unit + " vs limit " + std::to_string(c.limit);
                break;
            }
        }
    }
    return v;
}

}  // namespace hilbench::bench
