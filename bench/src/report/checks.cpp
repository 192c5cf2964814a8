#include "report/checks.hpp"

#include <algorithm>
#include <cmath>
#include <span>

namespace hilbench::bench {
namespace {

// Signals a check can read. Attitude angles in deg; rates in deg/s.
enum Signal { kRollSig = 0, kPitchSig = 1, kYawRateSig = 2, kRollRateSig = 3, kPitchRateSig = 4 };

// The signals an axis covers: static tables, since this runs for every check
// on every row (it returned a std::vector, two allocations a row).
std::span<const int> signals_of(Check::Axis a) {
    static constexpr int kRoll[] = {kRollSig};
    static constexpr int kPitch[] = {kPitchSig};
    static constexpr int kYawRate[] = {kYawRateSig};
    static constexpr int kRollRate[] = {kRollRateSig};
    static constexpr int kPitchRate[] = {kPitchRateSig};
    static constexpr int kAttitude[] = {kRollSig, kPitchSig};
    switch (a) {
        case Check::Axis::kRoll: return kRoll;
        case Check::Axis::kPitch: return kPitch;
        case Check::Axis::kYawRate: return kYawRate;
        case Check::Axis::kRollRate: return kRollRate;
        case Check::Axis::kPitchRate: return kPitchRate;
        case Check::Axis::kAttitude: return kAttitude;
    }
    return kRoll;
}

double ref(const Row& r, int sig) { return sig < 3 ? r.ref_deg[sig] : r.rate_ref_dps[sig - 3]; }
double resp(const Row& r, int sig) {
    return sig < 2 ? r.euler_deg[sig] : sig == kYawRateSig ? r.rate_dps[2] : r.rate_dps[sig - 3];
}
// Attitude errors wrapped to +-180 deg; rate errors as they are.
double wrapped(double e, int sig) { return sig < 2 ? wrap_error_deg(e) : e; }
double err(const Row& r, int sig) { return wrapped(resp(r, sig) - ref(r, sig), sig); }

bool in_window(const Check& c, const Row& r) { return r.t_s >= c.window_start_s && r.t_s <= c.window_end_s; }

bool is_step_check(Check::Kind k) {
    return k == Check::Kind::kOvershoot || k == Check::Kind::kSettlingTime || k == Check::Kind::kSteadyStateError;
}

// One row into a step check: find the first reference step inside the
// window, then follow the span of rows that hold the new reference.
void add_step_row(const Check& c, CheckState& x, const Row& r) {
    const int a = signals_of(c.axis).front();
    const double rf = ref(r, a);
    const bool had_prev = x.have_prev;
    const double prev = x.prev_ref;
    x.have_prev = true;
    x.prev_ref = rf;
    if (x.closed) return;
    if (!x.found) {
        if (!had_prev || !in_window(c, r) || rf == prev) return;
        x.found = true;
        x.before = prev;
        x.after = rf;
        x.t0 = r.t_s;
    } else if (!in_window(c, r) || rf != x.after) {
        x.closed = true;
        return;
    }
    const double step = x.after - x.before;
    const double dev = wrapped(resp(r, a) - x.after, a);
    ++x.span_rows;
    x.t_last = r.t_s;
    x.peak = std::max(x.peak, dev * (step > 0 ? 1 : -1));
    if (x.pending_next) {
        x.t_after_out = r.t_s;
        x.pending_next = false;
    }
    // The step's first row counts as outside the band (as the settling time
    // is measured from the row after the last excursion).
    if (x.span_rows == 1 || std::abs(dev) > c.band_fraction * std::abs(step)) x.pending_next = true;
    x.tail.emplace_back(r.t_s, std::abs(dev));
    while (!x.tail.empty() && x.tail.front().first < r.t_s - 0.5) x.tail.pop_front();
}

void finish_step(const Check& c, const CheckState& x, const std::string& angle_unit, CheckOutcome& o) {
    if (!x.found || x.span_rows < 2) {
        o.detail = "no reference step in the window";
        o.unit = c.kind == Check::Kind::kSettlingTime ? "s" : (c.kind == Check::Kind::kOvershoot ? "%" : angle_unit);
        return;
    }
    const double step = x.after - x.before;
    if (c.kind == Check::Kind::kOvershoot) {
        o.value = std::abs(step) > 0 ? 100.0 * x.peak / std::abs(step) : 0;
        o.unit = "%";
    } else if (c.kind == Check::Kind::kSettlingTime) {
        // Still outside the band at the span's last row: it never settled.
        o.value = (x.pending_next ? x.t_last : x.t_after_out) - x.t0;
        o.unit = "s";
        if (x.pending_next) o.detail = "never settled inside the window";
    } else {
        // Mean |error| over the last 0.5 s before the next step or the window end.
        double sum = 0;
        long n = 0;
        for (const auto& [t, d] : x.tail) {
            if (t >= x.t_last - 0.5) {
                sum += d;
                ++n;
            }
        }
        o.value = n > 0 ? sum / static_cast<double>(n) : 0;
        o.unit = angle_unit;
    }
}

void fault_detected(const Scenario& s, const RunRecord& r, CheckOutcome& o) {
    o.unit = "periods";
    if (r.fault_start_s > 1e299) {
        o.detail = "the scenario injects no CAN fault";
    } else if (r.first_fault_status_s < 0) {
        o.detail = "the controller never reported a fault";
        o.value = 1e9;
    } else {
        o.value = std::round((r.first_fault_status_s - r.fault_start_s) / s.dt_s);
    }
}

void autotune_value(const Check& c, const RunRecord& r, CheckOutcome& o) {
    const auto& at = r.autotune;
    o.unit = c.kind == Check::Kind::kAutotuneKp ? "" : "s";
    if (at.done_at_s < 0) {
        o.detail = at.frames == 0 ? "the controller sent no CTRL_AUTOTUNE frame" : "the identification did not finish";
        return;
    }
    o.value = c.kind == Check::Kind::kAutotuneKp ? at.Kp : at.delay_s;
}

// One row into motor_ripple / motor_band_edge_fraction: a change is counted
// only between two rows inside the window.
void add_motor_row(const Check& c, CheckState& x, const Row& r) {
    if (in_window(c, r)) {
        x.chatter.add(r);
    } else {
        x.chatter.interrupt();
    }
}

void autotune_completed(const RunRecord& r, CheckOutcome& o) {
    const auto& at = r.autotune;
    o.unit = "s";
    if (at.done_at_s >= 0) {
        o.value = at.done_at_s;
    } else {
        o.value = r.rows.last_t_s;
        o.detail = at.frames == 0            ? "the controller sent no CTRL_AUTOTUNE frame"
                   : at.failed_at_s >= 0 ? "the controller reported a failed identification"
                                         : "the identification did not finish";
    }
}

void dronecan_value(const Check& c, const RunRecord& r, CheckOutcome& o) {
    const DroneCanSummary* d = r.protocol && r.protocol->dronecan ? &*r.protocol->dronecan : nullptr;
    o.unit = c.kind == Check::Kind::kEscCommandRate ? "Hz" : c.kind == Check::Kind::kCommandTimeouts ? "events" : "health";
    if (d == nullptr) {
        o.detail = "the run has no DroneCAN vehicle";
        return;
    }
    if (c.kind == Check::Kind::kEscCommandRate) {
        o.value = d->command_rate_hz;
    } else if (c.kind == Check::Kind::kCommandTimeouts) {
        o.value = static_cast<double>(d->command_timeouts);
    } else {
        o.value = static_cast<double>(d->node_health_worst);
        if (d->node_status == 0) o.detail = "the controller sent no NodeStatus";
    }
}

}  // namespace

CheckSet::CheckSet(const Scenario& s) : s_(s), st_(s.checks.size()) {}

void CheckSet::add(const Row& r) {
    for (std::size_t i = 0; i < s_.checks.size(); ++i) {
        const Check& c = s_.checks[i];
        CheckState& x = st_[i];
        switch (c.kind) {
            case Check::Kind::kMotorLimit:
                for (int i = 0; i < r.rotors; ++i) x.max = std::max(x.max, r.motor[i]);
                break;
            case Check::Kind::kMse:
            case Check::Kind::kMaxAbsError:
                if (!in_window(c, r)) break;
                for (int a : signals_of(c.axis)) {
                    const double e = err(r, a);
                    x.sum += e * e;
                    x.max = std::max(x.max, std::abs(e));
                    ++x.n;
                }
                break;
            case Check::Kind::kMotorRipple:
            case Check::Kind::kMotorBandEdge: add_motor_row(c, x, r); break;
            case Check::Kind::kRotorSpeedMin:
                if (!in_window(c, r)) break;
                for (int i = 0; i < r.rotors; ++i) {
                    const double w = r.rotor_radps[i];
                    x.max = x.n == 0 && i == 0 ? w : std::min(x.max, w);  // x.max holds the minimum
                }
                ++x.n;
                break;
            default:
                if (is_step_check(c.kind)) add_step_row(c, x, r);
                break;
        }
    }
}

std::vector<CheckOutcome> CheckSet::finish(const RunRecord& r) const {
    std::vector<CheckOutcome> out;
    for (std::size_t i = 0; i < s_.checks.size(); ++i) {
        const Check& c = s_.checks[i];
        const CheckState& x = st_[i];
        CheckOutcome o;
        o.name = c.name;
        o.limit = c.limit;
        const std::string angle_unit = signals_of(c.axis).front() >= 2 ? "deg/s" : "deg";
        switch (c.kind) {
            case Check::Kind::kMotorLimit:
                o.value = x.max;
                o.unit = "ESC units";
                break;
            case Check::Kind::kMse:
                // Eq. (24): mean of (response - reference)^2; "attitude" averages roll and pitch.
                o.value = x.n > 0 ? x.sum / static_cast<double>(x.n) : 0;
                o.unit = angle_unit + "^2";
                if (x.n == 0) o.detail = "no samples in the window";
                break;
            case Check::Kind::kMaxAbsError:
                o.value = x.max;
                o.unit = angle_unit;
                break;
            case Check::Kind::kOvershoot:
            case Check::Kind::kSettlingTime:
            case Check::Kind::kSteadyStateError: finish_step(c, x, angle_unit, o); break;
            case Check::Kind::kDeadlineMisses:
                o.value = static_cast<double>(r.deadline_misses);
                o.unit = "periods";
                break;
            case Check::Kind::kConsecutiveLost:
                o.value = r.max_consecutive_lost;
                o.unit = "periods";
                break;
            case Check::Kind::kLatencyP50:
            case Check::Kind::kLatencyP99:
                o.value = r.latency_us.percentile(c.kind == Check::Kind::kLatencyP50 ? 0.5 : 0.99);
                o.unit = "us";
                if (r.latency_us.empty()) o.detail = "no step was answered: no latency measured";
                break;
            case Check::Kind::kFaultDetected: fault_detected(s_, r, o); break;
            case Check::Kind::kAutotuneCompleted: autotune_completed(r, o); break;
            case Check::Kind::kAutotuneKp:
            case Check::Kind::kAutotuneDelay: autotune_value(c, r, o); break;
            case Check::Kind::kMotorRipple:
                o.value = x.chatter.ripple_rms();
                o.unit = "ESC units";
                if (x.chatter.changes == 0) o.detail = "no samples in the window";
                break;
            case Check::Kind::kMotorBandEdge:
                o.value = x.chatter.edge_fraction();
                o.unit = "fraction";
                if (x.chatter.rows == 0) o.detail = "no samples in the window";
                break;
            case Check::Kind::kBusLoad:
                o.value = r.bus_load_percent;
                o.unit = "percent";
                break;
            case Check::Kind::kRotorSpeedMin:
                o.value = x.max;
                o.unit = "rad/s";
                if (x.n == 0) o.detail = "no samples in the window";
                break;
            case Check::Kind::kEscCommandRate:
            case Check::Kind::kCommandTimeouts:
            case Check::Kind::kNodeHealth: dronecan_value(c, r, o); break;
        }
        // A check passes when it could be evaluated (no detail) and its value
        // is within its bound: at most `max`, or at least `min`.
        o.passed = o.detail.empty() && (c.lower_bound ? o.value >= c.limit : o.value <= c.limit);
        o.as_expected = o.passed == c.expect_pass;
        out.push_back(o);
    }
    return out;
}

bool known_only_at_end(Check::Kind k) {
    return k == Check::Kind::kBusLoad || k == Check::Kind::kEscCommandRate || k == Check::Kind::kCommandTimeouts ||
           k == Check::Kind::kNodeHealth;
}

std::vector<CheckOutcome> CheckSet::running(const RunRecord& r) const {
    std::vector<CheckOutcome> out = finish(r);
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (!known_only_at_end(s_.checks[i].kind)) continue;
        out[i].value = std::nan("");
        out[i].passed = false;
    }
    return out;
}

std::vector<CheckOutcome> evaluate(const Scenario& s, const std::vector<Row>& rows, const RunRecord& r) {
    CheckSet set(s);
    for (const auto& row : rows) set.add(row);
    return set.finish(r);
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
