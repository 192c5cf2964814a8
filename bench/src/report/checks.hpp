#pragma once
// A scenario's checks against what a run recorded, and the verdict. The
// checks see the rows as they stream (CheckSet::add, once per period, in
// memory bounded by the checks' own windows, not by the run's length) and
// the counters at the end (CheckSet::finish). No I/O, no clock.
#include <deque>
#include <string>
#include <vector>

#include "hilbench/bench/scenario.hpp"
#include "fields.hpp"
#include "run_record.hpp"

namespace hilbench::bench {

struct CheckOutcome {
    std::string name;
    bool passed = false;       // the check's own condition
    bool as_expected = false;  // passed == (expect == pass)
    double value = 0;
    double limit = 0;
    std::string unit;
    std::string detail;

    static constexpr bool kDescribed = true;
    template <class Self, class V>
    static void fields(Self& s, V&& v) {
        using fields::Field;
        v(Field{"name", "", "the check's name in the scenario"}, s.name);
        v(Field{"passed", "", "the check's own condition held"}, s.passed);
        v(Field{"as_expected", "", "passed, or failed where the scenario expects it to"}, s.as_expected);
        v(Field{"value", "", "the measured value, in unit"}, s.value);
        v(Field{"limit", "", "the limit it is judged against, in unit"}, s.limit);
        v(Field{"unit", "", "the unit of value and limit"}, s.unit);
        v(Field{"detail", "", "what the value is, in words"}, s.detail);
    }
};

// The running state of one row-based check.
struct CheckState {
    // mse, max_abs_error, motor_limit
    double sum = 0, max = 0;
    long n = 0;
    // overshoot, settling_time, steady_state_error: the first reference step
    // in the window, and the span of rows that hold its new reference.
    bool have_prev = false, found = false, closed = false;
    double prev_ref = 0, before = 0, after = 0, t0 = 0, t_last = 0;
    long span_rows = 0;
    double peak = 0;
    bool pending_next = false;  // the latest span row was outside the band
    double t_after_out = 0;     // time of the row after the last one outside
    std::deque<std::pair<double, double>> tail;  // (t, |deviation|) over the last 0.5 s of the span
    // motor_ripple, motor_band_edge_fraction: the rows inside the window
    MotorChatter chatter;
};

class CheckSet {
public:
    explicit CheckSet(const Scenario& s);
    void add(const Row& r);
    [[nodiscard]] std::vector<CheckOutcome> finish(const RunRecord& r) const;
    // The checks as they stand so far (signals.mcap's /checks): finish() on
    // the rows and counters up to now, with value NaN and passed false for
    // the checks whose value only the run's end gives (known_only_at_end).
    [[nodiscard]] std::vector<CheckOutcome> running(const RunRecord& r) const;

private:
    const Scenario& s_;
    std::vector<CheckState> st_;
};

// The bus load and the DroneCAN figures are settled when the run ends.
bool known_only_at_end(Check::Kind k);

// All rows at once (tests, and anything that holds rows anyway).
std::vector<CheckOutcome> evaluate(const Scenario& s, const std::vector<Row>& rows, const RunRecord& r);

struct Verdict {
    std::string verdict;  // pass | fail
    int exit_code = 1;    // 0 pass, 1 fail
    std::string cause;    // the early-stop cause, or the first check not as expected
};

// Pass only when the run was not stopped early and every check came out as
// the scenario expects.
Verdict decide(const std::vector<CheckOutcome>& checks, const std::string& early_stop_cause);

}  // namespace hilbench::bench
