#pragma once
// A scenario's checks against what a run recorded, and the verdict. Pure
// functions of (scenario, record): no I/O, no clock.
#include <string>
#include <vector>

#include "hilbench/bench/scenario.hpp"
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
};

std::vector<CheckOutcome> evaluate(const Scenario& s, const RunRecord& r);

struct Verdict {
    std::string verdict;  // pass | fail
    int exit_code = 1;    // 0 pass, 1 fail
    std::string cause;    // the early-stop cause, or the first check not as expected
};

// Pass only when the run was not stopped early and every check came out as
// the scenario expects.
Verdict decide(const std::vector<CheckOutcome>& checks, const std::string& early_stop_cause);

}  // namespace hilbench::bench
