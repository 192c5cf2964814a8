#pragma once
// What a run of a scenario came to.
#include <string>

namespace hilbench::bench {

// Exit codes: 0 all checks as expected, 1 a check failed (or the run ended
// early: controller silent, interrupted; a statistical check undecided), 2 bad
// input, 3 infrastructure.
struct RunResult {
    int exit_code = 3;
    std::string verdict = "incomplete";  // pass | fail | undecided (statistical) | incomplete
    std::string cause;                   // why it failed or stopped, with the time
    bool wrote_outputs = false;          // false: refused before anything was written
    std::string early_stop;              // why the run ended before its duration ("" when it did not)
};

}  // namespace hilbench::bench
